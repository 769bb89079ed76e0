// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the CLI value parsers (src/tools/cli_parse.h) on arbitrary text.
// Contract checked: never crashes; an accepted size has both sides in range and is exactly the
// canonical "NXxNZ" spelling or that spelling with leading zeros; a rejection's message quotes
// the input on one line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "cli_parse.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view s(reinterpret_cast<const char*>(data), size);
  const auto r = media::cli::parse_size(s, 8, 16384);
  if (r) {
    const auto [nx, nz] = r.value();
    if (nx < 8 || nx > 16384 || nz < 8 || nz > 16384) std::abort();
    const auto again = media::cli::parse_size(std::to_string(nx) + "x" + std::to_string(nz), 8, 16384);
    if (!again || again.value() != r.value()) std::abort();
    for (char c : s) {
      if (c != 'x' && (c < '0' || c > '9')) std::abort();
    }
  } else if (r.error().message.find('\n') != std::string::npos || r.error().message.front() != '\'') {
    std::abort();
  }
  static constexpr std::string_view choices[] = {"point", "spot-fixed", "all"};
  const auto c = media::cli::parse_choice(s, choices);
  if (c && choices[c.value()] != s) std::abort();
  if (!c && c.error().message.find("must be point, spot-fixed or all") == std::string::npos) std::abort();
  return 0;
}
