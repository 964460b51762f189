// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>

#include <fmt/format.h>

namespace vibroimpact {
namespace {

/// The operating system's reason for a failed write ("No space left on device", ...).
std::string os_error(int error) { return error != 0 ? std::strerror(error) : "write failed"; }

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw OutputError(fmt::format("cannot create folder {}: {}", path.parent_path().string(), ec.message()));
  }
  // A unique name next to the target, so concurrent writers never share a temporary file.
  std::random_device rd;
  const fs::path tmp = path.string() + fmt::format(".tmp{:08x}", rd());
  try {
    {
      errno = 0;
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw OutputError(fmt::format("cannot write {}: {}", tmp.string(), os_error(errno)));
      write(out);
      out.flush();
      if (!out) throw OutputError(fmt::format("cannot write {}: {}", tmp.string(), os_error(errno)));
      out.close();
      if (!out) throw OutputError(fmt::format("cannot write {}: {}", tmp.string(), os_error(errno)));
    }
    fs::rename(tmp, path, ec);
    if (ec) throw OutputError(fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()));
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(
      path, [content](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace vibroimpact
