// SPDX-License-Identifier: MIT
#pragma once
// deal.II ParameterHandler behind the project's ParameterRegistry: reads .prm files, applies
// command-line overrides, prints the documented parameter file. Every value is checked by our
// own converters so that an error names the parameter, the value and the allowed range.

#include "coupling/base/parameter_error.h"
#include "coupling/base/parameter_registry.h"

#include <deal.II/base/parameter_handler.h>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ratchet::io {

/// A finite number and nothing else but surrounding blanks: how parameter values are read.
bool parse_double(const std::string& text, double& out);

using ratchet::format_number;
using ratchet::ParameterError;

class ParameterFile : public ParameterRegistry {
public:
  void enter(const std::string& subsection) override;
  void leave() override;
  void add(const std::string& name, double& value, const std::string& unit, double min, double max,
           const std::string& doc) override;
  void add(const std::string& name, int& value, const std::string& unit, int min, int max,
           const std::string& doc) override;
  void add(const std::string& name, bool& value, const std::string& doc) override;
  void add_choice(const std::string& name, std::string& value,
                  const std::vector<std::string>& choices, const std::string& doc) override;
  void add_text(const std::string& name, std::string& value, const std::string& doc) override;
  void add_list(const std::string& name, std::vector<double>& value, const std::string& unit,
                double min, double max, const std::string& doc) override;

  /// Read a .prm file. Throws ParameterError.
  void parse_file(const std::string& path);
  /// Apply "subsection/.../name=value". Throws ParameterError.
  void apply_override(const std::string& assignment);
  /// The full parameter file with documentation, current values and defaults.
  std::string print() const;
  /// Every parameter's current value as ("section/name", text), in declaration order.
  std::vector<std::pair<std::string, std::string>> values() const;

private:
  void declare(const std::string& name, const std::string& default_value, const std::string& doc,
               std::function<void(const std::string&)> convert);
  std::string path_of(const std::string& name) const;
  [[noreturn]] void rethrow_dealii(const std::exception& e, const std::string& where) const;

  dealii::ParameterHandler prm_;
  std::vector<std::string> section_;
  std::vector<std::pair<std::vector<std::string>, std::string>> declared_; ///< (section, name)
};

} // namespace ratchet::io
