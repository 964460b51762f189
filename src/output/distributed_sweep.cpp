// SPDX-License-Identifier: MIT
#include "vibroimpact/output/distributed_sweep.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {
namespace {

/// The branch steps rank 0 already has, as store lines: a worker continuing a branch needs
/// its last step (and its length).
std::string branch_context(const SweepResults& done) {
  std::string text;
  for (const auto* branch : {&done.up, &done.down})
    for (const auto& s : *branch) text += sweep_record_line(SweepRecord{std::nullopt, s});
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

DistributedSweepRun run_sweep_distributed(const CaseFile& base, const SweepDefinition& def, SweepResults done,
                                          const DistributedSweepOptions& run) {
  def.validate();
  const bool coordinator = distributed::job().rank == 0;
  std::string context = coordinator ? branch_context(done) : std::string();
  DistributedSweepRun out;
  out.started = distributed::share_from_rank0(context);
  if (!out.started) return out;
  if (!coordinator) done = results_from_context(def, context);
  if (done.points.size() != def.point_count()) done.points.resize(def.point_count());

  const std::vector<std::uint64_t> units = sweep_units_to_do(def, done);
  const std::size_t total = sweep_records_to_do(def, done);
  std::size_t received = 0;
  const distributed::ComputeUnit compute = [&](std::uint64_t unit, const distributed::EmitPiece& emit) {
    compute_sweep_unit(
        base, def, done, unit, [&](SweepRecord r) { emit(sweep_record_line(r)); }, run.cancel);
  };
  SweepResults& results = out.results;
  if (coordinator) results = done;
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
  out.load = distributed::run_work_pool(units, compute, receive, {.threads = run.threads, .cancel = run.cancel});
  return out;
}

}  // namespace vibroimpact
