// SPDX-License-Identifier: MIT
#pragma once
// Steady regimes of a vibroimpact machine by the stroboscopic (Poincare) map.
//
// From a start state the machine is simulated and sampled once per excitation period at a
// fixed phase. The transient is discarded automatically: the run stops as soon as the last
// `settle_window` samples repeat with some lag k <= max_multiplicity (period_detection.hpp),
// or after max_transient_periods. Then `analysis_periods` (rounded up to a multiple of k) are
// simulated once more and recorded: impacts, forces, amplitudes, the phase portrait.
// Classes: Periodic (multiplicity k), NoPeriod (quasi-periodic or chaotic, told apart by the
// 0-1 test), NoImpacts (the load never leaves or never touches the grid), Diverged.
//
// Variable load mass: by default the mass is frozen (the law replaced by a constant mass at
// `frozen_mass_kg`, or at the law's initial mass), so the regime is that of one instant of
// the shake-out; with MassHandling::DriftCompensated the real variable-mass run is analysed
// with the drift-compensated period test. RegimeReport::method says which.
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

enum class RegimeClass { Periodic, QuasiPeriodic, Chaotic, NoImpacts, Diverged, Failed };
const char* to_string(RegimeClass c);

enum class MassHandling { FrozenMass, DriftCompensated };

struct RegimeOptions {
  SolverOptions solver{};           // the integrator's settings for every run of the analysis
  int max_multiplicity = 12;        // largest k looked for
  int min_transient_periods = 20;   // never decide before this many periods
  int max_transient_periods = 200;  // give up settling after this many periods
  int settle_window = 0;            // samples that must repeat at lag k (0: 2 * max(k, 6))
  double tolerance = 1e-5;          // scaled distance for "repeats"
  /// At max_transient_periods without a repeat at `tolerance`, a repeat at this looser
  /// tolerance still counts as periodic (slowly converging, settled = false).
  double loose_tolerance = 1e-3;
  int analysis_periods = 24;  // recorded steady window (rounded up to a multiple of k)
  /// Extra periods for the 0-1 test when no period is found; 0: no extra periods, the test
  /// runs on the second half of the transient's samples (fast, for large maps).
  int chaos_test_periods = 1000;
  double chaos_threshold = 0.5;        // K above this: chaotic
  /// Periods of Benettin/QR averaging for the largest Lyapunov exponent of an irregular
  /// regime (analysis/lyapunov.hpp), reported beside the 0-1 test; 0: not computed (the
  /// default of studies and design checks; `vibroimpact regime` uses 100 unless told).
  int lyapunov_periods = 0;
  double stroboscope_phase_rad = 0.0;  // samples at omega t = 2 pi n + phase
  int portrait_samples_per_period = 200;
  MassHandling mass_handling = MassHandling::FrozenMass;
  std::optional<double> frozen_mass_kg;  // mass used when frozen (default: initial mass)
  bool record_portrait = true;
  /// A start whose last k + 2 stroboscopic samples follow a known k-periodic attractor within
  /// this scaled distance has reached it: the run stops there (see analyse_regime's `known`).
  /// 0 disables capture.
  double capture_tolerance = 1e-3;
  /// Capture by a known quasi-periodic or chaotic attractor (see analyse_regime's `known`):
  /// once min_transient_periods have passed and the samples come nowhere near repeating (no
  /// lag within extrapolation_trigger), a start whose last 2 W samples, W by W, overlap the W samples of
  /// that attractor's window (clouds_overlap, the test by which same_attractor merges two
  /// windows of one irregular set) has reached it and stops there. Needs capture_tolerance > 0.
  /// Not an option of the field lists: studies set it from AttractorSearchOptions::irregular_capture.
  bool capture_irregular = false;
  /// Extrapolation (fixed_point_extrapolation.hpp): once the samples nearly repeat at some
  /// lag k (within extrapolation_trigger, scaled), the run jumps to the extrapolated limit of
  /// its last six lag-k samples, if the map fitted to them contracts (every multiplier below
  /// max_extrapolated_multiplier), the estimate from one cycle earlier agrees and the jump is
  /// shorter than max_extrapolation_jump. The repeat test then decides as always, on
  /// samples after the jump only. Soft contact laws at constant (or frozen) mass only.
  bool extrapolate = true;
  double extrapolation_trigger = 0.1;
  double max_extrapolation_jump = 0.3;
  double max_extrapolated_multiplier = 0.95;  // fitted |multiplier| at or above: no jump
  /// Set to true (a Ctrl-C handler, another thread): the run of the analysis under way ends
  /// at its next progress check (every 256 steps) with RunStatus::Cancelled, and the report
  /// is Failed, "cancelled" (cut short: not a regime). Not an option of the field lists.
  const std::atomic<bool>* cancel = nullptr;

