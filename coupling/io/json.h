// SPDX-License-Identifier: MIT
#pragma once
// JSON for summary.json and what reads it back (tests, calibration): nlohmann::json (Debian
// nlohmann-json3-dev), keys in insertion order. Non-finite numbers are written as null.

#include <nlohmann/json.hpp>
#include <string>

namespace ratchet::io {

using Json = nlohmann::ordered_json;

/// Parse a JSON file; throws std::runtime_error naming the file.
Json read_json(const std::string& path);

} // namespace ratchet::io
