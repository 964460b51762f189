// SPDX-License-Identifier: MIT
#pragma once
// Parameter studies: one or two numeric case keys varied on a grid, the attractor search of
// regime.hpp at every point, and (1-D) bifurcation diagrams by continuation.
//
// Grid. Axis 0 varies fastest: point index p = i0 + n0 * i1. Every point is the base case with
// the axis values set through the case-key registry (formats/case_keys.hpp) and validated.
//
// Determinism. A point's result depends only on the base case, the study definition and the
// point index, never on the thread that computed it or on the order points finish in. The
// bifurcation branches are sequential chains (each step starts from the previous step's end
// state), so they are deterministic too. run_sweep() therefore gives the same results for any
// thread count, and a resumed study the same results as an uninterrupted one.
//
// sigma. find_attractors() gives sigma = Fmax(k) / Fmax(1) with the harmonic regime of the
// same point. Where no harmonic regime coexists, resolve_sigma() uses the harmonic regime of
// the nearest point along axis 0 (same value of axis 1) and says so; NaN if there is none.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/sweep_axis.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

/// Bifurcation diagram by continuation along the (only) axis.
struct BifurcationOptions {
  bool enabled = false;
  int sample_periods = 24;  // periods recorded per step after the regime settled

  /// Throws InvalidOption naming the field ("bifurcation.<field>").
  void validate() const;
};

/// What a study computes. threads are not part of it (results do not depend on them).
struct SweepDefinition {
  std::vector<SweepAxis> axes;  // one or two
  /// Per point; search.threads is ignored (one thread per point) and search.regime.solver is
  /// the point's case file's [solver] (point_case()), so that `solver.*` keys can be axes.
  AttractorSearchOptions search;
  BifurcationOptions bifurcation;

  std::size_t point_count() const;
  /// Index along each axis of point p.
  std::vector<std::size_t> axis_indices(std::size_t p) const;
  /// The axis values of point p (SI).
  std::vector<double> point_values(std::size_t p) const;
  /// Throws InvalidOption naming the field: "sweep.axes" (1 or 2 axes, distinct keys, values),
  /// "bifurcation.enabled" (1-D only), and every field of sweep_definition_fields()
  /// (analysis/study_option_fields.hpp) within its bounds.
  void validate() const;
};

/// The base case file with point p's values set (machine keys in the machine, solver.* and
/// output.* in its settings), validated. Throws InputError with key "sweep.axes" and the axis
/// text as value when the resulting case is not valid (e.g. a negative mass).
CaseFile point_case(const CaseFile& base, const SweepDefinition& def, std::size_t p);

/// Checks every point's case before anything is computed (so a bad range fails at once).
void validate_sweep_points(const CaseFile& base, const SweepDefinition& def);

/// A canonical text of the definition: the axes with exact values, then the identity line of
/// every field of sweep_definition_fields() (each field is in it, covered by another field's
/// line, or excluded with the reason). The store hashes it to refuse a resume against a
/// changed study; the text of a given study never changes (old stores stay resumable).
std::string sweep_definition_text(const SweepDefinition& def);

/// One attractor of one point, reduced to what the study keeps.
struct SweepAttractor {
  RegimeClass regime = RegimeClass::Failed;
  int multiplicity = 0;
  double basin_share = 0.0;
  int starts_reached = 0;
  double impacts_per_cycle = 0.0;
  double max_impact_force_n = 0.0;
  double max_support_force_n = 0.0;
  double frame_amplitude_m = 0.0;
  double load_amplitude_m = 0.0;
  double mean_impact_velocity_mps = 0.0;
  double sigma = 0.0;  // as find_attractors gave it (this point's reference)
  std::string sigma_reference;
  std::string method;  // the test that decided
  int transient_periods = 0;
  bool settled = false;
  std::vector<double> stroboscope_w1_m;  // the k stroboscopic w1 (window samples if no period)
  /// Largest Lyapunov exponent of an irregular regime, 1/s (NaN: not computed; computed only
  /// with regime.lyapunov_periods > 0).
  double largest_lyapunov_per_s = std::numeric_limits<double>::quiet_NaN();
  /// Where the representative start's analysis ended: a seed for the neighbouring points
  /// (none in stores written before seeds existed).
  std::optional<MachineState> end_state;
};

