// SPDX-License-Identifier: MIT
#include "coupling/io/json.h"

#include <fstream>
#include <stdexcept>

namespace ratchet::io {

Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  try {
    return Json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

} // namespace ratchet::io
