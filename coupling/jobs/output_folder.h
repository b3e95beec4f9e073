// SPDX-License-Identifier: MIT
#pragma once
// A run's output folder. Every file Ratchet writes there is recorded in a manifest
// (.ratchet-manifest, one relative path a line), so that --force removes exactly what an
// earlier run wrote and never a user's own file.

#include <filesystem>
#include <set>
#include <string>

namespace ratchet {

class OutputFolder {
public:
  static constexpr const char* manifest_name = ".ratchet-manifest";

  /// Open (and create) `dir`, reading the manifest an earlier run left there.
  explicit OutputFolder(std::filesystem::path dir);
  const std::filesystem::path& path() const { return dir_; }
  /// `relative` under the folder, recorded in the manifest (its parent folders created).
  std::filesystem::path file(const std::string& relative);
  /// Write a file atomically (temporary file and rename) and record it.
  void write(const std::string& relative, const std::string& bytes);
  /// Remove every file the manifest lists, and folders left empty by that.
  void remove_recorded();
  bool records(const std::string& relative) const { return recorded_.count(relative) > 0; }

private:
  void save_manifest() const;
  std::filesystem::path dir_;
  std::set<std::string> recorded_;
};

} // namespace ratchet
