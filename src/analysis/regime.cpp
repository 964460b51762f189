// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/regime.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <sstream>

#include "vibroimpact/analysis/chaos_test.hpp"
#include "vibroimpact/analysis/fixed_point_extrapolation.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

const char* to_string(RegimeClass c) {
  switch (c) {
    case RegimeClass::Periodic: return "periodic";
    case RegimeClass::QuasiPeriodic: return "quasi_periodic";
    case RegimeClass::Chaotic: return "chaotic";
    case RegimeClass::NoImpacts: return "no_impacts";
    case RegimeClass::Diverged: return "diverged";
    case RegimeClass::Failed: return "failed";
  }
  return "unknown";
}

namespace {

bool is_constant_mass(const MassLaw& law) { return std::holds_alternative<ConstantMass>(law); }

/// Scale of the last `window` samples (the settled part), for the period tests.
PointScale tail_scale(const std::vector<StroboscopicPoint>& points, std::size_t window, double omega) {
  const std::size_t n = std::min(points.size(), window);
  return scale_of({points.end() - static_cast<long>(n), points.end()}, omega);
}

/// A slowly decaying alternation, or a slow spiral whose rotation is near d/k, can make lag k
/// pass before its divisor d: the smallest divisor of k whose residual is within
/// `divisor_tolerance`.
int smallest_passing_divisor(const std::vector<StroboscopicPoint>& points, int k, std::size_t window,
                             double divisor_tolerance, PeriodTest test, const PointScale& scale) {
  for (int d = 1; d < k; ++d)
    if (k % d == 0 && period_residual(points, d, window, test, scale) <= divisor_tolerance) return d;
  return k;
}

/// A known periodic orbit to capture starts by.
struct KnownOrbit {
  int index = -1;
  std::vector<StroboscopicPoint> points;  // the k points in time order
  PointScale scale;
};

std::vector<KnownOrbit> known_orbits(const std::vector<RegimeReport>& known, double omega) {
  std::vector<KnownOrbit> orbits;
  for (std::size_t i = 0; i < known.size(); ++i) {
    const RegimeReport& r = known[i];
    const bool periodic = r.regime == RegimeClass::Periodic || r.regime == RegimeClass::NoImpacts;
    if (!periodic || r.multiplicity < 1 || r.stroboscope.size() != static_cast<std::size_t>(r.multiplicity)) continue;
    orbits.push_back({static_cast<int>(i), r.stroboscope, scale_of(r.stroboscope, omega)});
  }
  return orbits;
}

/// The known orbit whose points the last k + 2 samples follow, in order, within `tolerance`.
std::optional<int> captured_by(const std::vector<StroboscopicPoint>& samples, const std::vector<KnownOrbit>& orbits,
                               double tolerance) {
  for (const KnownOrbit& orbit : orbits) {
    const std::size_t k = orbit.points.size();
    if (samples.size() < k + 2) continue;
    for (std::size_t shift = 0; shift < k; ++shift) {
      bool follows = true;
      for (std::size_t j = 0; j < k + 2 && follows; ++j)
        follows = scaled_distance(samples[samples.size() - 1 - j], orbit.points[(shift + k - j % k) % k], orbit.scale) <=
                  tolerance;
      if (follows) return orbit.index;
    }
  }
  return std::nullopt;
}

/// The extrapolated limit to jump to from sample `s` (the last of `points`), or nullopt;
/// `near` is the smallest lag that repeats within the extrapolation trigger.
/// Six lag-k samples after the last jump are needed for one estimate, seven for two, one
/// cycle apart (so at the same point of the k-cycle). Only towards an attractor: both fitted
/// maps contracting, the two estimates agreeing, and the jump neither tiny nor too long.
std::optional<MachineState> extrapolation_jump(const Case& c, const MachineState& s,
                                               const std::vector<StroboscopicPoint>& points, std::size_t last_jump,
                                               std::optional<int> near, const PointScale& scale,
                                               const RegimeOptions& o) {
  if (!near) return std::nullopt;
  const std::size_t k = static_cast<std::size_t>(*near);
  // Both estimates read only samples after the last jump (the last 5 k + 1, and those one
  // cycle earlier).
  if (points.size() - last_jump < 6 * k + 1) return std::nullopt;
  const std::span<const StroboscopicPoint> all(points);
  const auto estimate = extrapolate_fixed_point(all, *near, scale);
  const auto previous = extrapolate_fixed_point(all.first(all.size() - k), *near, scale);
  if (!estimate || !previous) return std::nullopt;
  if (!(std::max(estimate->largest_multiplier, previous->largest_multiplier) < o.max_extrapolated_multiplier))
    return std::nullopt;
  const StroboscopicPoint& limit = estimate->limit;
  const double jump = scaled_distance(limit, points.back(), scale);
  if (!(jump <= o.max_extrapolation_jump) || jump <= o.tolerance) return std::nullopt;
  constexpr double kEstimateAgreement = 0.3;  // of the jump
  if (!(scaled_distance(limit, previous->limit, scale) <= kEstimateAgreement * jump)) return std::nullopt;
  MachineState to = s;
  to.x[kW2] = limit.w2;
  to.x[kV2] = limit.v2;
  if (c.excitation.kind != ExcitationKind::PrescribedMotion) {  // a prescribed frame stays on its motion
    to.x[kW1] = limit.w1;
    to.x[kV1] = limit.v1;
  }
  to.mode = consistent_contact_mode(c, to.x);
  return to;
}

}  // namespace

