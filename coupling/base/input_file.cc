// SPDX-License-Identifier: MIT
#include "coupling/base/input_file.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace ratchet {

std::ifstream open_input_file(const std::string& what, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::invalid_argument(what + " does not exist");
  // An ifstream opens a directory without complaint and then reads nothing; a device such as
  // /dev/zero never ends.
  if (fs::is_directory(status)) throw std::invalid_argument(what + " is a directory");
  if (!fs::is_regular_file(status)) throw std::invalid_argument(what + " is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(what + " cannot be opened");
  return in;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return out;
}

} // namespace ratchet
