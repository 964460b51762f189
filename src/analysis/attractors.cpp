// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <new>
#include <numbers>
#include <optional>
#include <random>
#include <variant>

#include <fmt/format.h>

#include "vibroimpact/analysis/carried_state.hpp"
#include "vibroimpact/analysis/harmonic_orbit.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/sigma_reference.hpp"
#include "vibroimpact/simulation/simulate.hpp"
#include "vibroimpact/util/early_stop.hpp"
#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {
namespace {

/// Uniform in [lo, hi) from a 64-bit engine, by the same arithmetic on every platform
/// (std::uniform_real_distribution is implementation-defined).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

int class_rank(RegimeClass c) { return static_cast<int>(c); }

/// Median over the points of `from` of the distance to the nearest point of `to` (another
/// point than itself when the two are the same set).
double median_nearest_distance(const std::vector<StroboscopicPoint>& from, const std::vector<StroboscopicPoint>& to,
                               const PointScale& scale, bool same_set) {
  std::vector<double> d;
  d.reserve(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < to.size(); ++j)
      if (!same_set || i != j) nearest = std::min(nearest, scaled_distance(from[i], to[j], scale));
    d.push_back(nearest);
  }
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

bool clouds_overlap(const std::vector<StroboscopicPoint>& a, const std::vector<StroboscopicPoint>& b,
                    double omega_rad_s) {
  constexpr std::size_t kMinPoints = 8;
  constexpr double kMaxRatio = 3.0;
  if (a.size() < kMinPoints || b.size() < kMinPoints) return false;
  std::vector<StroboscopicPoint> both = a;
  both.insert(both.end(), b.begin(), b.end());
  const PointScale scale = scale_of(both, omega_rad_s);
  const double within_a = median_nearest_distance(a, a, scale, true);
  const double within_b = median_nearest_distance(b, b, scale, true);
  if (!(within_a > 0.0) || !(within_b > 0.0)) return false;
  return median_nearest_distance(a, b, scale, false) <= kMaxRatio * within_a &&
         median_nearest_distance(b, a, scale, false) <= kMaxRatio * within_b;
}

std::vector<MachineState> initial_states(const Case& c, const InitialConditionSet& set) {
  set.validate();
  std::vector<MachineState> states;
  Case cz = c;
  if (set.zero) {
    cz.initial.kind = InitialConditionKind::Zero;
    states.push_back(initial_state(cz));
  }
  Case cs = c;
  cs.initial.kind = InitialConditionKind::StaticEquilibrium;
  const MachineState eq = initial_state(cs);
  if (set.static_equilibrium) states.push_back(eq);
  std::mt19937_64 rng(set.seed);
  const double penetration = eq.x[kW2] - eq.x[kW1];
  const bool kinematic = c.excitation.kind == ExcitationKind::PrescribedMotion;
  for (int i = 0; i < set.random_starts; ++i) {
    // Four draws per start in a fixed order (the same sequence for every drive).
    const double frame_offset = uniform(rng, -set.displacement_box_m, set.displacement_box_m);
    const double frame_velocity = uniform(rng, -set.velocity_box_mps, set.velocity_box_mps);
    const double lift = uniform(rng, 0.0, set.displacement_box_m);
    const double load_velocity = uniform(rng, -set.velocity_box_mps, set.velocity_box_mps);
    MachineState s = eq;
    // A prescribed frame is on its motion (eq holds it at t = 0); a free frame is displaced.
    if (!kinematic) {
      s.x[kW1] = eq.x[kW1] + frame_offset;
      s.x[kV1] = frame_velocity;
    }
    // The load starts on or above the grid, relative to where the grid is: never inside it
    // beyond the static penetration. Under a prescribed drive its velocity is drawn relative
    // to the grid's too.
    s.x[kW2] = s.x[kW1] + penetration - lift;
    s.x[kV2] = kinematic ? s.x[kV1] + load_velocity : load_velocity;
    s.mode = consistent_contact_mode(c, s.x);
    states.push_back(s);
  }
  return states;
}

std::vector<MachineState> continuation_states(const Case& c, const InitialConditionSet& set,
                                              const RegimeOptions& regime, unsigned threads) {
  if (!(set.continuation_step > 0.0)) return {};
  const double factors[] = {1.0 + set.continuation_step, 1.0 - set.continuation_step};
  std::vector<std::optional<MachineState>> ends(std::size(factors));
  RegimeOptions o = regime;
  o.record_portrait = false;
  parallel_for(ends.size(), threads, [&](std::size_t i) {
    Case neighbour = c;
    neighbour.excitation.frequency_hz = c.excitation.frequency_hz * factors[i];
    neighbour.initial.kind = InitialConditionKind::StaticEquilibrium;
    const RegimeReport r = analyse_regime(neighbour, initial_state(neighbour), o);
    if (r.regime == RegimeClass::Diverged || r.regime == RegimeClass::Failed) return;
    ends[i] = carried_over(c, r.end_state, o);
  });
  std::vector<MachineState> states;
  for (const auto& e : ends)
    if (e) states.push_back(*e);
  return states;
}
namespace {
// Fmax and frame amplitude within 2 %.
bool same_loads(const RegimeReport& a, const RegimeReport& b) {
  const double fa = a.max_impact_force_n, fb = b.max_impact_force_n;
  return std::abs(fa - fb) <= 0.02 * std::max({fa, fb, 1.0}) &&
         std::abs(a.frame_amplitude_m - b.frame_amplitude_m) <= 0.02 * std::max(a.frame_amplitude_m, 1e-6);
}
}  // namespace

bool same_attractor(const RegimeReport& a, const RegimeReport& b, double tolerance) {
  if (a.regime != b.regime) return false;
  if (a.regime == RegimeClass::Diverged || a.regime == RegimeClass::Failed) return true;
  if (a.regime != RegimeClass::Periodic) {
    // Irregular or impact-free regimes: the same loads, or stroboscopic clouds that overlap
    // (the maximum of a chaotic force over a short window is too noisy to tell alone).
    return same_loads(a, b) || clouds_overlap(a.stroboscope, b.stroboscope,
                                        2.0 * std::numbers::pi * std::max(a.excitation_frequency_hz, 1e-9));
  }
  if (a.multiplicity != b.multiplicity) return false;
  // A drifting mass: each start's window ends at its own mass, its points shifted by the drift.
  if (a.mass_drifts || b.mass_drifts) return same_loads(a, b);
  const std::size_t k = a.stroboscope.size();
  if (k == 0 || b.stroboscope.size() != k) return k == b.stroboscope.size();
  std::vector<StroboscopicPoint> both = a.stroboscope;
  both.insert(both.end(), b.stroboscope.begin(), b.stroboscope.end());
  const PointScale s = scale_of(both, 2.0 * std::numbers::pi * std::max(a.excitation_frequency_hz, 1e-9));
  // Two not fully settled reports of one slowly converging orbit differ by about their
  // residuals: widen the identity tolerance accordingly.
  tolerance = std::max(tolerance, 20.0 * std::max(a.period_residual, b.period_residual));
  for (std::size_t shift = 0; shift < k; ++shift) {
    double worst = 0.0;
    for (std::size_t j = 0; j < k; ++j)
      worst = std::max(worst, scaled_distance(a.stroboscope[j], b.stroboscope[(j + shift) % k], s));
    if (worst <= tolerance) return true;
  }
  return false;
}

namespace {

/// One start's report, or none when the search stopped before or while it ran (its end
/// after a cancel is left out: the run may have been cut short).
std::optional<RegimeReport> analyse_start(const Case& c, const MachineState& start, const RegimeOptions& regime,
                                          const std::vector<RegimeReport>& known, std::size_t index, EarlyStop& stop) {
  if (stop.requested()) return std::nullopt;
  try {
    RegimeReport r = analyse_regime(c, start, regime, known);
    if (r.method == "cancelled")  // cut short inside this start: the reason says where
      stop.note(fmt::format("interrupted in start {} ({}, by the caller, e.g. Ctrl-C; that start is left out)",
                            index + 1, r.detail));
    if (stop.requested()) return std::nullopt;
    return r;
  } catch (const std::bad_alloc&) {
    stop.note(fmt::format("out of memory (std::bad_alloc) in start {}", index + 1));
    return std::nullopt;
  }
}

/// The report of every start (none for the starts not run: EarlyStop). Which attractors a
/// start knows (for capture) is fixed by the options, never by the thread count:
/// sequentially, all found before it; otherwise the first start's.
std::vector<std::optional<RegimeReport>> analyse_starts(const Case& c, const std::vector<MachineState>& starts,
                                                        const AttractorSearchOptions& options, EarlyStop& stop) {
  std::vector<std::optional<RegimeReport>> reports(starts.size());
  if (options.sequential_starts) {
    std::vector<RegimeReport> known;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      reports[i] = analyse_start(c, starts[i], options.regime, known, i, stop);
      if (reports[i] && reports[i]->captured_by < 0) known.push_back(*reports[i]);
    }
    return reports;
  }
  if (starts.empty()) return reports;
  reports[0] = analyse_start(c, starts[0], options.regime, {}, 0, stop);
  std::vector<RegimeReport> known;
  if (reports[0]) known.push_back(*reports[0]);
  parallel_for(starts.size() - 1, options.threads, [&](std::size_t i) {
    reports[i + 1] = analyse_start(c, starts[i + 1], options.regime, known, i + 1, stop);
  });
  return reports;
}

/// Equal reports merged into attractors (same_attractor), in order of first appearance, with
/// their starts counted (not the first `seeds`: SearchSeeds); the starts not run are skipped.
std::vector<Attractor> merge_attractors(std::vector<std::optional<RegimeReport>> runs, double identity_tolerance,
                                        std::size_t seeds) {
  std::vector<Attractor> attractors;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i]) continue;
    RegimeReport& report = *runs[i];
    auto it = std::find_if(attractors.begin(), attractors.end(), [&](const Attractor& a) {
      return same_attractor(a.report, report, identity_tolerance);
    });
    if (it == attractors.end()) {
      Attractor a;
      a.report = std::move(report);
      attractors.push_back(std::move(a));
      it = attractors.end() - 1;
    } else if (it->report.regime == RegimeClass::Chaotic || it->report.regime == RegimeClass::QuasiPeriodic) {
      // Each start's window is another sample of the irregular set: its loads are the largest seen.
      RegimeReport& r = it->report;
      r.max_impact_force_n = std::max(r.max_impact_force_n, report.max_impact_force_n);
      r.max_support_force_n = std::max(r.max_support_force_n, report.max_support_force_n);
      r.frame_amplitude_m = std::max(r.frame_amplitude_m, report.frame_amplitude_m);
      r.load_amplitude_m = std::max(r.load_amplitude_m, report.load_amplitude_m);
    }
    if (i >= seeds) ++it->starts_reached;
    it->start_indices.push_back(static_cast<int>(i));
  }
  return attractors;
}

