// SPDX-License-Identifier: MIT
// Running a basin map: the seed pass, then the rows (units of work) in parallel, handed to
// the caller as records, stopped on cancellation or on a failed unit.
#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <numbers>

#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {
namespace {

BasinCell cell_of(const RegimeReport& r) {
  BasinCell c;
  c.regime = r.regime;
  c.multiplicity = r.multiplicity;
  c.captured_by = r.captured_by;
  c.max_impact_force_n = r.max_impact_force_n;
  c.max_support_force_n = r.max_support_force_n;
  c.frame_amplitude_m = r.frame_amplitude_m;
  c.impacts_per_cycle = r.impacts_per_cycle;
  c.period_residual = r.period_residual;
  c.transient_periods = r.transient_periods;
  c.settled = r.settled;
  if (r.captured_by < 0) c.stroboscope = r.stroboscope;
  return c;
}

/// The report a seed stands for when it is a known attractor of analyse_regime.
RegimeReport report_of(const BasinCell& c, double frequency_hz) {
  RegimeReport r;
  r.regime = c.regime;
  r.multiplicity = c.multiplicity;
  r.excitation_frequency_hz = frequency_hz;
  r.max_impact_force_n = c.max_impact_force_n;
  r.max_support_force_n = c.max_support_force_n;
  r.frame_amplitude_m = c.frame_amplitude_m;
  r.impacts_per_cycle = c.impacts_per_cycle;
  r.period_residual = c.period_residual;
  r.settled = c.settled;
  r.stroboscope = c.stroboscope;
  return r;
}

RegimeOptions cell_regime_options(const BasinDefinition& def) {
  RegimeOptions o = def.options.regime;
  o.record_portrait = false;
  return o;
}

/// Index along an axis of n cells of seed s of m (the centres of m equal parts).
std::size_t seed_index(std::size_t s, std::size_t m, std::size_t n) {
  return std::min(n - 1, (2 * s + 1) * n / (2 * m));
}

/// Seed cells along an axis: seed_grid, but at most a quarter of the axis's cells (at least 4,
/// or all of a shorter axis): seed cells are analysed alone to the end, the dearest cells of
/// a map (a 40 x 40 map with 16 x 16 seeds cost 1.4x its map with 4 x 4 seeds).
std::size_t seeds_along(const BasinAxis& axis, const BasinDefinition& def) {
  const std::size_t cap = std::max(std::min<std::size_t>(4, axis.count), axis.count / 4);
  return std::min<std::size_t>(static_cast<std::size_t>(def.options.seed_grid), cap);
}

/// Seed cell s (x fastest), analysed alone (no known attractors).
BasinCell compute_seed_cell(const BasinCellAnalyser& analyser, const BasinDefinition& def, std::size_t s) {
  const std::size_t mx = seeds_along(def.x, def), my = seeds_along(def.y, def);
  const std::size_t ix = seed_index(s % mx, mx, def.x.count), iy = seed_index(s / mx, my, def.y.count);
  return analyser.analyse(ix, iy, {});
}

/// The distinct attractors of the seed cells, in seed order.
/// Every seed cell's transient (if any) becomes a track of the attractor it reached.
BasinSeeds seeds_of(const BasinCellAnalyser& analyser, const std::vector<BasinCell>& seed_cells) {
  BasinSeeds seeds;
  for (const BasinCell& cell : seed_cells) {
    const auto known = std::find_if(seeds.attractors.begin(), seeds.attractors.end(),
                                    [&](const BasinCell& a) { return analyser.same(a, cell); });
    const auto index = static_cast<int>(known - seeds.attractors.begin());
    if (known == seeds.attractors.end()) {
      seeds.attractors.push_back(cell);
      seeds.attractors.back().transient.clear();
    }
    if (!cell.transient.empty()) seeds.tracks.push_back({index, cell.transient});
  }
  return seeds;
}

BasinRow compute_row(const BasinCellAnalyser& analyser, const BasinDefinition& def, const BasinSeeds& seeds,
                     std::size_t iy) {
  BasinRow row;
  row.row = iy;
  row.cells.reserve(def.x.count);
  if (analyser.knowing) {
    const auto analyse = analyser.knowing(seeds);
    for (std::size_t ix = 0; ix < def.x.count; ++ix) row.cells.push_back(analyse(ix, iy));
  } else {
    for (std::size_t ix = 0; ix < def.x.count; ++ix) row.cells.push_back(analyser.analyse(ix, iy, seeds.attractors));
  }
  return row;
}

/// The seeds as known attractors of the rows' cells. A seed that did not settle within the
/// budget keeps its place but not its points: where its run stopped is no orbit, so it captures
/// no cell, neither by its points nor by its tracks (on the 200 x 200 dual-spring map such a
/// seed, a k = 3 run at 125.5 kN, captured 273 cells that long direct runs settle on 140.8 kN).
std::vector<RegimeReport> known_reports(const std::vector<BasinCell>& seeds, double frequency_hz) {
  std::vector<RegimeReport> known;
  known.reserve(seeds.size());
  for (const BasinCell& s : seeds) {
    known.push_back(report_of(s, frequency_hz));
    if (!s.settled) known.back().stroboscope.clear();
  }
  return known;
}

/// A cell of the seed pass (knowing nothing): its result, and its transient up to where its
/// own orbit would capture it, the track that captures other cells.
BasinCell seed_pass_cell(const Case& c, const MachineState& start, const RegimeOptions& o) {
  std::vector<StroboscopicPoint> transient;
  const RegimeReport r = analyse_regime(c, start, o, {}, RegimeCaptureExtras{.transient = &transient});
  BasinCell cell = cell_of(r);
  if (r.regime == RegimeClass::Periodic || r.regime == RegimeClass::NoImpacts)
    cell.transient = track_before_capture(transient, r, 2.0 * std::numbers::pi * c.excitation.frequency_hz,
                                          o.capture_tolerance);
  return cell;
}

}  // namespace

