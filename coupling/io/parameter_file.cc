// SPDX-License-Identifier: MIT
#include "coupling/io/parameter_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace ratchet::io {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

/// Empty if `text` is printable UTF-8 (tabs and line ends allowed), else where it is not.
std::string first_non_text(const std::string& text) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') ++line;
    const std::size_t n = c == '\t' || c == '\n' || c == '\r' ? 1 : printable_length(text, i);
    if (n == 0) {
      char where[64];
      std::snprintf(where, sizeof where, "byte 0x%02X on line %d", static_cast<unsigned char>(c),
                    line);
      return where;
    }
    i += n;
  }
  return "";
}

std::string range_text(double min, double max) {
  return "[" + format_number(min) + ", " + format_number(max) + "]";
}

} // namespace

bool parse_double(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(t.c_str(), &end);
  return errno == 0 && end == t.c_str() + t.size() && std::isfinite(out);
}

void ParameterFile::enter(const std::string& subsection) {
  prm_.enter_subsection(subsection);
  section_.push_back(subsection);
}

void ParameterFile::leave() {
  prm_.leave_subsection();
  section_.pop_back();
}

std::string ParameterFile::path_of(const std::string& name) const {
  std::string p;
  for (const auto& s : section_) p += s + "/";
  return p + name;
}

void ParameterFile::declare(const std::string& name, const std::string& default_value,
                            const std::string& doc,
                            std::function<void(const std::string&)> convert) {
  prm_.declare_entry(name, default_value, dealii::Patterns::Anything(), doc);
  prm_.add_action(name, convert);
  declared_.emplace_back(section_, name);
}

std::vector<std::pair<std::string, std::string>> ParameterFile::values() const {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& [section, name] : declared_) {
    std::string path;
    for (const auto& s : section) path += s + "/";
    v.emplace_back(path + name, trim(prm_.get(section, name)));
  }
  return v;
}

void ParameterFile::add(const std::string& name, double& value, const std::string& unit, double min,
                        double max, const std::string& doc) {
  const std::string path = path_of(name);
  const std::string range = range_text(min, max);
  declare(
      name, format_number(value),
      doc + " [unit: " + unit + "; allowed: " + range + "; default: " + format_number(value) + "]",
      [&value, path, range, min, max](const std::string& s) {
        double v;
        if (!parse_double(s, v))
          throw ParameterError(path + " = '" + trim(s) + "' is not a number (allowed " + range +
                               ")");
        if (v < min || v > max)
          throw ParameterError(path + " = " + trim(s) + " is outside the allowed range " + range);
        value = v;
      });
}

void ParameterFile::add(const std::string& name, int& value, const std::string& unit, int min,
                        int max, const std::string& doc) {
  const std::string path = path_of(name);
  const std::string range = range_text(min, max);
  declare(name, std::to_string(value),
          doc + " [unit: " + unit + "; allowed: integers in " + range +
              "; default: " + std::to_string(value) + "]",
          [&value, path, range, min, max](const std::string& s) {
            double v;
            if (!parse_double(s, v) || v != std::floor(v))
              throw ParameterError(path + " = '" + trim(s) + "' is not an integer (allowed " +
                                   range + ")");
            if (v < min || v > max)
              throw ParameterError(path + " = " + trim(s) + " is outside the allowed range " +
                                   range);
            value = static_cast<int>(v);
          });
}

void ParameterFile::add(const std::string& name, bool& value, const std::string& doc) {
  const std::string path = path_of(name);
  declare(name, value ? "true" : "false",
          doc + " [allowed: true | false; default: " + (value ? "true" : "false") + "]",
          [&value, path](const std::string& s) {
            const std::string t = trim(s);
            if (t == "true" || t == "yes")
              value = true;
            else if (t == "false" || t == "no")
              value = false;
            else
              throw ParameterError(path + " = '" + t +
                                   "' is not a boolean (allowed: true | false)");
          });
}

void ParameterFile::add_choice(const std::string& name, std::string& value,
                               const std::vector<std::string>& choices, const std::string& doc) {
  const std::string path = path_of(name);
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
  declare(name, value, doc + " [allowed: " + list + "; default: " + value + "]",
          [&value, path, choices, list](const std::string& s) {
            const std::string t = trim(s);
            for (const auto& c : choices)
              if (c == t) {
                value = t;
                return;
              }
            throw ParameterError(path + " = '" + t + "' is not one of the allowed values (" + list +
                                 ")");
          });
}

void ParameterFile::add_text(const std::string& name, std::string& value, const std::string& doc) {
  declare(name, value, doc, [&value](const std::string& s) { value = trim(s); });
}

void ParameterFile::add_list(const std::string& name, std::vector<double>& value,
                             const std::string& unit, double min, double max,
                             const std::string& doc) {
  const std::string path = path_of(name);
  const std::string range = range_text(min, max);
  std::string def;
  for (double v : value) def += (def.empty() ? "" : ", ") + format_number(v);
  const bool may_be_empty = value.empty(); // a list whose default is empty may stay empty
  declare(name, def,
          doc + " [unit: " + unit + "; allowed: comma-separated numbers in " + range +
              (may_be_empty ? ", or empty" : "") + "; default: " + (def.empty() ? "empty" : def) +
              "]",
          [&value, path, range, min, max, may_be_empty](const std::string& s) {
            std::vector<double> out;
            std::stringstream ss(s);
            std::string item;
            while (std::getline(ss, item, ',')) {
              double v;
              if (!parse_double(item, v))
                throw ParameterError(path + " = '" + trim(s) + "': '" + trim(item) +
                                     "' is not a number (allowed " + range + ")");
              if (v < min || v > max)
                throw ParameterError(path + " = '" + trim(s) + "': " + trim(item) +
                                     " is outside the allowed range " + range);
              out.push_back(v);
            }
            if (out.empty() && !may_be_empty)
              throw ParameterError(path + " is empty (allowed " + range + ")");
            value = out;
          });
}

