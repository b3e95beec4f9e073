// SPDX-License-Identifier: MIT
#include "coupling/jobs/output_folder.h"

#include "coupling/base/atomic_file.h"

#include <fstream>
#include <sstream>

namespace ratchet {

namespace fs = std::filesystem;

OutputFolder::OutputFolder(fs::path dir) : dir_(std::move(dir)) {
  fs::create_directories(dir_);
  std::ifstream in(dir_ / manifest_name);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) recorded_.insert(line);
}

fs::path OutputFolder::file(const std::string& relative) {
  const fs::path p = dir_ / relative;
  fs::create_directories(p.parent_path());
  if (recorded_.insert(relative).second) save_manifest();
  return p;
}

void OutputFolder::write(const std::string& relative, const std::string& bytes) {
  write_file_atomically(file(relative).string(), bytes);
}

void OutputFolder::remove_recorded() {
  std::set<fs::path> parents;
  for (const std::string& relative : recorded_) {
    const fs::path p = dir_ / relative;
    std::error_code ignored;
    if (fs::is_regular_file(p)) fs::remove(p, ignored);
    for (fs::path q = p.parent_path(); q != dir_ && q.has_relative_path(); q = q.parent_path())
      parents.insert(q);
  }
  // Deepest first; a folder that still holds a user's file stays.
  for (auto it = parents.rbegin(); it != parents.rend(); ++it) {
    std::error_code ignored;
    if (fs::is_directory(*it) && fs::is_empty(*it)) fs::remove(*it, ignored);
  }
  recorded_.clear();
  save_manifest();
}

void OutputFolder::save_manifest() const {
  std::ostringstream s;
  for (const std::string& r : recorded_) s << r << "\n";
  write_file_atomically((dir_ / manifest_name).string(), s.str());
}

} // namespace ratchet
