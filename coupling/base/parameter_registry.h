// SPDX-License-Identifier: MIT
#pragma once
// Parameters are declared next to the code that uses them, through this interface, so that the
// DEM core needs no deal.II. The application binds it to deal.II's ParameterHandler.

#include <string>
#include <vector>

namespace ratchet {

/// A place to register parameters: each one bound to a variable that holds its default.
/// Every numeric parameter carries its unit and closed allowed range [min, max].
class ParameterRegistry {
public:
  virtual ~ParameterRegistry() = default;

  virtual void enter(const std::string& subsection) = 0;
  virtual void leave() = 0;

  virtual void add(const std::string& name, double& value, const std::string& unit, double min,
                   double max, const std::string& doc) = 0;
  virtual void add(const std::string& name, int& value, const std::string& unit, int min, int max,
                   const std::string& doc) = 0;
  virtual void add(const std::string& name, bool& value, const std::string& doc) = 0;
  /// One word out of a fixed list.
  virtual void add_choice(const std::string& name, std::string& value,
                          const std::vector<std::string>& choices, const std::string& doc) = 0;
  /// Free text, typically a file name; empty allowed.
  virtual void add_text(const std::string& name, std::string& value, const std::string& doc) = 0;
  /// Comma-separated list of numbers, each within [min, max].
  virtual void add_list(const std::string& name, std::vector<double>& value,
                        const std::string& unit, double min, double max,
                        const std::string& doc) = 0;
};

/// RAII subsection scope for a registry.
class RegistrySection {
public:
  RegistrySection(ParameterRegistry& r, const std::string& name) : r_(r) { r_.enter(name); }
  ~RegistrySection() { r_.leave(); }
  RegistrySection(const RegistrySection&) = delete;
  RegistrySection& operator=(const RegistrySection&) = delete;

private:
  ParameterRegistry& r_;
};

} // namespace ratchet