std::size_t basin_seed_cell_count(const BasinDefinition& def) {
  return seeds_along(def.x, def) * seeds_along(def.y, def);
}

BasinCell compute_basin_seed_cell(const Case& c, const BasinDefinition& def, std::size_t s) {
  return compute_seed_cell(machine_cell_analyser(c, def), def, s);
}

BasinSeeds basin_seeds_of(const Case& c, const BasinDefinition& def, const std::vector<BasinCell>& seed_cells) {
  return seeds_of(machine_cell_analyser(c, def), seed_cells);
}

BasinRow compute_basin_row(const Case& c, const BasinDefinition& def, const BasinSeeds& seeds, std::size_t iy) {
  return compute_row(machine_cell_analyser(c, def), def, seeds, iy);
}

bool same_basin_attractor(const BasinCell& a, const BasinCell& b, double excitation_frequency_hz,
                          const BasinOptions& options) {
  if (!same_attractor(report_of(a, excitation_frequency_hz), report_of(b, excitation_frequency_hz),
                      options.identity_tolerance))
    return false;
  if (a.regime != RegimeClass::Periodic) return true;
  const double fa = a.max_impact_force_n, fb = b.max_impact_force_n;
  return std::abs(fa - fb) <= options.force_tolerance * std::max({std::abs(fa), std::abs(fb), 1.0});
}

BasinResults BasinResults::empty_for(const BasinDefinition& def) {
  BasinResults r;
  r.rows.resize(def.y.count);
  return r;
}

std::size_t BasinResults::rows_done() const {
  return static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const auto& r) { return r.has_value(); }));
}

bool BasinResults::complete(const BasinDefinition& def) const {
  return seeds && rows.size() == def.y.count && rows_done() == rows.size();
}

BasinCellAnalyser machine_cell_analyser(const Case& c, const BasinDefinition& def) {
  BasinCellAnalyser a;
  const bool tracks = def.options.track_tolerance > 0.0 && def.options.regime.capture_tolerance > 0.0;
  a.analyse = [&c, &def, tracks, o = cell_regime_options(def)](std::size_t ix, std::size_t iy,
                                                               const std::vector<BasinCell>& seeds) {
    if (seeds.empty() && tracks) return seed_pass_cell(c, def.cell_state(c, ix, iy), o);
    return cell_of(analyse_regime(c, def.cell_state(c, ix, iy), o, known_reports(seeds, c.excitation.frequency_hz)));
  };
  a.knowing = [&c, &def, o = cell_regime_options(def)](const BasinSeeds& seeds) {
    auto known = std::make_shared<const std::vector<RegimeReport>>(known_reports(seeds.attractors, c.excitation.frequency_hz));
    auto index = std::make_shared<const KnownTrackIndex>(seeds.tracks, *known, 2.0 * std::numbers::pi * c.excitation.frequency_hz,
                                                         def.options.track_tolerance, def.options.track_periods);
    return [&c, &def, o, known, index](std::size_t ix, std::size_t iy) {
      return cell_of(analyse_regime(c, def.cell_state(c, ix, iy), o, *known, RegimeCaptureExtras{.tracks = index.get()}));
    };
  };
  a.same = [f = c.excitation.frequency_hz, options = def.options](const BasinCell& x, const BasinCell& y) {
    return same_basin_attractor(x, y, f, options);
  };
  return a;
}

BasinResults run_basins(const Case& c, const BasinDefinition& def, BasinResults done, const BasinRunOptions& run) {
  def.validate(c);
  return run_basins(machine_cell_analyser(c, def), def, std::move(done), run);
}

BasinResults run_basins(const BasinCellAnalyser& analyser, const BasinDefinition& def, BasinResults done,
                        const BasinRunOptions& run) {
  const auto cancelled = [&] { return run.cancel && run.cancel->load(); };
  if (done.rows.size() != def.y.count) done.rows.resize(def.y.count);
  if (!done.seeds) {
    if (cancelled()) return done;
    std::vector<BasinCell> cells(basin_seed_cell_count(def));
    parallel_for(cells.size(), run.threads, [&](std::size_t s) { cells[s] = compute_seed_cell(analyser, def, s); });
    BasinRecord record;
    record.seeds = seeds_of(analyser, cells);
    if (run.on_record) run.on_record(record);
    done.seeds = std::move(record.seeds);
  }
  std::vector<std::size_t> missing;
  for (std::size_t iy = 0; iy < done.rows.size(); ++iy)
    if (!done.rows[iy]) missing.push_back(iy);
  std::mutex mutex;  // guards done.rows, finished and on_progress
  std::size_t finished = 0;
  std::atomic<bool> failed{false};
  parallel_for(missing.size(), run.threads, [&](std::size_t t) {
    if (failed.load() || cancelled()) return;
    try {
      BasinRecord record;
      record.row = compute_row(analyser, def, *done.seeds, missing[t]);
      // Outside the lock: a durable store's sync then holds up only this worker.
      if (run.on_record) run.on_record(record);
      std::lock_guard lock(mutex);
      done.rows[missing[t]] = std::move(record.row);
      ++finished;
      if (run.on_progress) run.on_progress(finished, missing.size());
    } catch (...) {
      failed.store(true);
      throw;
    }
  });
  return done;
}

}  // namespace vibroimpact
