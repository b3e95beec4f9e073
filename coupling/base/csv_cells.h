// SPDX-License-Identifier: MIT
#pragma once
// Cells of the CSV files the jobs write: numbers to `digits` significant digits ("nan" for
// what is not finite) and text quoted where it holds a comma or a quote.

#include <cmath>
#include <cstdio>
#include <string>

namespace ratchet {

inline std::string csv_number(double v, int digits = 8) {
  if (!std::isfinite(v)) return "nan";
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

inline std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

} // namespace ratchet
