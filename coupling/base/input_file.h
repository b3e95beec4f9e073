// SPDX-License-Identifier: MIT
#pragma once
// Opening the files a case refers to (state files, sidewall polylines, closure tables) with one
// message for each way it can go wrong, and splitting their comma-separated lines.

#include <fstream>
#include <string>
#include <vector>

namespace ratchet {

/// The file named by `what` (e.g. "channel/sidewall file = walls.txt") opened for reading;
/// throws std::invalid_argument "<what> does not exist", "... is a directory", "... is not a
/// regular file" or "... cannot be opened".
std::ifstream open_input_file(const std::string& what, const std::string& path);

/// The cells of a comma-separated line, each trimmed of blanks and a carriage return.
std::vector<std::string> split_csv(const std::string& line);

} // namespace ratchet