  /// Throws InvalidOption naming the field ("regime.<field>"): the bounds of
  /// regime_option_fields() (analysis/study_option_fields.hpp), and min <= max transient.
  void validate() const;
};

/// One steady regime reached from one start.
struct RegimeReport {
  RegimeClass regime = RegimeClass::Failed;
  int multiplicity = 0;                  // k for Periodic, 0 otherwise
  double excitation_frequency_hz = 0.0;  // of the analysed case (scales velocities)
  std::string method;                    // which test decided (repeat / drift-compensated / 0-1 test / ...)
  std::string detail;                    // human-readable explanation
  int transient_periods = 0;             // periods simulated before the regime was settled
  bool settled = false;                  // the repeat test passed before max_transient_periods
  double period_residual = 0.0;          // the test's residual at k
  double zero_one_k = 0.0;               // 0-1 test statistic, when run
  /// Largest Lyapunov exponent of an irregular regime, 1/s (NaN: not computed).
  double largest_lyapunov_per_s = std::numeric_limits<double>::quiet_NaN();
  // Steady window (analysis_periods), all SI:
  int window_periods = 0;
  int impacts_in_window = 0;
  double impacts_per_cycle = 0.0;   // impacts per k periods
  double max_impact_force_n = 0.0;  // Fmax
  double max_support_force_n = 0.0;
  double frame_amplitude_m = 0.0;  // half peak-to-peak of w1
  double load_amplitude_m = 0.0;   // half peak-to-peak of w2
  double mean_impact_velocity_mps = 0.0;
  std::vector<StroboscopicPoint> stroboscope;  // the k (or window) points of the steady regime
  /// A quasi-periodic or chaotic regime: the stroboscopic samples the 0-1 test used (they
  /// precede the window's; figures show both), else empty.
  std::vector<StroboscopicPoint> zero_one_samples;
  // Phase portrait and force history over one cycle of k periods, or over the whole window for a
  // quasi-periodic or chaotic regime (portrait_samples_per_period):
  std::vector<double> t_s, w1_m, v1_mps, w2_m, v2_mps, contact_force_n, support_force_n;
  MachineState end_state;  // state at the end of the analysis (for continuation)
  /// Index into analyse_regime's `known` of the attractor this start was captured by (the
  /// report is then a copy of that attractor's, with this start's transient), or -1.
  int captured_by = -1;
  int extrapolations = 0;  // jumps to an extrapolated limit during the transient
  /// The load mass drifted during the analysis (MassHandling::DriftCompensated): each start
  /// ends at its own mass, so equal attractors are told by their loads, not their points.
  bool mass_drifts = false;
};

/// First stroboscopic instant of the case at or after t, and after any frequency ramp:
/// omega t = 2 pi n + phase_rad.
double next_stroboscopic_instant(const Case& c, double t, double phase_rad);

/// Analyses the regime reached from `start` (time, state, mode). Pure: no I/O.
/// `known`: reports of attractors already found for the same case. With constant (or frozen)
/// mass and options.capture_tolerance > 0, a start that comes to follow one of their periodic
/// orbits stops there, and its report is that attractor's (captured_by says which): the
/// remaining transient and the steady window are not simulated again. Throws InvalidOption
/// naming the field when the options are not valid (options.validate()).
RegimeReport analyse_regime(const Case& c, const MachineState& start, const RegimeOptions& options = {},
                            const std::vector<RegimeReport>& known = {});

