// SPDX-License-Identifier: MIT
#include "vibroimpact/output/distributed_sweep.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {
namespace {

/// What the workers of seed pass `pass` need from rank 0, as store lines: the branch steps
/// (a worker continuing a branch needs its last step and its length) and the finished points
/// of the earlier passes (the seeds of this pass's points).
std::string pass_context(const SweepDefinition& def, const SweepResults& done, int pass) {
  std::string text;
  for (const auto* branch : {&done.up, &done.down})
    for (const auto& s : *branch) text += sweep_record_line(SweepRecord{std::nullopt, s});
  for (std::size_t p = 0; p < done.points.size(); ++p)
    if (done.points[p] && seed_pass(def, p) < pass) text += sweep_record_line(SweepRecord{done.points[p], std::nullopt});
  return text;
}

SweepResults results_from_context(const SweepDefinition& def, const std::string& text) {
  SweepResults r = SweepResults::empty_for(def);
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    SweepRecord record;
    if (nl == std::string::npos || !parse_sweep_record_line(std::string_view(text).substr(pos, nl + 1 - pos), record))
      throw std::runtime_error("distributed sweep: rank 0 sent a malformed branch record");
    file_sweep_record(r, std::move(record));
    pos = nl + 1;
  }
  return r;
}

}  // namespace

void refuse_distributed_sweep_start() {
  std::string nothing;
  distributed::share_from_rank0(nothing, false);
}

namespace {

/// Adds one pass's loads to the run's (per rank: units, busy and CPU time; the wall times).
void add_load(distributed::WorkPoolReport& total, const distributed::WorkPoolReport& pass) {
  if (total.ranks.size() < pass.ranks.size()) total.ranks.resize(pass.ranks.size());
  for (std::size_t i = 0; i < pass.ranks.size(); ++i) {
    distributed::RankLoad& t = total.ranks[i];
    t.rank = pass.ranks[i].rank;
    t.threads = pass.ranks[i].threads;
    t.units += pass.ranks[i].units;
    t.busy_s += pass.ranks[i].busy_s;
    t.cpu_s += pass.ranks[i].cpu_s;
  }
  total.wall_s += pass.wall_s;
  total.max_unit_s = std::max(total.max_unit_s, pass.max_unit_s);
}

}  // namespace

DistributedSweepRun run_sweep_distributed(const CaseFile& base, const SweepDefinition& def, SweepResults done,
                                          const DistributedSweepOptions& run) {
  def.validate();
  const bool coordinator = distributed::job().rank == 0;
  DistributedSweepRun out;
  SweepResults& results = out.results;
  if (coordinator) results = std::move(done);
  if (results.points.size() != def.point_count()) results.points.resize(def.point_count());
  const std::size_t total = coordinator ? sweep_records_to_do(def, results) : 0;
  std::size_t received = 0;
  // One work pool per seed pass (sweep.hpp); before each, rank 0 sends what the pass reads.
  for (int pass = 0; pass < seed_passes(def); ++pass) {
    std::string context = coordinator ? pass_context(def, results, pass) : std::string();
    const bool go = !(run.cancel && run.cancel->load());
    const bool started = distributed::share_from_rank0(context, go);
    if (pass == 0) out.started = started;
    if (!started) break;
    SweepResults worker_done;
    if (!coordinator) worker_done = results_from_context(def, context);
    const SweepResults& reads = coordinator ? results : worker_done;
    std::vector<std::uint64_t> units;
    for (std::uint64_t u : sweep_units_to_do(def, results))
      if (u >= def.point_count() ? pass == 0 : seed_pass(def, static_cast<std::size_t>(u)) == pass) units.push_back(u);
    const distributed::ComputeUnit compute = [&](std::uint64_t unit, const distributed::EmitPiece& emit) {
      compute_sweep_unit(
          base, def, reads, unit, [&](SweepRecord r) { emit(sweep_record_line(r)); }, run.cancel);
    };
    const distributed::ReceivePieces receive = [&](std::span<const distributed::Piece> pieces) {
      std::vector<SweepRecord> records(pieces.size());
      for (std::size_t i = 0; i < pieces.size(); ++i)
        if (!parse_sweep_record_line(pieces[i].bytes, records[i]))
          throw std::runtime_error(
              fmt::format("distributed sweep: the record of unit {} arrived damaged", pieces[i].unit));
      if (run.on_records) run.on_records(records);
      for (auto& r : records) file_sweep_record(results, std::move(r));
      received += records.size();
      if (run.on_progress) run.on_progress(received, total);
    };
    try {
      add_load(out.load, distributed::run_work_pool(units, compute, receive,
                                                    {.threads = run.threads, .cancel = run.cancel}));
    } catch (...) {
      // The other ranks wait for the next pass's context: tell them there is none.
      if (coordinator && pass + 1 < seed_passes(def)) {
        std::string none;
        distributed::share_from_rank0(none, false);
      }
      throw;
    }
  }
  if (!coordinator) results = SweepResults{};
  return out;
}

}  // namespace vibroimpact
