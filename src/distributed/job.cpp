// SPDX-License-Identifier: MIT
// The job of this process: MPI started only under an MPI launcher, finalised at exit. The MPI
// calls go through the module vibroimpact-mpi.so, opened then (mpi_backend.hpp says why).
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#ifdef VIBROIMPACT_HAVE_MPI
#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "mpi_backend.hpp"
#endif

#include "mpi_job.hpp"
#include "vibroimpact/distributed/work_pool.hpp"

namespace vibroimpact::distributed {

bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

#ifdef VIBROIMPACT_HAVE_MPI
namespace {

// Where the MPI module may be: beside the running executable (the build tree), in the
// install tree of the running executable, then where `cmake --install` puts it, then where
// this build made it (tests, the Python module).
std::vector<std::string> mpi_module_candidates() {
  std::vector<std::string> paths;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back((self.parent_path() / "vibroimpact-mpi.so").string());
    // An install under another prefix than the configured one: bin/../<libdir>/vibroimpact/.
    paths.push_back((self.parent_path().parent_path() / VIBROIMPACT_MPI_MODULE_RELATIVE).string());
  }
  for (const char* path : {VIBROIMPACT_MPI_MODULE_INSTALLED, VIBROIMPACT_MPI_MODULE_BUILT})
    if (std::find(paths.begin(), paths.end(), path) == paths.end()) paths.emplace_back(path);
  return paths;
}

const VibroimpactMpiBackend& open_mpi_module() {
  std::string tried;
  for (const std::string& path : mpi_module_candidates()) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path + ": no such file";
      continue;
    }
    // RTLD_GLOBAL: MPI's own components (opened by MPI later) resolve MPI's symbols.
    void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
    const char* problem = module ? nullptr : ::dlerror();
    auto entry = module ? reinterpret_cast<VibroimpactMpiBackendEntry>(::dlsym(module, kVibroimpactMpiBackendSymbol))
                        : nullptr;
    const VibroimpactMpiBackend* backend = entry ? entry() : nullptr;
    if (backend && backend->version == kVibroimpactMpiBackendVersion) return *backend;
    tried += "\n  " + path + ": " +
             (problem ? std::string(problem) : backend ? "built for another version of vibroimpact" : "not the MPI module");
  }
  throw std::runtime_error("started by an MPI launcher, but the MPI module of vibroimpact cannot be loaded:" + tried);
}

/// MPI for the life of the process (destroyed after main returns: MPI_Finalize).
struct MpiSession {
  JobPlace place;
  const VibroimpactMpiBackend* mpi = nullptr;

  MpiSession() {
    if (!started_by_mpi_launcher()) return;
    mpi = &open_mpi_module();
    char error[256] = {};
    if (mpi->start(&place.rank, &place.size, error, sizeof error) != 0) throw std::runtime_error(error);
    place.mpi = true;
  }
  ~MpiSession() {
    if (place.mpi) mpi->finish();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

MpiSession& session() {
  static MpiSession s;
  return s;
}

const VibroimpactMpiBackend& mpi() { return *session().mpi; }

}  // namespace

void send_message(int destination, Tag tag, std::uint64_t head, const std::string& payload) {
  std::string buffer(sizeof head + payload.size(), '\0');
  std::memcpy(buffer.data(), &head, sizeof head);
  std::memcpy(buffer.data() + sizeof head, payload.data(), payload.size());
  mpi().send(destination, static_cast<int>(tag), buffer.data(), buffer.size());
}

bool receive_message(int source, Message& message) {
  static_assert(kAnySource == kVibroimpactMpiAnySource);
  int from = 0;
  int tag = 0;
  std::size_t count = 0;
  if (!mpi().probe(source, &from, &tag, &count)) return false;
  std::string buffer(count, '\0');
  mpi().receive(from, tag, buffer.data(), buffer.size());
  if (buffer.size() < sizeof message.head) throw std::runtime_error("work pool: short MPI message");
  message.source = from;
  message.tag = static_cast<Tag>(tag);
  std::memcpy(&message.head, buffer.data(), sizeof message.head);
  message.payload = buffer.substr(sizeof message.head);
  return true;
}

bool mpi_built() { return true; }

const JobPlace& job() { return session().place; }

bool share_from_rank0(std::string& text, bool ok) {
  if (!job().mpi) return ok;
  unsigned long long head[2] = {ok ? 1ULL : 0ULL, text.size()};
  mpi().broadcast_from_rank0(head, sizeof head);
  text.resize(static_cast<std::size_t>(head[1]));
  if (!text.empty()) mpi().broadcast_from_rank0(text.data(), text.size());
  return head[0] == 1;
}

#else

bool mpi_built() { return false; }

const JobPlace& job() {
  static const JobPlace place;
  return place;
}

bool share_from_rank0(std::string&, bool ok) { return ok; }

#endif

}  // namespace vibroimpact::distributed
