// SPDX-License-Identifier: MIT
#include "vibroimpact/output/run_folder.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/atomic_file.hpp"

namespace vibroimpact {

namespace {

namespace fs = std::filesystem;

std::set<std::string> regular_files(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file(ec)) names.insert(entry.path().filename().string());
  return names;
}

/// A manifest line names a file of the folder itself: no separator, not "." or "..".
bool plain_file_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name != RunFolder::kManifestName;
}

}  // namespace

RunFolder RunFolder::begin(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("cannot create folder {}: {}", dir.string(), ec.message()));
  std::ifstream manifest(dir / kManifestName);
  std::string name;
  while (std::getline(manifest, name)) {
    if (!plain_file_name(name)) continue;
    fs::remove(dir / name, ec);
    if (ec)
      throw OutputError(
          fmt::format("cannot remove {} of the previous run in {}: {}", name, dir.string(), ec.message()));
  }
  RunFolder folder;
  folder.dir_ = dir;
  folder.foreign_ = regular_files(dir);
  folder.foreign_.erase(kManifestName);
  return folder;
}

void RunFolder::commit() const {
  std::string text;
  for (const std::string& name : regular_files(dir_))
    if (plain_file_name(name) && !foreign_.count(name) && name.find(".tmp") == std::string::npos) text += name + "\n";
  write_file_atomically(dir_ / kManifestName, text);
}

}  // namespace vibroimpact
