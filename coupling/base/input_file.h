// SPDX-License-Identifier: MIT
#pragma once
// Opening the files a case refers to (state files, sidewall polylines, closure tables) with one
// message for each way it can go wrong.

#include <fstream>
#include <string>

namespace ratchet {

/// The file named by `what` (e.g. "channel/sidewall file = walls.txt") opened for reading;
/// throws std::invalid_argument "<what> does not exist", "... is a directory", "... is not a
/// regular file" or "... cannot be opened".
std::ifstream open_input_file(const std::string& what, const std::string& path);

} // namespace ratchet
