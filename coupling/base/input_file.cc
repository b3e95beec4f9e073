// SPDX-License-Identifier: MIT
#include "coupling/base/input_file.h"

#include <filesystem>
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

} // namespace ratchet
