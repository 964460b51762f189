// SPDX-License-Identifier: MIT
#pragma once
// One run per output folder. A command that writes into a folder which holds an earlier run
// first removes exactly the files that earlier run wrote, read from the manifest
// FOLDER/.vibroimpact-files it left; files the tool did not write are never touched. After
// the new run has written its files it lists them in the manifest. So a folder never mixes
// two runs (no stale figures, report or attractor_N files beside new ones).
#include <filesystem>
#include <set>
#include <string>

namespace vibroimpact {

class RunFolder {
 public:
  static constexpr const char* kManifestName = ".vibroimpact-files";

  /// Removes the files of the previous run (manifest entries: plain file names in `dir`,
  /// nothing outside it) and notes the files that remain, which are not this run's. Creates
  /// `dir`. Throws OutputError when a listed file cannot be removed.
  static RunFolder begin(const std::filesystem::path& dir);

  /// Writes the manifest: the regular files now in the folder that were not there at
  /// begin(). Throws OutputError when it cannot be written.
  void commit() const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::set<std::string> foreign_;  // files present at begin() that the previous run did not write
};

}  // namespace vibroimpact