/// The set of initial conditions: zero, static equilibrium, and `random_starts` points drawn
/// (seeded, deterministic) uniformly from a box around the static equilibrium. Every random
/// start is physically valid for its drive: the load is on or above the grid (penetration
/// w2 - w1 at most the static one, drawn relative to the grid's position), and under a
/// prescribed frame motion the frame is on that motion (w1, v1 at t = 0) and the load's
/// velocity is drawn relative to the grid's.
struct InitialConditionSet {
  bool zero = true;
  bool static_equilibrium = true;
  int random_starts = 2;
  std::uint64_t seed = 1;
  double displacement_box_m = 5e-3;  // half-width for w1 and w2 (w2 kept at or above the grid)
  double velocity_box_mps = 0.1;     // half-width for v1 and v2
  /// Continuation starts (find_attractors): the machine is analysed at the excitation
  /// frequencies f (1 + step) and f (1 - step) from its static equilibrium, and the two end
  /// states start at f, as a frequency sweep arriving from above and from below would
  /// (coexisting regimes of a hysteresis are reached so). Relative step, 1; 0: none.
  double continuation_step = 0.01;

  /// Throws InvalidOption naming the field ("starts.<field>"), also when the set is empty.
  void validate() const;
};
/// Throws InvalidOption (set.validate()), e.g. for a set with no start. The deterministic and
/// random starts only (continuation starts need an analysis: continuation_states()).
std::vector<MachineState> initial_states(const Case& c, const InitialConditionSet& set);

/// The continuation starts of set.continuation_step (none when it is 0): the end states of
/// the regime analyses at f (1 + step) and f (1 - step) from the static equilibrium, carried
/// over to case c (the next stroboscopic instant, c's load mass, a consistent contact mode).
/// An analysis that diverges or fails gives no start.
std::vector<MachineState> continuation_states(const Case& c, const InitialConditionSet& set,
                                              const RegimeOptions& regime, unsigned threads);

/// An attractor found from one or more starts.
struct Attractor {
  /// The representative (first start that reached it). For an irregular attractor its force
  /// and amplitude maxima are the largest over all starts that reached it.
  RegimeReport report;
  int starts_reached = 0;    // how many starts ended here
  double basin_share = 0.0;  // starts_reached / number of starts
  std::vector<int> start_indices;
  double sigma = 0.0;           // Fmax(k) / Fmax(reference); NaN if no reference
  std::string sigma_reference;  // what the reference was
};

/// How complete the search is, from its random starts (n, drawn independently from the
/// box). A basin of share p (of the box's start distribution) is missed by all of them with
/// probability (1 - p)^n; the Good-Turing estimate of the share of starts that would reach an
/// attractor not seen yet is N1 / n, N1 the number of attractors reached by exactly one of
/// them (I. J. Good, Biometrika 40, 1953). Deterministic starts (zero, static equilibrium,
/// continuation) find attractors too but are no sample of the box: they are not counted.
struct SearchCoverage {
  int random_starts = 0;
  double stated_share = 0.05;          // p, the basin share asked about
  double miss_probability = 1.0;       // (1 - p)^n: an attractor with a basin of share p unseen
  int singletons = 0;                  // N1
  double unseen_share_estimate = 1.0;  // Good-Turing N1 / n (1 without random starts)
  double share_found_at_95 = 1.0;      // 1 - 0.05^(1/n): a basin this large is missed with probability 5 %
  int found_by_continuation_only = 0;  // attractors no other start reached
};

struct AttractorSearch {
  std::vector<Attractor> attractors;  // ordered by multiplicity, then Fmax
  int starts = 0;
  SearchCoverage coverage;
  std::optional<double> harmonic_force_n;  // Fmax of the coexisting harmonic regime, if any
  std::string note;                        // e.g. "no stable harmonic regime coexists"
  /// The starts the search set out to run; `starts` (the ones analysed, which the basin
  /// shares count) is smaller when the search stopped early.
  int planned_starts = 0;
  /// Empty: every start ran. Else why the search stopped early (AttractorSearchOptions::cancel,
  /// out of memory): the attractors are those of the starts that finished.
  std::string stopped;
  /// A state on the point's harmonic (k = 1) orbit, at a stroboscopic instant: the coexisting
  /// harmonic regime's end state, else the Newton orbit sigma used; none if neither exists.
  /// A study hands it to the neighbouring points as Newton's first guess (SearchSeeds).
  std::optional<MachineState> harmonic_state;
};