struct SweepPointResult {
  std::size_t index = 0;
  std::vector<double> values;              // axis values (SI)
  std::vector<SweepAttractor> attractors;  // find_attractors() order
  std::optional<double> harmonic_force_n;  // Fmax of the coexisting harmonic regime
  std::string note;
  SearchCoverage coverage;  // of the point's attractor search (find_attractors)
  std::optional<MachineState> harmonic_state;  // on the harmonic orbit (AttractorSearch), a seed
};

/// Runs find_attractors at point p (single-threaded) with `seeds` and reduces the result.
/// Empty when *cancel became true during the search (Ctrl-C reaches into a running point): a
/// point is stored whole or not at all, and --resume runs it again.
std::optional<SweepPointResult> compute_sweep_point(const CaseFile& base, const SweepDefinition& def, std::size_t p,
                                                    const SearchSeeds& seeds = {},
                                                    const std::atomic<bool>* cancel = nullptr);



enum class BranchDirection { Up, Down };
const char* to_string(BranchDirection d);

/// One step of a continuation branch.
struct BifurcationStep {
  BranchDirection direction = BranchDirection::Up;
  std::size_t step = 0;         // position along the branch
  std::size_t value_index = 0;  // index into the axis values
  double value = 0.0;           // the axis value (SI)
  RegimeClass regime = RegimeClass::Failed;
  int multiplicity = 0;
  std::vector<double> stroboscope_w1_m;  // every stroboscopic w1 of the sample window
  std::vector<double> impact_peaks_n;    // peak force of every impact in the sample window
  std::vector<double> impact_velocities_mps;
  double max_impact_force_n = 0.0;
  double frame_amplitude_m = 0.0;  // half peak-to-peak w1 over the sample window
  int transient_periods = 0;
  MachineState end_state;  // starts the next step
};

/// The order of the axis values along a branch: Up = ascending values, Down = descending.
std::vector<std::size_t> branch_order(const SweepAxis& axis, BranchDirection d);

/// An axis value where the up and down branches reached different attractors (hysteresis):
/// another class, another k, or Fmax differing by more than `relative_force_tolerance`
/// (two different k = 3 attractors, 140.8 and 125.7 kN, are told apart by their Fmax).
struct BranchDifference {
  std::size_t value_index = 0;
  double value = 0.0;                  // SI
  std::string up, down;                // "k = 3, Fmax 140.8 kN"
  bool differs_in_regime = false;      // class or k
};
std::vector<BranchDifference> branch_differences(const std::vector<BifurcationStep>& up,
                                                 const std::vector<BifurcationStep>& down,
                                                 double relative_force_tolerance = 0.02);

/// One continuation step: the regime analysis from `start` (or, for the first step of a branch,
/// the case's static equilibrium when `start` is empty), then sample_periods more periods
/// recorded. The start state is carried over to the step's case (carried_over(): time moved to
/// the next stroboscopic instant of that case, the load mass set to the case's (frozen) mass, a
/// prescribed frame put on that case's motion, the contact mode made consistent).
BifurcationStep compute_bifurcation_step(const CaseFile& base, const SweepDefinition& def, BranchDirection d,
                                         std::size_t step, const std::optional<MachineState>& start);

/// Everything a study has computed so far.
struct SweepResults {
  std::vector<std::optional<SweepPointResult>> points;  // point_count() slots
  std::vector<BifurcationStep> up, down;                // contiguous prefixes of the branches

  static SweepResults empty_for(const SweepDefinition& def);
  std::size_t points_done() const;
  bool complete(const SweepDefinition& def) const;
};

// ----- Neighbour seeds (AttractorSearchOptions::neighbour_seeds) -----
// The points are computed in passes; a point's seeds come only from points of earlier passes,
// whose results are fixed before its pass begins, so a result never depends on which thread
// or rank computed what first. With L passes, point (i0, i1) belongs to the first pass l
// whose spacing s_l = 2^(L-1-l) divides both i0 and i1 (pass 0: the coarsest grid); its seeds
// are the attractors (and the harmonic orbits) of the earlier-pass points q with
// |q0 - i0| <= s_l and |q1 - i1| <= s_l, in index order, one per family: a periodic
// attractor of the same k and Fmax within 2 % as one taken already, or an irregular or
// impact-free one of a class taken already, adds no seed. Without seeds there is one pass.

