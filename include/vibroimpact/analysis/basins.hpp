// SPDX-License-Identifier: MIT
#pragma once
// Basins of attraction on a 2-D slice of the state space (after DynamicalSystems.jl's
// basins_of_attraction): every cell of an NX x NY grid of initial conditions is analysed by
// analyse_regime (regime.hpp) and labelled by the attractor it reaches; the attractors are
// matched across the whole grid.
//
// The slice. Two of five start coordinates vary over the grid, the others keep their static
// equilibrium values or the values given for them (BasinDefinition::fixed, --at):
//   w1       frame position, m                 (static deflection)
//   v1       frame velocity, m/s               (0)
//   delta    load relative to the grid, w2 - w1, m, positive down = into the grid
//                                              (static penetration m2 g / k)
//   delta_v  load velocity relative to the grid, v2 - v1, m/s   (0)
//   phase    excitation phase at the start, rad: the start time is t0 = phase / omega  (0)
// Under a prescribed frame motion the frame is on that motion at t0 (w1 and v1 are not free).
//
// The algorithm, deterministic for any thread count:
//  1. Seeds: the cells of a seed_grid x seed_grid sub-grid are analysed, each alone; their
//     distinct attractors are the seeds (stored as the first record).
//  2. Rows: each row of cells is one unit of work (one store record); every cell is analysed
//     knowing the seeds only, so a cell that comes to follow a seed's periodic orbit stops
//     there (capture), and its result depends on the seeds and the cell alone.
//  3. Labels (classify_basins): in cell order, a cell takes the seed that captured it, else
//     the first attractor it matches (same_attractor within identity_tolerance and, for
//     periodic ones, Fmax within force_tolerance), else it opens a new attractor.
// Shares are counts over the grid; their standard error is that of a binomial share,
// sqrt(p (1 - p) / N), the grid read as N samples of the slice. The boundary fraction is the
// share of cells with a 4-neighbour of another attractor.
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/analysis/known_tracks.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/formats/option_fields.hpp"
#include "vibroimpact/formats/units.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

enum class BasinCoordinate { FramePosition, FrameVelocity, LoadPenetration, LoadRelativeVelocity, ExcitationPhase };

/// "w1", "v1", "delta", "delta_v", "phase".
const char* to_string(BasinCoordinate c);
/// The coordinate of that name, or nullopt.
std::optional<BasinCoordinate> basin_coordinate_of(std::string_view name);
/// Its dimension (length, velocity, or dimensionless for the phase in rad).
Dimension basin_coordinate_dimension(BasinCoordinate c);
/// Its SI unit text for CSV headers: "m", "m/s" or "rad".
const char* basin_coordinate_unit(BasinCoordinate c);

/// One axis of the slice: `count` values from `from_si` to `to_si` (both included).
struct BasinAxis {
  BasinCoordinate coordinate = BasinCoordinate::LoadPenetration;
  double from_si = 0.0;
  double to_si = 0.0;
  std::size_t count = 1;
  double value(std::size_t i) const;
};

/// A start coordinate off the plane held at a given value instead of its static one (--at).
struct BasinFixedValue {
  BasinCoordinate coordinate = BasinCoordinate::FrameVelocity;
  double value_si = 0.0;  // in basin_coordinate_unit(coordinate)
};

/// The default range of a coordinate for case c: w1 static deflection +- 10 mm, v1 +- 0.3 m/s,
/// delta from 20 mm above the grid to the static penetration, delta_v +- 0.5 m/s, phase 0..2 pi.
BasinAxis default_basin_axis(const Case& c, BasinCoordinate coordinate, std::size_t count);

/// The regime settings of a basin map's cells, where they differ from RegimeOptions': a cell
/// is followed until it settles or is captured (max_transient_periods 5000: the paper's
/// dual-spring machine at its nominal point contracts by only about 0.98 a period), and no
/// extra 0-1 test periods are run. Capture within 0.1 (scaled distance to a seed's orbit,
/// k + 2 samples in a row): the cell is labelled as soon as it enters the seed's
/// neighbourhood (DynamicalSystems.jl's basins_of_attraction does the same with grid cells),
/// not once it is within 1e-2, which took 2.2x the CPU on a 30 x 30 dual-spring map with the
/// same label in every cell; at 0.3 the cells of the two small basins were captured by the
/// 140.8 kN orbit. Extrapolation keeps the regime's bound on
/// the fitted multiplier (0.95): at 0.99 it jumped cells of that machine into a slow region
/// the long direct runs of tests/basins_test.cpp do not reach.
RegimeOptions basin_regime_defaults();

