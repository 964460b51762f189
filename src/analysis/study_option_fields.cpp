// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/study_option_fields.hpp"

#include <fmt/format.h>

namespace vibroimpact {
namespace {

using namespace dimensions;

// Budgets of the analysis: every period held is a stroboscopic sample (and a share of the
// series of the window) kept in memory, so counts are bounded where they are listed.
constexpr double kMaxPeriods = 1e7;        // transient and 0-1 test periods (~1 GB of samples)
constexpr double kMaxWindowPeriods = 1e6;  // the recorded steady window

template <class S>
FieldIdentity<S> line(std::string label, std::function<std::string(const S&)> text = {}) {
  return FieldIdentity<S>{std::move(label), std::move(text), "", ""};
}
template <class S>
FieldIdentity<S> covered_by(std::string field) {
  return FieldIdentity<S>{"", {}, std::move(field), ""};
}
template <class S>
FieldIdentity<S> excluded(std::string why) {
  return FieldIdentity<S>{"", {}, "", std::move(why)};
}

OptionFieldList<RegimeOptions> build_regime_fields() {
  using R = RegimeOptions;
  OptionFieldList<R> f;
  f.push_back(field("regime.max_multiplicity", &R::max_multiplicity, kDimensionless,
                    "largest multiplicity k looked for, 1", in_range(1, 64), line<R>("max multiplicity")));
  f.push_back(field("regime.min_transient_periods", &R::min_transient_periods, kDimensionless,
                    "never decide before this many periods, 1", in_range(0, kMaxPeriods),
                    line<R>("min transient periods")));
  f.push_back(field("regime.max_transient_periods", &R::max_transient_periods, kDimensionless,
                    "give up settling after this many periods, 1", in_range(1, kMaxPeriods),
                    line<R>("max transient periods")));
  f.push_back(field("regime.settle_window", &R::settle_window, kDimensionless,
                    "samples that must repeat at lag k (0: 2 max(k, 6)), 1", in_range(0, kMaxPeriods),
                    line<R>("settle window")));
  f.push_back(field("regime.tolerance", &R::tolerance, kDimensionless,
                    "scaled distance under which the stroboscopic map repeats, 1", positive(), line<R>("tolerance")));
  f.push_back(field("regime.loose_tolerance", &R::loose_tolerance, kDimensionless,
                    "repeat tolerance accepted at the end of the transient budget (not settled), 1", positive(),
                    line<R>("loose tolerance")));
  f.push_back(field("regime.analysis_periods", &R::analysis_periods, kDimensionless,
                    "periods recorded in the steady window (rounded up to a multiple of k), 1",
                    in_range(1, kMaxWindowPeriods), line<R>("analysis periods")));
  FieldBounds chaos = in_range(16, kMaxPeriods);
  chaos.zero_allowed = true;
  chaos.zero_means = "test the transient's second half";
  f.push_back(field("regime.chaos_test_periods", &R::chaos_test_periods, kDimensionless,
                    "extra periods for the 0-1 test when no period is found (0: the transient's second half), 1", chaos,
                    line<R>("chaos test periods")));
  f.push_back(field("regime.chaos_threshold", &R::chaos_threshold, kDimensionless,
                    "0-1 test statistic K above which a regime is chaotic, 1", in_range(0, 1),
                    line<R>("chaos threshold")));
  FieldBounds lyapunov = at_least(0);
  f.push_back(field("regime.lyapunov_periods", &R::lyapunov_periods, kDimensionless,
                    "periods averaged for the largest Lyapunov exponent of an irregular regime (0: none), 1",
                    lyapunov, line<R>("lyapunov periods")));
  f.push_back(field("regime.capture_tolerance", &R::capture_tolerance, kDimensionless,
                    "scaled distance at which a start has reached a known attractor (0: no capture), 1", at_least(0),
                    line<R>("capture tolerance")));
  f.push_back(field(
      "regime.extrapolate", &R::extrapolate, kDimensionless,
      "jump slowly converging transients to their extrapolated limit", {}, line<R>("extrapolation", [](const R& r) {
        return r.extrapolate ? fmt::format("trigger {} max jump {} max multiplier {}", r.extrapolation_trigger,
                                           r.max_extrapolation_jump, r.max_extrapolated_multiplier)
                             : std::string("off");
      })));
  f.push_back(field("regime.extrapolation_trigger", &R::extrapolation_trigger, kDimensionless,
                    "scaled near-repeat at which extrapolation is tried, 1", positive(),
                    covered_by<R>("regime.extrapolate")));
  f.push_back(field("regime.max_extrapolation_jump", &R::max_extrapolation_jump, kDimensionless,
                    "longest extrapolation jump (scaled), 1", positive(), covered_by<R>("regime.extrapolate")));
  f.push_back(field("regime.max_extrapolated_multiplier", &R::max_extrapolated_multiplier, kDimensionless,
                    "fitted |multiplier| at or above which no jump is made, 1", in_half_open_range(0.0, 1.0),
                    covered_by<R>("regime.extrapolate")));
  f.push_back(field("regime.stroboscope_phase", &R::stroboscope_phase_rad, kDimensionless,
                    "stroboscopic samples at omega t = 2 pi n + phase, rad", {}, line<R>("stroboscope phase")));
  f.push_back(choice_field("regime.mass_handling", &R::mass_handling, {"frozen", "drift"},
                           "variable load mass: frozen (at a constant mass) or drift (drift-compensated period test)",
                           line<R>("mass handling", [](const R& r) {
                             return std::string(r.mass_handling == MassHandling::FrozenMass ? "frozen"
                                                                                            : "drift-compensated");
                           })));
  f.push_back(field("regime.frozen_mass", &R::frozen_mass_kg, dimensions::kMass,
                    "load mass of mass_handling = frozen (unset: the law's initial mass), kg", positive(),
                    line<R>("frozen mass", [](const R& r) {
                      return r.frozen_mass_kg ? fmt::format("{} kg", *r.frozen_mass_kg) : std::string("initial mass");
                    })));
  f.push_back(
      field("regime.portrait_samples_per_period", &R::portrait_samples_per_period, kDimensionless,
            "phase-portrait samples per period, 1", in_range(1, 100000),
            excluded<R>("studies record no phase portrait (compute_sweep_point sets record_portrait = false)")));
  f.push_back(field("regime.record_portrait", &R::record_portrait, kDimensionless,
                    "record the phase portrait and force history of one cycle", {},
                    excluded<R>("studies record no phase portrait (compute_sweep_point sets it false)")));
  return f;
}

OptionFieldList<InitialConditionSet> build_start_fields() {
  using I = InitialConditionSet;
  OptionFieldList<I> f;
  f.push_back(field("starts.zero", &I::zero, kDimensionless, "start from rest at zero displacement", {},
                    line<I>("start zero")));
  f.push_back(field("starts.static_equilibrium", &I::static_equilibrium, kDimensionless,
                    "start from the static equilibrium", {}, line<I>("start static equilibrium")));
  f.push_back(field("starts.random", &I::random_starts, kDimensionless,
                    "random starts drawn from a box around the static equilibrium, 1", in_range(0, 1000000),
                    line<I>("random starts")));
  f.push_back(field("starts.seed", &I::seed, kDimensionless, "seed of the random starts", at_least(0),
                    line<I>("seed", [](const I& s) { return fmt::format("{}", s.seed); })));
  f.push_back(field("starts.displacement_box", &I::displacement_box_m, kLength,
                    "half-width of the random starts' w1 and w2, m", at_least(0), line<I>("displacement box")));
  f.push_back(field("starts.velocity_box", &I::velocity_box_mps, kVelocity,
                    "half-width of the random starts' v1 and v2, m/s", at_least(0), line<I>("velocity box")));
  f.push_back(field("starts.continuation_step", &I::continuation_step, kDimensionless,
                    "relative frequency step of the two continuation starts, from f (1 +- step) (0: none), 1",
                    in_range(0, 0.5), line<I>("continuation step")));
  return f;
}

OptionFieldList<AttractorSearchOptions> build_search_fields() {
  using A = AttractorSearchOptions;
  OptionFieldList<A> f;
  append_nested(f, &A::regime, regime_option_fields());
  append_nested(f, &A::starts, initial_condition_set_fields());
  f.push_back(field("search.identity_tolerance", &A::identity_tolerance, kDimensionless,
                    "scaled distance under which two attractors are one, 1", positive(),
                    line<A>("identity tolerance")));
  f.push_back(field("search.reference_force", &A::reference_force_n, kForce,
                    "sigma reference where no harmonic regime coexists (unset: none), N", positive(),
                    line<A>("reference force", [](const A& a) {
                      return a.reference_force_n ? fmt::format("{} N", *a.reference_force_n) : std::string("none");
                    })));
  f.push_back(field("search.coverage_share", &A::coverage_share, kDimensionless,
                    "basin share the search's coverage speaks of: the probability that one so large is unseen, 1",
                    in_open_range(0, 1), excluded<A>("a summary of the results, not a setting of the search")));
  f.push_back(field("search.harmonic_orbit_reference", &A::harmonic_orbit_reference, kDimensionless,
                    "sigma's reference where no stable harmonic regime coexists: the point's own harmonic orbit "
                    "(Newton, stable or not)",
                    {}, line<A>("harmonic orbit reference")));
  f.push_back(field("search.neighbour_sigma_reference", &A::neighbour_sigma_reference, kDimensionless,
                    "studies: where a point has no harmonic orbit, use the nearest harmonic point along the first "
                    "axis (another design; warned)",
                    {}, line<A>("neighbour sigma reference")));
  // Added with the neighbour seeds (issue 13): a store from before holds no end states to
  // seed from; its study text lacks this line, so it is refused as another study.
  f.push_back(field("search.neighbour_seeds", &A::neighbour_seeds, kDimensionless,
                    "studies: also start each point from its neighbouring points' attractors, and Newton for its "
                    "harmonic orbit from theirs (computed in passes: deterministic)",
                    {}, line<A>("neighbour seeds")));
  // Added with the capture by irregular attractors (issue 14): a store from before lacks
  // this line and is refused as another study.
  f.push_back(field("search.irregular_capture", &A::irregular_capture, kDimensionless,
                    "studies: stop a start whose stroboscopic samples stay on the cloud of a quasi-periodic or "
                    "chaotic attractor already found at the point for half the transient budget (the merge test, "
                    "window by window, and the same 0-1 class)",
                    {}, line<A>("irregular capture")));
  f.push_back(field("search.threads", &A::threads, kDimensionless, "worker threads (0: all cores), 1", {},
                    excluded<A>("results do not depend on the thread count")));
  f.push_back(field("search.sequential_starts", &A::sequential_starts, kDimensionless,
                    "run the starts one after another, each knowing the attractors found before it", {},
                    excluded<A>("a study always runs the starts of a point in sequence (compute_sweep_point)")));
  return f;
}

OptionFieldList<BifurcationOptions> build_bifurcation_fields() {
  using B = BifurcationOptions;
  OptionFieldList<B> f;
  f.push_back(field("bifurcation.enabled", &B::enabled, kDimensionless,
                    "also compute the bifurcation diagram by continuation along the only axis", {},
                    line<B>("bifurcation")));
  f.push_back(field("bifurcation.sample_periods", &B::sample_periods, kDimensionless,
                    "periods recorded per continuation step after the regime settled, 1", at_least(1),
                    line<B>("bifurcation sample periods")));
  return f;
}

OptionFieldList<SweepDefinition> build_sweep_fields() {
  OptionFieldList<SweepDefinition> f;
  append_nested(f, &SweepDefinition::search, attractor_search_option_fields());
  append_nested(f, &SweepDefinition::bifurcation, bifurcation_option_fields());
  return f;
}

}  // namespace

const OptionFieldList<RegimeOptions>& regime_option_fields() {
  static const auto list = build_regime_fields();
  return list;
}
const OptionFieldList<InitialConditionSet>& initial_condition_set_fields() {
  static const auto list = build_start_fields();
  return list;
}
const OptionFieldList<AttractorSearchOptions>& attractor_search_option_fields() {
  static const auto list = build_search_fields();
  return list;
}
const OptionFieldList<BifurcationOptions>& bifurcation_option_fields() {
  static const auto list = build_bifurcation_fields();
  return list;
}
const OptionFieldList<SweepDefinition>& sweep_definition_fields() {
  static const auto list = build_sweep_fields();
  return list;
}

// ---- validate() of the options structs ------------------------------------------------------

void RegimeOptions::validate() const {
  validate_fields(regime_option_fields(), *this);
  if (min_transient_periods > max_transient_periods)
    throw InvalidOption("regime.min_transient_periods",
                        fmt::format("({}) is more than regime.max_transient_periods ({})", min_transient_periods,
                                    max_transient_periods));
  if (frozen_mass_kg && mass_handling != MassHandling::FrozenMass)
    throw InvalidOption("regime.frozen_mass", "needs regime.mass_handling = frozen");
}

void InitialConditionSet::validate() const {
  validate_fields(initial_condition_set_fields(), *this);
  if (!zero && !static_equilibrium && random_starts < 1)
    throw InvalidOption("starts.random",
                        "the set has no start: give starts.zero, starts.static_equilibrium or "
                        "starts.random > 0");
}

void AttractorSearchOptions::validate() const {
  regime.validate();
  starts.validate();
  validate_fields(attractor_search_option_fields(), *this);
}

void BifurcationOptions::validate() const { validate_fields(bifurcation_option_fields(), *this); }

}  // namespace vibroimpact
