// SPDX-License-Identifier: MIT
#pragma once
// Files that readers never see half-written.

#include <string>

namespace ratchet {

/// Write `bytes` to path via a temporary file in the same folder and a rename. Throws
/// std::runtime_error naming the file if it cannot be written.
void write_file_atomically(const std::string& path, const std::string& bytes);

} // namespace ratchet