struct BasinOptions {
  RegimeOptions regime = basin_regime_defaults();  // every cell's analysis (its solver: the case file's)
  /// Seed pass: cells of a seed_grid x seed_grid sub-grid, 1. 16 (not 4): their transients
  /// are the tracks that capture the other cells; 256 of them take 42 % of the periods off
  /// the rows of a 40 x 40 dual-spring map, 64 take 18 %, 16 take 6 % (docs/basins.md).
  int seed_grid = 16;
  /// Scaled stroboscopic distance under which two cells reached one attractor (same_attractor;
  /// scaled by the orbit's own spread), 1. Looser than a regime search's: cells of a slowly
  /// contracting orbit stop at different distances from it; Fmax and k still tell attractors apart.
  double identity_tolerance = 0.2;
  double force_tolerance = 0.02;  // relative Fmax difference within one periodic attractor, 1
  /// Capture by the seeds' transients (known_tracks.hpp): a cell whose last track_periods
  /// stroboscopic samples follow consecutive samples of a seed cell's transient, each within
  /// this scaled distance (max-norm over w1, v1, w2, v2, scaled by the seed orbit's spread),
  /// takes that seed's attractor; 0: capture by the seeds' orbits only. 1
  /// 0.02: at 0.05 (20 periods) cells of the dual-spring machine's small 125.6 kN basin
  /// followed 140.8 kN tracks and were mislabelled.
  double track_tolerance = 0.02;
  int track_periods = 10;  // consecutive periods a cell must follow one seed transient, 1

  /// Throws InvalidOption naming the field ("regime.*", "basins.<field>"): basin_option_fields().
  void validate() const;
};

/// The field list of BasinOptions (option_fields.hpp): the regime fields of
/// regime_option_fields() and basins.seed_grid, basins.identity_tolerance,
/// basins.force_tolerance. It drives validate(), the CLI flags, the identity and the docs.
const OptionFieldList<BasinOptions>& basin_option_fields();

/// What a basin map computes. Threads are not part of it (results do not depend on them).
struct BasinDefinition {
  BasinAxis x, y;  // the plane: x varies fastest, cell index = ix + nx * iy
  std::vector<BasinFixedValue> fixed;  // off-plane coordinates not at their static values
  BasinOptions options;

  std::size_t cell_count() const { return x.count * y.count; }
  /// The start state of cell (ix, iy) for case c (the off-plane coordinates at their `fixed`
  /// values, else at their static values).
  MachineState cell_state(const Case& c, std::size_t ix, std::size_t iy) const;
  /// The three coordinates off the plane, in to_string order w1, v1, delta, delta_v, phase.
  std::vector<BasinCoordinate> off_plane() const;
  /// The start value of an off-plane coordinate: its `fixed` value, else the static one
  /// (under a prescribed motion w1 and v1 are the motion's at t0 = phase / omega).
  double off_plane_value(const Case& c, BasinCoordinate coordinate) const;
  /// Throws InvalidOption naming the field: "basins.plane" (two distinct coordinates; w1 or
  /// v1 under a prescribed motion), "basins.grid" (counts >= 1, at most 4e6 cells),
  /// "basins.range" (finite), "basins.at" (off the plane, once each, finite, not w1 or v1
  /// under a prescribed motion), and every option; InputError for a case with a frequency ramp.
  void validate(const Case& c) const;
};

/// Parses "--plane X,Y" / "--grid NXxNY" / "--range FROM:TO,FROM:TO" texts (units allowed,
/// e.g. "-20mm:2mm,-0.5:0.5"; an empty range text: default_basin_axis). Throws InvalidOption
/// with key "basins.plane", "basins.grid" or "basins.range".
BasinDefinition parse_basin_plane(const Case& c, std::string_view plane, std::string_view grid,
                                  std::string_view range);

/// Parses an "--at" text, "NAME=VALUE[,NAME=VALUE]" (units allowed, e.g. "v1=0.1,phase=0.3"
/// or "delta_v=-200mm/s"; empty: none), into def.fixed. Throws InvalidOption "basins.at" for an
/// unknown name, a missing '=', a value of the wrong dimension, or a name given twice.
void parse_basin_fixed_values(std::string_view at, BasinDefinition& def);

/// The given off-plane values for titles, e.g. "v1 = 0.1 m/s, phase = 0.3 rad" (empty: none).
std::string basin_fixed_values_text(const BasinDefinition& def);

/// Canonical text of the definition (the store's identity): the axes with exact values and
/// the identity lines of basin_option_fields().
std::string basin_definition_text(const BasinDefinition& def);

/// What one cell reached.
struct BasinCell {
  RegimeClass regime = RegimeClass::Failed;
  int multiplicity = 0;
  int captured_by = -1;  // index of the seed that captured this cell, or -1
  double max_impact_force_n = 0.0;
  double max_support_force_n = 0.0;
  double frame_amplitude_m = 0.0;
  double impacts_per_cycle = 0.0;
  double period_residual = 0.0;
  int transient_periods = 0;
  bool settled = false;
  std::vector<StroboscopicPoint> stroboscope;  // k points (window samples if no period); empty when captured
  /// A cell analysed knowing no attractor (the seed pass) with track capture on: its transient
  /// samples before its own orbit would capture it (track_before_capture), else empty.
  std::vector<StroboscopicPoint> transient;
};

/// The distinct attractors of the seed pass, and the transients of its cells (tracks, each
/// with the index of the attractor it reached), which capture the other cells too.
struct BasinSeeds {
  std::vector<BasinCell> attractors;  // their `transient`s empty: they are in `tracks`
  std::vector<KnownTrack> tracks;     // in seed-cell order
};

