// SPDX-License-Identifier: MIT
#include "coupling/base/parameter_error.h"

#include <cstdio>
#include <sstream>

namespace ratchet {

std::string printable_line(const std::string& message, std::size_t max_length) {
  std::string out;
  for (std::size_t i = 0; i < message.size() && out.size() < max_length;) {
    const auto c = static_cast<unsigned char>(message[i]);
    // Length of a well-formed UTF-8 sequence starting here (1 for printable ASCII), or 0.
    std::size_t n = 0;
    if (c >= 0x20 && c < 0x7f)
      n = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      n = 2;
    else if (c >= 0xE0 && c <= 0xEF)
      n = 3;
    else if (c >= 0xF0 && c <= 0xF4)
      n = 4;
    for (std::size_t k = 1; k < n; ++k)
      if (i + k >= message.size() || (static_cast<unsigned char>(message[i + k]) & 0xC0) != 0x80)
        n = 0;
    if (n >= 2) {
      const auto c1 = static_cast<unsigned char>(message[i + 1]);
      // Not printable although well-formed: C1 controls (U+0080..U+009F), UTF-16 surrogates
      // (U+D800..U+DFFF), overlong 3- and 4-byte forms and code points above U+10FFFF.
      if ((c == 0xC2 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0) || (c == 0xE0 && c1 < 0xA0) ||
          (c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90))
        n = 0;
    }
    if (n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
      ++i;
    } else {
      out.append(message, i, n);
      i += n;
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
