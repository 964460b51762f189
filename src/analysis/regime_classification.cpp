// SPDX-License-Identifier: MIT
#include "regime_classification.hpp"

#include <algorithm>
#include <sstream>

#include "vibroimpact/analysis/chaos_test.hpp"

namespace vibroimpact {
namespace {

/// A period found, and how firmly.
struct PeriodFound {
  int k = 0;
  bool settled = false;  // at the strict tolerance
  bool loose = false;    // only at the loose tolerance (slow convergence)
};

double strict_divisor_tolerance(const RegimeOptions& o) { return std::max(10.0 * o.tolerance, o.loose_tolerance); }

/// A slowly decaying alternation, or a slow spiral whose rotation is near d/k, can make lag k
/// pass before its divisor d: the smallest divisor of k whose residual is within
/// `divisor_tolerance`. A k-orbit within that of a d-orbit is that d-orbit.
int smallest_passing_divisor(const RegimeSetup& setup, const std::vector<StroboscopicPoint>& points, int k,
                             double divisor_tolerance) {
  const PointScale scale = setup.tail_scale(points);
  for (int d = 1; d < k; ++d)
    if (k % d == 0 && period_residual(points, d, setup.window, setup.test, scale) <= divisor_tolerance) return d;
  return k;
}

/// The repeat test on the end of `points`: at the strict tolerance, else (when `try_strict`
/// is false or it fails) at the loose one; the lag reduced to its smallest passing divisor.
std::optional<PeriodFound> repeat_at_end(const RegimeSetup& setup, const std::vector<StroboscopicPoint>& points,
                                         bool try_strict) {
  const RegimeOptions& o = setup.options;
  const PointScale scale = setup.tail_scale(points);
  if (try_strict)
    if (const auto k = detect_multiplicity(points, setup.max_k, setup.window, o.tolerance, setup.test, scale))
      return PeriodFound{smallest_passing_divisor(setup, points, *k, strict_divisor_tolerance(o)), true, false};
  // Slowly converging (a Floquet multiplier near the unit circle): a looser repeat still
  // identifies the regime; settled stays false and the method says so.
  if (const auto k = detect_multiplicity(points, setup.max_k, setup.window, o.loose_tolerance, setup.test, scale))
    return PeriodFound{smallest_passing_divisor(setup, points, *k, 10.0 * o.loose_tolerance), false, true};
  return std::nullopt;
}

}  // namespace

RegimeClassification zero_one_classification(const RegimeSetup& setup, const std::vector<StroboscopicPoint>& points,
                                             std::size_t first) {
  const RegimeOptions& o = setup.options;
  double w1_lo = 1e300, w1_hi = -1e300, w2_lo = 1e300, w2_hi = -1e300;
  for (std::size_t i = first; i < points.size(); ++i) {
    w1_lo = std::min(w1_lo, points[i].w1);
    w1_hi = std::max(w1_hi, points[i].w1);
    w2_lo = std::min(w2_lo, points[i].w2);
    w2_hi = std::max(w2_hi, points[i].w2);
  }
  const bool use_w2 = (w2_hi - w2_lo) > (w1_hi - w1_lo);
  std::vector<double> tail;
  for (std::size_t i = first; i < points.size(); ++i) tail.push_back(use_w2 ? points[i].w2 : points[i].w1);
  RegimeClassification out;
  out.zero_one_samples.assign(points.begin() + static_cast<std::ptrdiff_t>(std::min(first, points.size())),
                              points.end());
  out.zero_one_k = zero_one_test_k(tail);
  out.regime = out.zero_one_k > o.chaos_threshold ? RegimeClass::Chaotic : RegimeClass::QuasiPeriodic;
  std::ostringstream s;
  s << "0-1 test for chaos (Gottwald-Melbourne) on " << tail.size() << " stroboscopic samples of "
    << (use_w2 ? "w2" : "w1") << ": K = " << out.zero_one_k;
  out.method = s.str();
  out.detail = setup.mass_note + "no repeat with k <= " + std::to_string(setup.max_k) + " within " +
               std::to_string(o.max_transient_periods) + " periods";
  return out;
}

namespace {

/// Periodic with multiplicity found.k; the residual over all `points`.
RegimeClassification periodic_classification(const RegimeSetup& setup, const std::vector<StroboscopicPoint>& points,
                                             const PeriodFound& found) {
  const RegimeOptions& o = setup.options;
  RegimeClassification out;
  out.regime = RegimeClass::Periodic;
  out.multiplicity = found.k;
  out.settled = found.settled;
  out.period_residual = period_residual(points, found.k, setup.window, setup.test, scale_of(points, setup.omega_rad_s));
  const bool loose = found.loose;
  out.method = std::string(to_string(setup.test)) + (loose ? " at the loose tolerance (slow convergence)" : "");
  std::ostringstream s;
  s << setup.mass_note << (loose ? "not settled within " : "settled after ") << points.size() << " periods; residual "
    << out.period_residual << (loose ? " <= loose tolerance " : " <= tolerance ")
    << (loose ? o.loose_tolerance : o.tolerance);
  out.detail = s.str();
  return out;
}

/// The samples of chaos_test_periods more periods from `state`, and how that run ended.
struct ExtraPeriods {
  SimulationResult run;
  std::vector<StroboscopicPoint> points;
};

ExtraPeriods run_extra_periods(const RegimeSetup& setup, const MachineState& state) {
  const RegimeOptions& o = setup.options;
  ExtraPeriods out;
  const double first_sample_s = next_stroboscopic_instant(setup.c, state.t_s, o.stroboscope_phase_rad);
  SimulateOptions more = setup.stroboscope_only(first_sample_s);
  more.on_stroboscope = [&](const MachineState& s) {
    out.points.push_back(setup.sample(s));
    return true;
  };
  out.run = simulate_from(setup.c, state, state.t_s + o.chaos_test_periods * setup.period_s, more);
  return out;
}

}  // namespace

RegimeClassification classify_regime(const RegimeSetup& setup, SettledTransient& transient) {
  const RegimeOptions& o = setup.options;
  std::vector<StroboscopicPoint>& points = transient.points;
  MachineState state = transient.run.final_state;
  std::optional<PeriodFound> found;
  if (transient.repeat_lag)
    found = PeriodFound{smallest_passing_divisor(setup, points, *transient.repeat_lag, strict_divisor_tolerance(o)),
                        true, false};
  int late_periods = 0;
  std::size_t zero_one_from = points.size();
  if (!found && o.chaos_test_periods > 0) {
    // A very slowly converging periodic regime may have settled during the extra periods:
    // the repeat test on their end comes first, the 0-1 test only if it still fails.
    ExtraPeriods extra = run_extra_periods(setup, state);
    if (extra.run.status == RunStatus::Diverged) {
      RegimeClassification out;
      out.regime = RegimeClass::Diverged;
      out.method = "state bound";
      out.detail = setup.mass_note + extra.run.status_message;
      out.ended = true;
      return out;
    }
    state = extra.run.final_state;
    found = repeat_at_end(setup, extra.points, true);
    if (found) late_periods = static_cast<int>(extra.points.size());
    points.insert(points.end(), extra.points.begin(), extra.points.end());
  } else if (!found) {
    // No extra periods: the loose repeat on the transient's end, then the 0-1 test on its
    // second half (the first half is the most transient).
    found = repeat_at_end(setup, points, false);
    zero_one_from = points.size() / 2;
  }
  RegimeClassification out =
      found ? periodic_classification(setup, points, *found) : zero_one_classification(setup, points, zero_one_from);
  out.late_periods = late_periods;
  out.steady_start = state;
  return out;
}

}  // namespace vibroimpact
