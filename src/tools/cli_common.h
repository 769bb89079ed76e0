// SPDX-License-Identifier: Apache-2.0
// What every polyvol CLI main shares: the one-line failure report ("<tool>: <message>" on stderr,
// a non-zero exit code) and --medium resolution (a preset name or a medium JSON file).
#ifndef POLYVOL_SRC_TOOLS_CLI_COMMON_H
#define POLYVOL_SRC_TOOLS_CLI_COMMON_H

#include <cstdio>
#include <string>
#include <string_view>

#include "atomic_write.h"
#include "cli_parse.h"
#include "media/io/medium_json.h"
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
inline std::string preset_list() { return presets::name_list(); }

// A preset by name, else a medium JSON file (media::medium_by_name_or_file); throws Failure
// naming what was tried.
inline Medium resolve_medium(const std::string& spec) {
  auto m = medium_by_name_or_file(spec);
  if (!m) throw Failure{m.error().message};
  return m.value();
}

// Refuses, before any work, an output that would overwrite an input: the same regular file
// through any spelling or link (media::io::same_file; two outputs not yet created compare by
// their resolved paths).  Usage error (exit status 2).
inline void refuse_same_file(std::string_view out_option, const std::string& out, std::string_view in_option,
                             const std::string& in) {
  if (out.empty() || in.empty() || !io::same_file(out, in)) return;
  throw Failure{std::string(out_option) + " " + quote(out) + " and " + std::string(in_option) + " " + quote(in) +
                    " are the same file: refusing to overwrite it",
                2};
}

// The same for a --medium spec, which names a file only when it is not a preset name.
inline void refuse_output_over_medium(std::string_view out_option, const std::string& out, const std::string& medium) {
  if (!presets::by_name(medium)) refuse_same_file(out_option, out, "--medium", medium);
}

}  // namespace media::cli

#endif  // POLYVOL_SRC_TOOLS_CLI_COMMON_H
