// SPDX-License-Identifier: Apache-2.0
// Value parsers shared by the polyvol CLIs for option values CLI11 cannot check by itself (e.g.
// polyvol-bake --size NXxNZ).  Pure functions of the text: no I/O, no exceptions; an invalid value
// gives an Error{parse, message} whose message quotes the text and says what is expected (the CLI
// prefixes the option name).  Fuzzed by tests/fuzz/fuzz_cli_values.cpp.
#ifndef POLYVOL_SRC_TOOLS_CLI_PARSE_H
#define POLYVOL_SRC_TOOLS_CLI_PARSE_H

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "printable.h"
#include "media/errors.h"

namespace media::cli {

// Messages go to stderr as one line: newlines, CR and NUL become spaces, other control
// characters (ESC of a terminal sequence, …) '?'.
inline std::string one_line(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c == '\n' || c == '\r' || c == '\0') {
      c = ' ';
    } else if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == '\x7f') {
      c = '?';
    }
  }
  return out;
}

// User text quoted for a message, on one line, its control characters escaped (media::printable:
// 'a\nb' for a newline) so the text shown is the text given; a NUL (which no command-line argument
// holds) shows as a space.  Appended rather than `"'" + printable(text) + "'"`: GCC 12 at -O3
// reports a false -Wrestrict inside libstdc++'s insert for literal + rvalue string, in every tool
// that includes this header.
inline std::string quote(std::string_view s) {
  std::string text(s);
  for (char& c : text) {
    if (c == '\0') c = ' ';
  }
  std::string q(1, '\'');
  q += printable(text);
  q += '\'';
  return q;
}

// A non-negative decimal integer that fits in int: digits only (no sign, blanks or base prefix).
// Returns -1 otherwise.
inline int parse_nonnegative_int(std::string_view s) {
  if (s.empty() || s.front() < '0' || s.front() > '9') return -1;
  int v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return -1;
  return v;
}

// "NXxNZ" (e.g. "512x256"), each side in [lo, hi].
inline Result<std::pair<int, int>> parse_size(std::string_view s, int lo, int hi) {
  const std::size_t x = s.find('x');
  const int nx = x == std::string_view::npos ? -1 : parse_nonnegative_int(s.substr(0, x));
  const int nz = x == std::string_view::npos ? -1 : parse_nonnegative_int(s.substr(x + 1));
  if (nx < 0 || nz < 0) {
    return Error{ErrorCode::parse, quote(s) + ": must be NXxNZ with two integers, e.g. 512x256"};
  }
  if (nx < lo || nx > hi || nz < lo || nz > hi) {
    return Error{ErrorCode::parse,
                 quote(s) + ": each side must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
  }
  return std::pair<int, int>{nx, nz};
}

// One of a fixed list of words, e.g. --precision f32|f16: the index in `choices`, or an Error
// naming the choices ("must be f32 or f16").
template <std::size_t N>
Result<int> parse_choice(std::string_view s, const std::string_view (&choices)[N]) {
  static_assert(N >= 1);
  for (std::size_t i = 0; i < N; ++i) {
    if (s == choices[i]) return int(i);
  }
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    list += std::string(i == 0 ? "" : (i + 1 == N ? " or " : ", ")) + std::string(choices[i]);
  }
  return Error{ErrorCode::parse, quote(s) + ": must be " + list};
}

// A finite number > 0 (e.g. --depth, --exposure): "" if `s` is one, else the reason, for a CLI11
// check ("nan", "inf", "1e999", "0", "-1" and trailing junk are all refused; CLI11's
// PositiveNumber lets NaN through and prints DBL_MAX in full).
inline std::string positive_finite_error(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || !(v > 0.0)) {
    return "must be a finite number > 0, not " + quote(s);
  }
  return {};
}

}  // namespace media::cli

#endif  // POLYVOL_SRC_TOOLS_CLI_PARSE_H
