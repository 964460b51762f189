// SPDX-License-Identifier: MIT
#pragma once
// Reading a whole input file as text, with a message that says what went wrong.
#include <filesystem>
#include <string>
#include <string_view>

namespace vibroimpact {

/// The file's bytes. Throws InputError "PATH: cannot open the WHAT: REASON", REASON being
/// "it is a directory" for a directory, else the operating system's error (strerror), e.g.
/// "No such file or directory", "Permission denied".
std::string read_input_file(const std::filesystem::path& path, std::string_view what);

}  // namespace vibroimpact