/// The case whose harmonic orbit is sigma's reference: the analysed one (mass frozen as the
/// regime analysis freezes it).
Case orbit_case(const Case& c, const RegimeOptions& o) {
  Case out = c;
  if (!std::holds_alternative<ConstantMass>(c.load_mass) && o.mass_handling == MassHandling::FrozenMass)
    out.load_mass = ConstantMass{o.frozen_mass_kg.value_or(initial_mass(c.load_mass))};
  return out;
}

/// sigma (sigma_reference.hpp): the coexisting harmonic regime, else the point's own harmonic
/// orbit (stable or not), else the caller's force, else none.
void set_sigma(const Case& c, AttractorSearch& search, const AttractorSearchOptions& options,
               const std::vector<MachineState>& harmonic_guesses) {
  SigmaReference reference;
  HarmonicOrbitResult orbit;
  if (const Attractor* harmonic = coexisting_harmonic(search.attractors)) {
    reference = {harmonic->report.max_impact_force_n, "coexisting harmonic regime (k = 1)"};
    search.harmonic_force_n = reference.force_n;
    search.harmonic_state = harmonic->report.end_state;
  } else if (options.harmonic_orbit_reference &&
             (orbit = find_harmonic_orbit(orbit_case(c, options.regime), search.attractors,
                                          harmonic_orbit_options(options.regime.solver), harmonic_guesses))
                 .found) {
    search.harmonic_state = orbit.orbit.state;
    const std::string stability = orbit.orbit.stable ? "stable" : "unstable";
    reference = {orbit.max_impact_force_n,
                 fmt::format("harmonic orbit (k = 1) of this point, {}, max |multiplier| {:.4f}", stability,
                             orbit.orbit.max_multiplier_modulus)};
    search.harmonic_force_n = reference.force_n;
    search.note = fmt::format("no start reached a harmonic regime; sigma uses this point's {} harmonic orbit ({})",
                              stability, orbit.how);
  } else if (options.reference_force_n) {
    reference = {*options.reference_force_n, "given reference force (no stable harmonic regime coexists)"};
    search.note = "no stable harmonic regime coexists; sigma uses the given reference force";
  } else {
    reference.source = "none: no harmonic regime or orbit found";
    search.note = "no harmonic regime or orbit found: sigma is undefined (NaN) here";
    if (!orbit.how.empty()) search.note += " (" + orbit.how + ")";
  }
  apply_sigma_reference(search.attractors, reference);
}

