// SPDX-License-Identifier: MIT
#pragma once
// The MPI side of the job, for this layer's sources only (only compiled with MPI).
#ifdef VIBROIMPACT_HAVE_MPI
#include <mpi.h>

#include <cstdint>
#include <string>

namespace vibroimpact::distributed {

/// The job's own communicator (a duplicate of MPI_COMM_WORLD, so that nothing else sharing
/// the process mixes its messages with ours). Valid when job().mpi.
MPI_Comm job_communicator();

/// Message tags of the work pool.
enum class Tag : int { Request = 1, Assign = 2, Stop = 3, Piece = 4, Done = 5, Failed = 6 };

/// A message: a 64-bit head (a unit, a thread count) and a byte payload.
struct Message {
  int source = 0;
  Tag tag = Tag::Stop;
  std::uint64_t head = 0;
  std::string payload;
};

void send_message(int destination, Tag tag, std::uint64_t head, const std::string& payload = {});
/// A waiting message from `source` (MPI_ANY_SOURCE: from anyone), if there is one.
bool receive_message(int source, Message& message);

}  // namespace vibroimpact::distributed
#endif