double next_stroboscopic_instant(const Case& c, double t, double phase_rad) {
  const double period = c.excitation.period_s();
  const double offset = phase_rad / (2.0 * std::numbers::pi) * period;
  const double from = std::max(t, c.excitation.ramp_end_s());
  const double n = std::ceil((from - offset) / period - 1e-9);
  return offset + n * period;
}

RegimeReport analyse_regime(const Case& case_in, const MachineState& start_in, const RegimeOptions& o,
                            const std::vector<RegimeReport>& known) {
  RegimeReport report;
  report.excitation_frequency_hz = case_in.excitation.frequency_hz;
  Case c = case_in;
  c.output.write_timeseries = false;
  MachineState start = start_in;
  PeriodTest test = PeriodTest::Repeat;
  std::string mass_note;
  if (!is_constant_mass(c.load_mass)) {
    if (o.mass_handling == MassHandling::FrozenMass) {
      const double m = o.frozen_mass_kg.value_or(initial_mass(c.load_mass));
      c.load_mass = ConstantMass{m};
      start.x[kMass] = m;
      start.mass_at_floor = false;
      std::ostringstream s;
      s << "load mass frozen at " << m << " kg; ";
      mass_note = s.str();
    } else {
      test = PeriodTest::DriftCompensated;
      mass_note = "variable mass, slow drift compensated; ";
    }
  }
  const double period = c.excitation.period_s();
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  const int max_k = std::max(1, o.max_multiplicity);
  // Samples that must repeat: the option, or two cycles of the lag tested (at least six),
  // so a harmonic regime is recognised without waiting for a window sized for k = max_k.
  const std::size_t window = static_cast<std::size_t>(std::max(o.settle_window, 0));
  const std::size_t scale_window = window > 0 ? window : default_settle_window(max_k);
  // Make sure the run starts after any frequency ramp: regimes are those of the working frequency.
  const double t_sample0 = next_stroboscopic_instant(c, start.t_s, o.stroboscope_phase_rad);

  // 1. Transient: run until the stroboscopic sequence repeats.
  std::vector<StroboscopicPoint> points;
  points.reserve(static_cast<std::size_t>(o.max_transient_periods) + 1);
  std::optional<int> found;
  SimulateOptions so;
  so.record_timeseries = false;
  so.record_impacts = false;
  so.stroboscope_period_s = period;
  so.stroboscope_offset_s = t_sample0;
  // Capture needs a fixed orbit to compare with: constant or frozen mass only.
  const std::vector<KnownOrbit> orbits =
      o.capture_tolerance > 0.0 && test == PeriodTest::Repeat ? known_orbits(known, omega) : std::vector<KnownOrbit>{};
  std::optional<int> captured;
  // Extrapolation needs a fixed map and smooth dependence on the state (soft contact).
  const bool may_extrapolate = o.extrapolate && test == PeriodTest::Repeat &&
                               !std::holds_alternative<NewtonRestitutionContact>(c.contact);
  std::optional<MachineState> jump_to;
  std::size_t last_jump = 0;  // sample count at the last jump (later samples are post-jump)
  so.on_stroboscope = [&](const MachineState& s) {
    points.push_back(stroboscopic_point(s));
    if (!orbits.empty() && (captured = captured_by(points, orbits, o.capture_tolerance))) return false;
    const std::size_t n = points.size();
    if (static_cast<int>(n) < o.min_transient_periods) return true;
    const PointScale scale = tail_scale(points, scale_window, omega);
    const std::vector<double> residuals = period_residuals(points, max_k, window, test, scale);
    found = smallest_lag_within(residuals, o.tolerance);
    if (found || !may_extrapolate) return !found.has_value();
    const std::optional<MachineState> to =
        extrapolation_jump(c, s, points, last_jump, smallest_lag_within(residuals, o.extrapolation_trigger), scale, o);
    if (!to) return true;
    points.back() = stroboscopic_point(*to);
    last_jump = n - 1;
    jump_to = *to;
    return false;
  };
  const double t_transient_end = t_sample0 + o.max_transient_periods * period + 1e-9 * period;
  SimulationResult transient;
  for (MachineState from = start;;) {
    transient = simulate_from(c, from, t_transient_end, so);
    if (!jump_to || !ended_as_asked(transient.status)) break;
    // Go on from the extrapolated state, at the sample's instant (already in `points`).
    from = *jump_to;
    jump_to.reset();
    so.stroboscope_offset_s = from.t_s + period;
    ++report.extrapolations;
  }
  report.transient_periods = static_cast<int>(points.size());
  if (transient.status == RunStatus::Diverged) {
    report.regime = RegimeClass::Diverged;
    report.method = "state bound";
    report.detail = mass_note + transient.status_message;
    report.end_state = transient.final_state;
    return report;
  }
  if (!ended_as_asked(transient.status)) {  // the stroboscope callback stops it on purpose
    report.regime = RegimeClass::Failed;
    report.method = "solver";
    report.detail = mass_note + std::string(to_string(transient.status)) + ": " + transient.status_message;
    report.end_state = transient.final_state;
    return report;
  }
  if (captured) {
    const int periods = static_cast<int>(points.size());
    report = known[static_cast<std::size_t>(*captured)];
    report.captured_by = *captured;
    report.transient_periods = periods;
    report.settled = true;
    report.end_state = transient.final_state;
    report.detail = mass_note + "captured after " + std::to_string(periods) +
                    " periods: followed a known attractor's orbit for k + 2 periods within " +
                    std::to_string(o.capture_tolerance);
    report.method = "capture by a known attractor";
    return report;
  }
  MachineState state = transient.final_state;
  bool loose = false;
  const double strict_divisor_tolerance = std::max(10.0 * o.tolerance, o.loose_tolerance);
  if (found) {
    // A k-orbit whose points are within the loose tolerance of a d-orbit is that d-orbit.
    found = smallest_passing_divisor(points, *found, window, strict_divisor_tolerance, test,
                                     tail_scale(points, scale_window, omega));
  }
  report.settled = found.has_value();
  int k = found.value_or(0);
  std::size_t transient_samples = points.size();

  // 2. No repeat within the limit: quasi-periodic or chaotic, by the 0-1 test on the
  //    stroboscopic samples of the coordinate that varies most (w1 is constant when the
  //    frame's motion is prescribed).
  if (!found && o.chaos_test_periods > 0) {
    std::vector<StroboscopicPoint> more_points;
    SimulateOptions more = so;
    more.on_stroboscope = [&](const MachineState& s) { more_points.push_back(stroboscopic_point(s)); return true; };
    more.stroboscope_offset_s = next_stroboscopic_instant(c, state.t_s, o.stroboscope_phase_rad);
    const SimulationResult extra = simulate_from(c, state, state.t_s + o.chaos_test_periods * period, more);
    if (extra.status == RunStatus::Diverged) {
      report.regime = RegimeClass::Diverged;
      report.method = "state bound";
      report.detail = mass_note + extra.status_message;
      return report;
    }
    state = extra.final_state;
    // A very slowly converging periodic regime may have settled during the extra periods:
    // the repeat test on their end comes first, the 0-1 test only if it still fails.
    const PointScale more_scale = tail_scale(more_points, scale_window, omega);
    if (const auto late = detect_multiplicity(more_points, max_k, window, o.tolerance, test, more_scale)) {
      found = late;
      report.settled = true;
    } else if (const auto slow = detect_multiplicity(more_points, max_k, window, o.loose_tolerance, test, more_scale)) {
      // Slowly converging (a Floquet multiplier near the unit circle): a looser repeat still
      // identifies the regime; settled stays false and the method says so.
      found = slow;
      loose = true;
    }
    if (found) {
      k = smallest_passing_divisor(more_points, *found, window, loose ? 10.0 * o.loose_tolerance : strict_divisor_tolerance,
                                   test, more_scale);
      found = k;
      report.transient_periods += static_cast<int>(more_points.size());
    }
    transient_samples = points.size();
    points.insert(points.end(), more_points.begin(), more_points.end());
  } else if (!found) {
    // No extra periods: the loose repeat on the transient's end, then the 0-1 test on its
    // second half (the first half is the most transient).
    if (const auto slow = detect_multiplicity(points, max_k, window, o.loose_tolerance, test,
                                              tail_scale(points, scale_window, omega))) {
      k = smallest_passing_divisor(points, *slow, window, 10.0 * o.loose_tolerance, test,
                                   tail_scale(points, scale_window, omega));
      found = k;
      loose = true;
    }
    transient_samples = points.size() / 2;
  }
  if (!found) {
    const bool use_w2 = [&] {
      double w1_lo = 1e300, w1_hi = -1e300, w2_lo = 1e300, w2_hi = -1e300;
      for (std::size_t i = transient_samples; i < points.size(); ++i) {
        w1_lo = std::min(w1_lo, points[i].w1); w1_hi = std::max(w1_hi, points[i].w1);
        w2_lo = std::min(w2_lo, points[i].w2); w2_hi = std::max(w2_hi, points[i].w2);
      }
      return (w2_hi - w2_lo) > (w1_hi - w1_lo);
    }();
    std::vector<double> tail;
    for (std::size_t i = transient_samples; i < points.size(); ++i)
      tail.push_back(use_w2 ? points[i].w2 : points[i].w1);
    report.zero_one_k = zero_one_test_k(tail);
    report.regime = report.zero_one_k > o.chaos_threshold ? RegimeClass::Chaotic : RegimeClass::QuasiPeriodic;
    std::ostringstream s;
    s << "0-1 test for chaos (Gottwald-Melbourne) on " << tail.size() << " stroboscopic samples of "
      << (use_w2 ? "w2" : "w1") << ": K = "
      << report.zero_one_k;
    report.method = s.str();
    report.detail = mass_note + "no repeat with k <= " + std::to_string(max_k) + " within " +
                    std::to_string(o.max_transient_periods) + " periods";
  } else {
    report.regime = RegimeClass::Periodic;
    report.multiplicity = k;
    const PointScale scale = scale_of(points, omega);
    report.period_residual = period_residual(points, k, window, test, scale);
    report.method = std::string(to_string(test)) + (loose ? " at the loose tolerance (slow convergence)" : "");
    std::ostringstream s;
    s << mass_note << (loose ? "not settled within " : "settled after ") << points.size() << " periods; residual "
      << report.period_residual << (loose ? " <= loose tolerance " : " <= tolerance ")
      << (loose ? o.loose_tolerance : o.tolerance);
    report.detail = s.str();
  }

  // 3. Steady window: record impacts, forces, amplitudes and the portrait over k periods.
  const int cycle = std::max(1, k);
  const int window_periods = ((std::max(o.analysis_periods, cycle) + cycle - 1) / cycle) * cycle;
  Case cw = c;
  cw.output.write_timeseries = o.record_portrait;
  cw.output.sample_rate_hz = o.portrait_samples_per_period / period;
  SimulateOptions wo;
  wo.record_timeseries = o.record_portrait;
  wo.record_impacts = true;
  wo.steady_fraction = 1.0;
  wo.stroboscope_period_s = period;
  const double t_window0 = next_stroboscopic_instant(c, state.t_s, o.stroboscope_phase_rad);
  wo.stroboscope_offset_s = t_window0;
  // Start the window on a stroboscopic instant so its samples and portrait align with the map.
  if (t_window0 > state.t_s) {
    SimulateOptions align;
    align.record_timeseries = false;
    align.record_impacts = false;
    const SimulationResult a = simulate_from(c, state, t_window0, align);
    state = a.final_state;
  }
  const SimulationResult w = simulate_from(cw, state, t_window0 + window_periods * period, wo);
  report.window_periods = window_periods;
  report.end_state = w.final_state;
  if (w.status == RunStatus::Diverged) {
    report.regime = RegimeClass::Diverged;
    report.detail = mass_note + w.status_message;
    return report;
  }
  report.impacts_in_window = static_cast<int>(w.impacts.size());
  report.impacts_per_cycle = static_cast<double>(w.impacts.size()) * cycle / window_periods;
  report.max_impact_force_n = w.max_contact_force_n;
  report.max_support_force_n = w.max_support_force_n;
  report.frame_amplitude_m = w.frame_amplitude_m;
  double v_sum = 0.0;
  for (const auto& im : w.impacts) v_sum += im.impact_velocity_mps;
  report.mean_impact_velocity_mps = w.impacts.empty() ? 0.0 : v_sum / static_cast<double>(w.impacts.size());
  report.load_amplitude_m = w.load_amplitude_m;
  const std::size_t keep = report.regime == RegimeClass::Periodic ? static_cast<std::size_t>(cycle) : w.stroboscope.size();
  for (std::size_t i = w.stroboscope.size() >= keep ? w.stroboscope.size() - keep : 0; i < w.stroboscope.size(); ++i)
    report.stroboscope.push_back(stroboscopic_point(w.stroboscope[i]));
  if (o.record_portrait) {
    const double t_cycle_end = t_window0 + cycle * period * (1.0 + 1e-9);
    const TimeSeries& s = w.series;
    for (std::size_t i = 0; i < s.size() && s.t_s[i] <= t_cycle_end; ++i) {
      report.t_s.push_back(s.t_s[i]);
      report.w1_m.push_back(s.w1_m[i]);
      report.v1_mps.push_back(s.v1_mps[i]);
      report.w2_m.push_back(s.w2_m[i]);
      report.v2_mps.push_back(s.v2_mps[i]);
      report.contact_force_n.push_back(s.contact_force_n[i]);
      report.support_force_n.push_back(s.support_force_n[i]);
    }
  }
  if (report.impacts_in_window == 0) {
    const bool touching = w.final_state.mode != ContactMode::Separated;
    // The motion is still periodic (or not) as found; only the class says "no impacts".
    report.regime = RegimeClass::NoImpacts;
    report.detail = mass_note + (touching ? "the load never leaves the grid" : "the load never touches the grid");
  }
  return report;
}

}  // namespace vibroimpact