/// States from nearby parameters (a study's neighbouring points, sweep.hpp) that a search
/// tries besides its own starts. They are no sample of the start box: they find attractors
/// but are not counted in the basin shares (Attractor::starts_reached) nor in the coverage.
struct SearchSeeds {
  /// Extra starts, run first so that the own starts can be captured by what they reach
  /// (analyse_regime's `known`). Each is moved to this case's next stroboscopic instant,
  /// given its load mass and a consistent contact mode.
  std::vector<MachineState> starts;
  /// Newton's first guesses for the harmonic orbit, tried in order before the amplitude
  /// continuation of harmonic_orbit.hpp (continuation along the study's grid).
  std::vector<MachineState> harmonic_guesses;
  /// How many neighbouring points the seeds came from: a point with fewer than two (the end of
  /// an axis) keeps its continuation probes (sweep_point.cpp).
  std::size_t source_points = 0;
};

struct AttractorSearchOptions {
  RegimeOptions regime;
  InitialConditionSet starts;
  unsigned threads = 0;                     // 0: all cores
  double identity_tolerance = 1e-3;         // scaled distance under which two attractors are one
  std::optional<double> reference_force_n;  // sigma reference if no harmonic regime coexists
  double coverage_share = 0.05;             // the basin share the coverage speaks of (SearchCoverage), 1
  /// sigma's reference where no stable harmonic regime coexists: the point's own harmonic
  /// orbit, stable or not, by Newton (analysis/harmonic_orbit.hpp).
  bool harmonic_orbit_reference = true;
  /// Studies only: where a point has no harmonic orbit either, the harmonic regime of the
  /// nearest point along the first axis (another design: named in a warning).
  bool neighbour_sigma_reference = false;
  /// Studies only: each point's search also starts from its neighbouring points' attractors and
  /// takes their harmonic orbit as Newton's first guess (SearchSeeds; the passes of sweep.hpp).
  bool neighbour_seeds = true;
  /// Studies only: a start of a point whose samples overlap the cloud of a quasi-periodic or
  /// chaotic attractor already found at that point stops there (RegimeOptions::capture_irregular).
  /// Off by default: about 10 % less CPU on a map, but it loses attractors a full run finds
  /// (docs/regimes-and-sweeps.md section 8).
  bool irregular_capture = false;
  /// false: the first start runs alone, then the others in parallel, knowing its attractor.
  /// true: the starts run one after another, each knowing every attractor found before it
  /// (more capture, no parallelism across starts; sweeps parallelise over points instead).
  bool sequential_starts = false;
  /// Set to true (by a Ctrl-C handler, another thread): no further start begins, and a start
  /// that ends after it is left out; the search returns what the finished starts found, with
  /// AttractorSearch::stopped saying so. Likewise when a start runs out of memory
  /// (std::bad_alloc). Also read inside a start (RegimeOptions::cancel, set from this one): the
  /// start under way ends within 256 steps and is left out.
  const std::atomic<bool>* cancel = nullptr;

  /// Throws InvalidOption naming the field ("regime.*", "starts.*", "search.<field>").
  void validate() const;
};

/// Runs analyse_regime from every start (in parallel, deterministic), merges equal attractors,
/// counts their basins and computes sigma = Fmax(k) / Fmax(1). Later starts know the
/// attractors of earlier ones (capture, see sequential_starts); which ones they know is fixed
/// by the options, so the result does not depend on the thread count. Throws InvalidOption
/// (options.validate()) before anything runs, e.g. for a set with no start.
AttractorSearch find_attractors(const Case& c, const AttractorSearchOptions& options = {},
                                const SearchSeeds& seeds = {});

/// True when two samples of stroboscopic points (at least 8 each) look like samples of one
/// set: a point of either is, in the median, no farther from the other sample than three
/// times the spacing within its own sample (median nearest-neighbour distances, scaled).
/// Two windows of one chaotic attractor pass; two separate sets do not.
bool clouds_overlap(const std::vector<StroboscopicPoint>& a, const std::vector<StroboscopicPoint>& b,
                    double omega_rad_s);

/// True when the two reports describe the same attractor: same class and k, and for periodic
/// ones the stroboscopic points coincide up to a cyclic shift; for irregular ones the loads
/// agree within 2 % or the stroboscopic clouds overlap (clouds_overlap). Under a drifting mass
/// (RegimeReport::mass_drifts) periodic ones of one k are one when Fmax and the frame
/// amplitude agree within 2 %: the starts end at different masses, so their points differ.
bool same_attractor(const RegimeReport& a, const RegimeReport& b, double tolerance);

}  // namespace vibroimpact
