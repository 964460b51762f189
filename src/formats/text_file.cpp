// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

std::string read_input_file(const std::filesystem::path& path, std::string_view what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: cannot open the {}: it is a directory", path.string(), what));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(fmt::format("{}: cannot open the {}: {}", path.string(), what,
                                 error != 0 ? std::strerror(error) : "unreadable"));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: cannot read the {}: {}", path.string(), what, std::strerror(errno)));
  return buffer.str();
}

}  // namespace vibroimpact
