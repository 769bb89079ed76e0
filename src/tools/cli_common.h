// What every polyvol CLI main shares: the one-line failure report ("<tool>: <message>" on stderr,
// a non-zero exit code) and --medium resolution (a preset name or a medium JSON file).
#ifndef POLYVOL_SRC_TOOLS_CLI_COMMON_H
#define POLYVOL_SRC_TOOLS_CLI_COMMON_H

#include <cstdio>
#include <string>
#include <string_view>

#include "cli_parse.h"
#include "media/medium_json.h"
#include "media/presets.h"

namespace media::cli {

// A user-facing failure: main reports it with report() and exits with exit_code (2: usage).
struct Failure {
  std::string message;
  int exit_code = 1;
};

inline int report(std::string_view tool, const Failure& f) {
  std::fflush(stdout);
  std::fprintf(stderr, "%.*s: %s\n", int(tool.size()), tool.data(), one_line(f.message).c_str());
  return f.exit_code;
}

// "clear-air, haze, …": the preset names for messages.
inline std::string preset_list() {
  std::string s;
  for (const std::string& n : presets::names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A preset by name, else a medium JSON file; throws Failure naming what was tried.
inline Medium resolve_medium(const std::string& spec) {
  if (auto p = presets::by_name(spec)) return *p;
  auto m = load_medium(spec);
  if (m) return m.value();
  if (m.error().code == ErrorCode::io_open) {
    throw Failure{"unknown medium '" + spec + "': not a preset (" + preset_list() + ") and " + m.error().message};
  }
  throw Failure{m.error().message};
}

}  // namespace media::cli

#endif  // POLYVOL_SRC_TOOLS_CLI_COMMON_H