void ParameterFile::rethrow_dealii(const std::exception& e, const std::string& where) const {
  // deal.II's messages span many lines; keep the essence on one line.
  std::string msg = e.what();
  const auto info = msg.find("Additional information:");
  if (info != std::string::npos) msg = msg.substr(info + 23);
  msg = std::regex_replace(msg, std::regex("\\s+"), " ");
  msg = std::regex_replace(msg, std::regex("Stacktrace:.*"), "");
  throw ParameterError(where + ": " + trim(msg));
}

namespace {

/// The text of a parameter file with its `include` lines replaced by the files they name (the
/// path as given, as deal.II reads it), so that a file including itself is an error, not a stack
/// overflow. Messages about an included line name the top file.
std::string expanded_text(const std::string& path, std::vector<std::string>& chain) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ParameterError("parameter file '" + path + "' is a directory, not a file");
  if (!std::filesystem::exists(path, ec))
    throw ParameterError("parameter file '" + path + "' does not exist");
  if (!std::filesystem::is_regular_file(path, ec)) // a device such as /dev/zero never ends
    throw ParameterError("parameter file '" + path + "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParameterError("parameter file '" + path + "' cannot be opened");
  const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end())
    throw ParameterError("parameter file '" + path + "' includes itself (through " + chain.back() +
                         ")");
  if (chain.size() >= 16)
    throw ParameterError("parameter file '" + path + "': includes nested more than 16 deep");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::string text = bytes.str();
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3); // a UTF-8 byte-order mark
  if (const std::string bad = first_non_text(text); !bad.empty())
    throw ParameterError("parameter file '" + path + "' is not a text file (" + bad + ")");
  chain.push_back(canonical);
  std::istringstream lines(text);
  std::string out;
  for (std::string line; std::getline(lines, line);) {
    const std::string t = trim(line);
    // deal.II 9.4 reads both spellings.
    const std::string word = t.substr(0, 8);
    if (word == "include " || word == "include\t" || word == "INCLUDE " || word == "INCLUDE\t") {
      std::string name = trim(t.substr(8));
      if (const auto hash = name.find('#'); hash != std::string::npos)
        name = trim(name.substr(0, hash));
      out += expanded_text(name, chain);
    } else {
      out += line + "\n";
    }
  }
  chain.pop_back();
  return out;
}

/// Whether a parameter text assigns anything (not only blank lines and comments).
bool has_assignments(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::string t = trim(line.substr(0, line.find('#')));
    if (!t.empty()) return true;
  }
  return false;
}

} // namespace

void ParameterFile::parse_file(const std::string& path) {
  std::vector<std::string> chain;
  const std::string text = expanded_text(path, chain);
  if (!has_assignments(text))
    throw ParameterError("parameter file '" + path +
                         "' is empty (no 'set' lines); run without a case file for the default "
                         "case");
  try {
    std::istringstream stream(text);
    prm_.parse_input(stream, path, "", false);
  } catch (const ParameterError& e) {
    throw ParameterError(std::string(e.what()) + " (in " + path + ")");
  } catch (const std::exception& e) {
    rethrow_dealii(e, path);
  }
}

void ParameterFile::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ParameterError("--set '" + assignment + "' is not of the form section/name=value");
  const std::string key = trim(assignment.substr(0, eq)), value = trim(assignment.substr(eq + 1));
  // One assignment a --set: a line break would smuggle a second one into the parameter text.
  if (assignment.find_first_of("\n\r") != std::string::npos)
    throw ParameterError("--set '" + key +
                         "': the value holds a line break (one assignment, "
                         "section/name=value, a --set)");
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '/')) parts.push_back(trim(p));
  if (parts.size() < 2 || key.back() == '/' ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& x) { return x.empty(); }))
    throw ParameterError("--set '" + assignment + "': '" + key +
                         "' is not a parameter path of the form section/name (see ratchet "
                         "parameters)");
  // A one-line parameter file does the lookup, so unknown names fail the same way as in files.
  std::string text;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) text += "subsection " + parts[k] + "\n";
  text += "set " + parts.back() + " = " + value + "\n";
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) text += "end\n";
  try {
    prm_.parse_input_from_string(text, "", false);
  } catch (const ParameterError& e) {
    throw ParameterError(std::string(e.what()) + " (from --set)");
  } catch (const std::exception& e) {
    rethrow_dealii(e, "--set " + key);
  }
}

std::string ParameterFile::print() const {
  std::ostringstream out;
  prm_.print_parameters(out, dealii::ParameterHandler::PRM |
                                 dealii::ParameterHandler::KeepDeclarationOrder);
  return out.str();
}

} // namespace ratchet::io
