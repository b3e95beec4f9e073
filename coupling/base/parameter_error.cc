// SPDX-License-Identifier: MIT
#include "coupling/base/parameter_error.h"

#include <cstdio>
#include <sstream>

namespace ratchet {

std::size_t printable_length(const std::string& text, std::size_t at) {
  const auto c = static_cast<unsigned char>(text[at]);
  std::size_t n = 0;
  if (c >= 0x20 && c < 0x7f)
    return 1;
  else if (c >= 0xC2 && c <= 0xDF)
    n = 2;
  else if (c >= 0xE0 && c <= 0xEF)
    n = 3;
  else if (c >= 0xF0 && c <= 0xF4)
    n = 4;
  else
    return 0;
  for (std::size_t k = 1; k < n; ++k)
    if (at + k >= text.size() || (static_cast<unsigned char>(text[at + k]) & 0xC0) != 0x80)
      return 0;
  const auto c1 = static_cast<unsigned char>(text[at + 1]);
  // Well-formed but not printable: C1 controls (U+0080..U+009F), UTF-16 surrogates
  // (U+D800..U+DFFF), overlong 3- and 4-byte forms and code points above U+10FFFF.
  if ((c == 0xC2 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0) || (c == 0xE0 && c1 < 0xA0) ||
      (c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90))
    return 0;
  return n;
}

std::string printable_line(const std::string& message, std::size_t max_length) {
  std::string out;
  for (std::size_t i = 0; i < message.size() && out.size() < max_length;) {
    if (const std::size_t n = printable_length(message, i)) {
      out.append(message, i, n);
      i += n;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(message[i]));
      out += hex;
      ++i;
    }
  }
  if (out.size() >= max_length) out += " ...";
  return out;
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

} // namespace ratchet
