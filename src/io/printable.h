// SPDX-License-Identifier: Apache-2.0
// User text quoted in a message (a file name, a JSON key, a flag's value), shown as given: its
// control characters escaped as C writes them (\n, \r, \t, \xHH), so that a newline in it cannot
// split a one-line message.  Shared by the readers' messages and the CLIs' (tools/cli_parse.h).
#ifndef POLYVOL_SRC_IO_PRINTABLE_H
#define POLYVOL_SRC_IO_PRINTABLE_H

#include <string>
#include <string_view>

namespace media {

inline std::string printable(std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace media

#endif  // POLYVOL_SRC_IO_PRINTABLE_H