/// The coverage of the random starts, which are starts [first_random, first_random + n); the
/// starts before `own` are seeds, from `first_continuation` on continuation probes.
SearchCoverage coverage_of(const std::vector<Attractor>& attractors, int own, int first_random, int n,
                           int first_continuation, double share) {
  SearchCoverage cov;
  cov.random_starts = n;
  cov.stated_share = share;
  cov.miss_probability = std::pow(1.0 - share, n);
  cov.share_found_at_95 = n > 0 ? 1.0 - std::pow(0.05, 1.0 / n) : 1.0;
  for (const Attractor& a : attractors) {
    const auto random = std::count_if(a.start_indices.begin(), a.start_indices.end(),
                                      [&](int i) { return i >= first_random && i < first_random + n; });
    if (random == 1) ++cov.singletons;
    if (std::all_of(a.start_indices.begin(), a.start_indices.end(),
                    [&](int i) { return i < own || i >= first_continuation; }))
      ++cov.found_by_continuation_only;
  }
  cov.unseen_share_estimate = n > 0 ? static_cast<double>(cov.singletons) / n : 1.0;
  return cov;
}

}  // namespace

AttractorSearch find_attractors(const Case& c, const AttractorSearchOptions& options_in, const SearchSeeds& seeds) {
  options_in.validate();
  // The cancel flag reaches into each start's runs too (they end within 256 steps).
  AttractorSearchOptions options = options_in;
  if (!options.regime.cancel) options.regime.cancel = options.cancel;
  // The seeds first (their attractors can then capture the own starts), then the own starts.
  std::vector<MachineState> starts;
  for (const MachineState& s : seeds.starts) starts.push_back(carried_over(c, s, options.regime));
  const int own = static_cast<int>(starts.size());
  for (MachineState& s : initial_states(c, options.starts)) starts.push_back(std::move(s));
  const int first_continuation = static_cast<int>(starts.size());
  const int first_random = first_continuation - options.starts.random_starts;
  EarlyStop stop(options.cancel);
  if (!stop.requested()) {
    try {
      for (MachineState& s : continuation_states(c, options.starts, options.regime, options.threads))
        starts.push_back(std::move(s));
    } catch (const std::bad_alloc&) {
      stop.note("out of memory (std::bad_alloc) in the continuation starts");
    }
    if (options.cancel && options.cancel->load())
      stop.note("interrupted in the continuation starts (their analyses at f (1 +- step) cancelled by the caller, "
                "e.g. Ctrl-C)");
  }
  AttractorSearch search;
  search.planned_starts = static_cast<int>(starts.size()) - own;
  auto reports = analyse_starts(c, starts, options, stop);
  search.starts = static_cast<int>(
      std::count_if(reports.begin() + own, reports.end(), [](const auto& r) { return r.has_value(); }));
  search.stopped = stop.why();
  search.attractors = merge_attractors(std::move(reports), options.identity_tolerance, static_cast<std::size_t>(own));
  search.coverage = coverage_of(search.attractors, own, first_random, options.starts.random_starts,
                                first_continuation, options.coverage_share);
  for (auto& a : search.attractors) a.basin_share = static_cast<double>(a.starts_reached) / search.starts;
  std::stable_sort(search.attractors.begin(), search.attractors.end(), [](const Attractor& x, const Attractor& y) {
    if (class_rank(x.report.regime) != class_rank(y.report.regime))
      return class_rank(x.report.regime) < class_rank(y.report.regime);
    if (x.report.multiplicity != y.report.multiplicity) return x.report.multiplicity < y.report.multiplicity;
    return x.report.max_impact_force_n < y.report.max_impact_force_n;
  });
  // A search that stopped early reports what its finished starts found, without a further
  // harmonic-orbit search.
  AttractorSearchOptions sigma_options = options;
  if (!search.stopped.empty()) sigma_options.harmonic_orbit_reference = false;
  std::vector<MachineState> guesses;
  for (const MachineState& s : seeds.harmonic_guesses) guesses.push_back(carried_over(c, s, options.regime));
  set_sigma(c, search, sigma_options, guesses);
  return search;
}

}  // namespace vibroimpact
