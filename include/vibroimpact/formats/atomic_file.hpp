// SPDX-License-Identifier: MIT
#pragma once
// Writing output files so that an interrupted run never leaves a half-written file: the
// content goes to a temporary file next to the target, which is then renamed over it
// (rename is atomic within one file system).
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

/// Streams the content through `write`, then renames the temporary file to `path`. Creates
/// missing parent folders. Throws OutputError naming the path when anything fails; the
/// temporary file is removed then, and `path` is left as it was.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// The same for ready-made content.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace vibroimpact
