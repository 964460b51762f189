// SPDX-License-Identifier: MIT
// distributed::run_work_pool in one process (the path of a build without MPI, and of rank 0's
// own threads): every unit computed once, every piece received, in any thread count; a
// failing unit and a failing receiver stop the run and are rethrown; cancellation returns.
// Under mpirun the same code is checked end to end by tests/mpi/mpi_sweep_test.py.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include "vibroimpact/distributed/work_pool.hpp"

namespace vd = vibroimpact::distributed;

namespace {

std::vector<std::uint64_t> iota_units(std::size_t n, std::uint64_t first = 100) {
  std::vector<std::uint64_t> u(n);
  std::iota(u.begin(), u.end(), first);
  return u;
}

}  // namespace

TEST(WorkPool, EveryUnitOnceWithAllItsPiecesForAnyThreadCount) {
  const auto units = iota_units(57);
  for (unsigned threads : {1u, 2u, 5u}) {
    std::map<std::uint64_t, std::string> got;
    const vd::ComputeUnit compute = [](std::uint64_t unit, const vd::EmitPiece& emit) {
      // Unit u emits u % 3 pieces: units with no result and units with several are both legal.
      for (std::uint64_t i = 0; i < unit % 3; ++i) emit(std::to_string(unit) + "." + std::to_string(i));
    };
    std::size_t pieces = 0;
    const vd::ReceivePieces receive = [&](std::span<const vd::Piece> batch) {
      for (const auto& p : batch) {
        got[p.unit] += p.bytes + ";";
        ++pieces;
      }
    };
    const vd::WorkPoolReport report = vd::run_work_pool(units, compute, receive, {.threads = threads});
    std::size_t expected_pieces = 0;
    for (auto u : units) {
      expected_pieces += u % 3;
      std::string want;
      for (std::uint64_t i = 0; i < u % 3; ++i) want += std::to_string(u) + "." + std::to_string(i) + ";";
      EXPECT_EQ(got[u], want) << "unit " << u << ", " << threads << " threads";  // pieces of a unit stay in order
    }
    EXPECT_EQ(pieces, expected_pieces);
    ASSERT_EQ(report.ranks.size(), 1u);
    EXPECT_EQ(report.ranks[0].units, units.size());
    EXPECT_EQ(report.ranks[0].threads, threads);
  }
}

TEST(WorkPool, FailingUnitStopsTheRunAndIsRethrownAfterTheUnitsInFlight) {
  const auto units = iota_units(200, 0);
  std::atomic<int> computed{0};
  std::size_t received = 0;
  const vd::ComputeUnit compute = [&](std::uint64_t unit, const vd::EmitPiece& emit) {
    if (unit == 3) throw std::runtime_error("unit 3 failed");
    ++computed;
    emit("x");
  };
  const vd::ReceivePieces receive = [&](std::span<const vd::Piece> batch) { received += batch.size(); };
  EXPECT_THROW(
      {
        try {
          vd::run_work_pool(units, compute, receive, {.threads = 2});
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "unit 3 failed");
          throw;
        }
      },
      std::runtime_error);
  // Nothing finished is lost: every computed unit's piece was received.
  EXPECT_EQ(received, static_cast<std::size_t>(computed.load()));
  EXPECT_LT(computed.load(), 200);
}

TEST(WorkPool, FailingReceiverIsRethrown) {
  const vd::ComputeUnit compute = [](std::uint64_t, const vd::EmitPiece& emit) { emit("x"); };
  const vd::ReceivePieces receive = [](std::span<const vd::Piece>) { throw std::invalid_argument("disk full"); };
  EXPECT_THROW(vd::run_work_pool(iota_units(20), compute, receive, {.threads = 2}), std::invalid_argument);
}

TEST(WorkPool, CancelledRunReturnsWithoutHandingOutTheRest) {
  std::atomic<bool> cancel{false};
  std::atomic<int> computed{0};
  const vd::ComputeUnit compute = [&](std::uint64_t, const vd::EmitPiece&) {
    if (++computed == 5) cancel.store(true);
  };
  const vd::WorkPoolReport report = vd::run_work_pool(iota_units(1000), compute, [](std::span<const vd::Piece>) {},
                                                      {.threads = 1, .cancel = &cancel});
  EXPECT_LT(computed.load(), 1000);
  EXPECT_EQ(report.ranks[0].units, static_cast<std::size_t>(computed.load()));
}

TEST(WorkPool, OutsideAnMpiLaunchThisProcessIsTheWholeJob) {
  // ctest does not start this test with mpirun: rank 0 of 1, MPI untouched.
  const vd::JobPlace& job = vd::job();
  EXPECT_EQ(job.rank, 0);
  EXPECT_EQ(job.size, 1);
  EXPECT_FALSE(job.mpi);
  std::string text = "context";
  EXPECT_TRUE(vd::share_from_rank0(text));
  EXPECT_EQ(text, "context");
}
