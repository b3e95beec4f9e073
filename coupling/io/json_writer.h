// SPDX-License-Identifier: MIT
#pragma once
// A minimal ordered JSON object for summary.json (keys documented in docs/summary-json.md).

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ratchet::io {

class Json {
public:
  Json& set(const std::string& key, double v) { return put(key, number(v)); }
  Json& set(const std::string& key, long long v) { return put(key, std::to_string(v)); }
  Json& set(const std::string& key, int v) { return put(key, std::to_string(v)); }
  Json& set(const std::string& key, std::size_t v) { return put(key, std::to_string(v)); }
  Json& set(const std::string& key, bool v) { return put(key, v ? "true" : "false"); }
  Json& set(const std::string& key, const std::string& v) { return put(key, quote(v)); }
  Json& set(const std::string& key, const char* v) { return put(key, quote(v)); }
  Json& set(const std::string& key, const Json& v) { return put(key, v.str(indent_ + 2)); }

  std::string str(int indent = 0) const {
    if (items_.empty()) return "{}";
    std::string pad(indent + 2, ' '), s = "{\n";
    for (std::size_t k = 0; k < items_.size(); ++k)
      s += pad + quote(items_[k].first) + ": " + items_[k].second +
           (k + 1 < items_.size() ? ",\n" : "\n");
    return s + std::string(indent, ' ') + "}";
  }

private:
  Json& put(const std::string& key, std::string v) {
    items_.emplace_back(key, std::move(v));
    return *this;
  }
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null"; // JSON has no NaN
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
  }
  static std::string quote(const std::string& v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') s += '\\';
      if (c == '\n') {
        s += "\\n";
        continue;
      }
      s += c;
    }
    return s + "\"";
  }
  std::vector<std::pair<std::string, std::string>> items_;
  int indent_ = 0;
};

} // namespace ratchet::io