/// The number of passes of the study (1 without neighbour seeds).
int seed_passes(const SweepDefinition& def);
/// The pass of point p, 0 .. seed_passes(def) - 1.
int seed_pass(const SweepDefinition& def, std::size_t p);
/// The points whose results seed point p (all of an earlier pass), in index order.
std::vector<std::size_t> seed_sources(const SweepDefinition& def, std::size_t p);
/// The seeds of point p from `done` (every seed source must be done: std::logic_error otherwise).
SearchSeeds neighbour_seeds(const SweepDefinition& def, const SweepResults& done, std::size_t p);

/// A finished unit of work, handed to the caller (e.g. the result store) as soon as it exists.
struct SweepRecord {
  std::optional<SweepPointResult> point;
  std::optional<BifurcationStep> step;
};

struct SweepRunOptions {
  unsigned threads = 0;  // 0: all cores
  /// Called once per finished point or branch step, from the worker that finished it (so
  /// possibly concurrently: SweepStore::append is thread-safe). Throwing from it stops the
  /// study (rethrown by run_sweep).
  std::function<void(const SweepRecord&)> on_record;
  /// Called after each unit of work: units done in this run, units this run has to do.
  std::function<void(std::size_t done, std::size_t total)> on_progress;
  /// When it becomes true no new unit is started; run_sweep returns what it has.
  const std::atomic<bool>* cancel = nullptr;
};

/// Computes what `done` lacks (missing points, the rest of each branch) in parallel and
/// returns the completed results. Deterministic for any thread count.
SweepResults run_sweep(const CaseFile& base, const SweepDefinition& def, SweepResults done,
                       const SweepRunOptions& run = {});

// ----- Units of work, for front ends that spread a study over processes -----
// (output/distributed_sweep.hpp over distributed/work_pool.hpp). Unit ids are stable: 0 .. P-1
// the points, P the up branch, P + 1 the down branch (with bifurcation).

/// The units `done` lacks: the unfinished branches first, then the missing points.
std::vector<std::uint64_t> sweep_units_to_do(const SweepDefinition& def, const SweepResults& done);
/// The records those units will produce (points plus missing branch steps).
std::size_t sweep_records_to_do(const SweepDefinition& def, const SweepResults& done);
/// Computes one unit, handing every record to `emit` as soon as it exists: a point gives one
/// record, a branch one per step from where `done`'s branch ends (only done.up / done.down are
/// read). Returns early, between records, when *cancel becomes true.
void compute_sweep_unit(const CaseFile& base, const SweepDefinition& def, const SweepResults& done, std::uint64_t unit,
                        const std::function<void(SweepRecord)>& emit, const std::atomic<bool>* cancel = nullptr);
/// Files one record in `results` (a point by its index; a step at the end of its branch, which
/// must be the next one). Throws std::logic_error / std::out_of_range otherwise.
void file_sweep_record(SweepResults& results, SweepRecord record);

/// The sigma of one attractor once the whole study is known.
struct ResolvedSigma {
  double sigma = 0.0;  // NaN when no reference exists
  std::string reference;
  std::optional<std::size_t> reference_point;  // the point whose harmonic regime was used
};

/// sigma of every attractor of every point (same shape as results.points; missing points give
/// empty vectors): the point's own harmonic regime when it has one, otherwise the nearest
/// harmonic point along axis 0 with the same axis-1 index (ties: the lower index), otherwise NaN.
std::vector<std::vector<ResolvedSigma>> resolve_sigma(const SweepDefinition& def, const SweepResults& results);

/// The attractor a map shows at a point: the largest basin, ties to the lower index.
std::size_t dominant_attractor(const SweepPointResult& p);

/// Basin stability of the dangerous regimes at a point: the summed basin share of its
/// subharmonic (periodic, k >= 2) and irregular (quasi-periodic, chaotic) attractors, 0..1 —
/// the chance that a start of the search's set lands in one.
double dangerous_basin_share(const SweepPointResult& p);

/// Map code of an attractor (plot::multiplicity_codes): k for periodic impacting regimes,
/// 0 no period, -1 no impacts, -2 diverged, NaN failed.
double multiplicity_code(const SweepAttractor& a);

}  // namespace vibroimpact