/// One unit of work: one row of cells.
struct BasinRow {
  std::size_t row = 0;
  std::vector<BasinCell> cells;  // x.count cells, ix order
};

/// A finished unit of work, handed to the caller (e.g. the store) as soon as it exists.
struct BasinRecord {
  std::optional<BasinSeeds> seeds;
  std::optional<BasinRow> row;
};

/// Everything a basin map has computed so far.
struct BasinResults {
  std::optional<BasinSeeds> seeds;
  std::vector<std::optional<BasinRow>> rows;  // y.count slots

  static BasinResults empty_for(const BasinDefinition& def);
  std::size_t rows_done() const;
  bool complete(const BasinDefinition& def) const;
};

struct BasinRunOptions {
  unsigned threads = 0;  // 0: all cores
  /// Called once per finished record, possibly concurrently. Throwing from it stops the run.
  std::function<void(const BasinRecord&)> on_record;
  /// Called after each row: rows done in this run, rows this run has to do.
  std::function<void(std::size_t done, std::size_t total)> on_progress;
  /// When it becomes true no new row is started; run_basins returns what it has.
  const std::atomic<bool>* cancel = nullptr;
};

/// What analyses the cells of a map and tells attractors apart: the machine's
/// (machine_cell_analyser) or that of any other stroboscopic map (tests/basins_test.cpp: a
/// closed-form flow). Both functions are called concurrently and must be pure.
struct BasinCellAnalyser {
  /// The result of cell (ix, iy) knowing the seeds' attractors `known` (empty in the seed
  /// pass): a cell that reaches known[i] may stop there with captured_by = i.
  std::function<BasinCell(std::size_t ix, std::size_t iy, const std::vector<BasinCell>& known)> analyse;
  /// True when two cell results are one attractor.
  std::function<bool(const BasinCell&, const BasinCell&)> same;
  /// Optional: the analysis of a row's cells knowing the seeds, attractors and tracks (built
  /// once per row; unset: `analyse` with seeds.attractors).
  std::function<std::function<BasinCell(std::size_t ix, std::size_t iy)>(const BasinSeeds&)> knowing;
};

/// The machine's cells: analyse_regime from def.cell_state with capture by the known
/// attractors, and same_basin_attractor. Keeps references to c and def.
BasinCellAnalyser machine_cell_analyser(const Case& c, const BasinDefinition& def);

/// The steps of run_basins, for callers that spread them over processes (output/
/// distributed_basins.hpp); each result depends on its arguments alone.
/// Cells of the seed pass (seed_grid x seed_grid, fewer on a small grid).
std::size_t basin_seed_cell_count(const BasinDefinition& def);
/// Seed cell s (x fastest), analysed alone.
BasinCell compute_basin_seed_cell(const Case& c, const BasinDefinition& def, std::size_t s);
/// The distinct attractors of the seed cells, in seed order.
BasinSeeds basin_seeds_of(const Case& c, const BasinDefinition& def, const std::vector<BasinCell>& seed_cells);
/// Row iy, every cell analysed with the seeds as known attractors (capture).
BasinRow compute_basin_row(const Case& c, const BasinDefinition& def, const BasinSeeds& seeds, std::size_t iy);

/// Computes what `done` lacks (the seeds, missing rows) in parallel and returns the completed
/// results. Deterministic for any thread count. Throws InvalidOption (def.validate(c)).
BasinResults run_basins(const Case& c, const BasinDefinition& def, BasinResults done, const BasinRunOptions& run = {});
/// The same for any cell analyser (def gives the grid and seed_grid only).
BasinResults run_basins(const BasinCellAnalyser& analyser, const BasinDefinition& def, BasinResults done,
                        const BasinRunOptions& run = {});

/// One attractor of the map.
struct BasinAttractor {
  BasinCell representative;  // its first cell's result (or the seed's)
  std::size_t cells = 0;
  double share = 0.0;                 // cells / cell_count
  double share_standard_error = 0.0;  // sqrt(share (1 - share) / cell_count)
};

struct BasinMap {
  std::vector<int> labels;  // attractor index of every cell, ix + nx * iy
  std::vector<BasinAttractor> attractors;  // ordered by class, k, Fmax
  double boundary_fraction = 0.0;          // cells with a 4-neighbour of another attractor
};

/// Labels every cell (complete results). Throws std::invalid_argument when results lack rows.
BasinMap classify_basins(const Case& c, const BasinDefinition& def, const BasinResults& results);
/// The same with any attractor identity (BasinCellAnalyser::same).
BasinMap classify_basins(const std::function<bool(const BasinCell&, const BasinCell&)>& same,
                         const BasinDefinition& def, const BasinResults& results);

/// True when two cell results are one attractor: same_attractor within identity_tolerance
/// and, for periodic ones, Fmax within force_tolerance (relative).
bool same_basin_attractor(const BasinCell& a, const BasinCell& b, double excitation_frequency_hz,
                          const BasinOptions& options);

}  // namespace vibroimpact
