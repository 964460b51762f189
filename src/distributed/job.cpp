// SPDX-License-Identifier: MIT
// The job of this process: MPI started only under an MPI launcher, finalised at exit.
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "mpi_job.hpp"
#include "vibroimpact/distributed/work_pool.hpp"

namespace vibroimpact::distributed {

#ifdef VIBROIMPACT_HAVE_MPI
namespace {

bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

/// MPI for the life of the process (destroyed after main returns: MPI_Finalize).
struct MpiSession {
  JobPlace place;
  MPI_Comm comm = MPI_COMM_NULL;

  MpiSession() {
    if (!started_by_mpi_launcher()) return;
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Init_thread failed");
    if (provided < MPI_THREAD_FUNNELED)
      throw std::runtime_error("the MPI library does not support MPI_THREAD_FUNNELED (threads within a rank)");
    MPI_Comm_dup(MPI_COMM_WORLD, &comm);
    MPI_Comm_rank(comm, &place.rank);
    MPI_Comm_size(comm, &place.size);
    place.mpi = true;
  }
  ~MpiSession() {
    if (!place.mpi) return;
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) return;
    MPI_Comm_free(&comm);
    MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

MpiSession& session() {
  static MpiSession s;
  return s;
}

}  // namespace

MPI_Comm job_communicator() { return session().comm; }

void send_message(int destination, Tag tag, std::uint64_t head, const std::string& payload) {
  std::string buffer(sizeof head + payload.size(), '\0');
  std::memcpy(buffer.data(), &head, sizeof head);
  std::memcpy(buffer.data() + sizeof head, payload.data(), payload.size());
  MPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, destination, static_cast<int>(tag),
           job_communicator());
}

bool receive_message(int source, Message& message) {
  int waiting = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, job_communicator(), &waiting, &status);
  if (!waiting) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string buffer(static_cast<std::size_t>(count), '\0');
  MPI_Recv(buffer.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, job_communicator(), MPI_STATUS_IGNORE);
  if (buffer.size() < sizeof message.head) throw std::runtime_error("work pool: short MPI message");
  message.source = status.MPI_SOURCE;
  message.tag = static_cast<Tag>(status.MPI_TAG);
  std::memcpy(&message.head, buffer.data(), sizeof message.head);
  message.payload = buffer.substr(sizeof message.head);
  return true;
}

bool mpi_built() { return true; }

const JobPlace& job() { return session().place; }

bool share_from_rank0(std::string& text, bool ok) {
  if (!job().mpi) return ok;
  unsigned long long head[2] = {ok ? 1ULL : 0ULL, text.size()};
  MPI_Bcast(head, 2, MPI_UNSIGNED_LONG_LONG, 0, job_communicator());
  text.resize(static_cast<std::size_t>(head[1]));
  if (!text.empty()) MPI_Bcast(text.data(), static_cast<int>(text.size()), MPI_BYTE, 0, job_communicator());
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
