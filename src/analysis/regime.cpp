// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/regime.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <variant>

#include <fmt/format.h>

#include "regime_classification.hpp"
#include "vibroimpact/analysis/known_tracks.hpp"
#include "vibroimpact/analysis/lyapunov.hpp"
#include "regime_setup.hpp"
#include "steady_window.hpp"
#include "transient_settling.hpp"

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

double next_stroboscopic_instant(const Case& c, double t, double phase_rad) {
  const double period = c.excitation.period_s();
  const double offset = phase_rad / (2.0 * std::numbers::pi) * period;
  const double from = std::max(t, c.excitation.ramp_end_s());
  const double n = std::ceil((from - offset) / period - 1e-9);
  return offset + n * period;
}

namespace {

/// The report of a transient that did not finish: Diverged past the state bound, else Failed.
RegimeReport unfinished_transient(const RegimeSetup& setup, const SettledTransient& t, RegimeReport report) {
  const SimulationResult& run = t.run;
  const bool diverged = run.status == RunStatus::Diverged;
  report.regime = diverged ? RegimeClass::Diverged : RegimeClass::Failed;
  report.method = diverged ? "state bound" : "solver";
  report.detail = setup.mass_note +
                  (diverged ? run.status_message : std::string(to_string(run.status)) + ": " + run.status_message);
  report.end_state = run.final_state;
  return report;
}

/// The report of a start captured by known[index]: a copy of that attractor's (its
/// extrapolation count included), with this start's transient length and end state.
RegimeReport captured_report(const RegimeSetup& setup, const SettledTransient& t,
                             const std::vector<RegimeReport>& known, int index) {
  const int periods = static_cast<int>(t.points.size());
  RegimeReport report = known[static_cast<std::size_t>(index)];
  report.captured_by = index;
  report.transient_periods = periods;
  report.settled = t.captured_by_cloud ? report.settled : true;  // an irregular set never "settles"
  report.end_state = t.run.final_state;
  const std::string how =
      t.captured_by_cloud
          ? fmt::format(" periods: window by window of {} samples, for half the transient budget, its samples "
                        "overlap that quasi-periodic or chaotic attractor's window, of the same 0-1 class",
                        report.stroboscope.size())
      : t.captured_by_track ? std::string(" periods: followed a known transient to that attractor")
                            : " periods: followed a known attractor's orbit for k + 2 periods within " +
                                  std::to_string(setup.options.capture_tolerance);
  report.detail = setup.mass_note + "captured after " + std::to_string(periods) + how;
  report.method = "capture by a known attractor";
  return report;
}

/// The largest Lyapunov exponent of an irregular regime at a constant (or frozen) mass,
/// along the motion from the end of the steady window.
void add_lyapunov_exponent(const RegimeSetup& setup, RegimeReport& report) {
  const bool irregular = report.regime == RegimeClass::Chaotic || report.regime == RegimeClass::QuasiPeriodic;
  if (!irregular || setup.options.lyapunov_periods <= 0 || !std::holds_alternative<ConstantMass>(setup.c.load_mass))
    return;
  LyapunovOptions o;
  o.solver = setup.options.solver;
  o.transient_periods = 0;
  o.periods = setup.options.lyapunov_periods;
  o.cancel = setup.options.cancel;
  const LyapunovSpectrum s = lyapunov_exponents(setup.c, report.end_state, o);
  if (s.status != RunStatus::Finished || s.exponents_per_s.empty()) return;
  report.largest_lyapunov_per_s = s.largest_per_s;
  report.detail += fmt::format("; largest Lyapunov exponent {:.4g} 1/s ({} periods)", s.largest_per_s, s.periods);
}

/// True once the caller's cancel flag (RegimeOptions::cancel) is set: a run of the analysis
/// may have been cut short.
bool cancelled(const RegimeOptions& o) { return o.cancel && o.cancel->load(); }

/// The report of an analysis cut short by the caller's cancel flag: Failed, not a regime.
RegimeReport cancelled_report(const char* phase, RegimeReport report) {
  report.regime = RegimeClass::Failed;
  report.multiplicity = 0;
  report.method = "cancelled";
  report.detail = std::string("cancelled during the ") + phase;
  return report;
}

}  // namespace

RegimeReport analyse_regime(const Case& case_in, const MachineState& start_in, const RegimeOptions& o,
                            const std::vector<RegimeReport>& known) {
  return analyse_regime(case_in, start_in, o, known, RegimeCaptureExtras{});
}

RegimeReport analyse_regime(const Case& case_in, const MachineState& start_in, const RegimeOptions& o,
                            const std::vector<RegimeReport>& known, const RegimeCaptureExtras& extras) {
  o.validate();  // a few comparisons against a run of hundreds of periods
  const RegimeSetup setup = prepare_regime(case_in, start_in, o);
  RegimeReport report;
  report.excitation_frequency_hz = case_in.excitation.frequency_hz;
  report.mass_drifts = setup.test == PeriodTest::DriftCompensated;

  // 1. Transient: run until the stroboscopic sequence repeats (or a known attractor captures it).
  SettledTransient transient = settle_transient(setup, known, extras.tracks);
  if (extras.transient) *extras.transient = transient.points;
  report.extrapolations = transient.extrapolations;
  report.transient_periods = static_cast<int>(transient.points.size());
  if (cancelled(o)) return cancelled_report("transient", report);
  if (!ended_as_asked(transient.run.status)) return unfinished_transient(setup, transient, report);
  if (transient.captured_by) return captured_report(setup, transient, known, *transient.captured_by);

  // 2. Classify: periodic k, or (no repeat) quasi-periodic or chaotic.
  const RegimeClassification found = classify_regime(setup, transient);
  report.regime = found.regime;
  report.multiplicity = found.multiplicity;
  report.settled = found.settled;
  report.method = found.method;
  report.detail = found.detail;
  report.period_residual = found.period_residual;
  report.zero_one_k = found.zero_one_k;
  report.zero_one_samples = found.zero_one_samples;
  report.transient_periods += found.late_periods;
  if (cancelled(o)) return cancelled_report("classification", report);
  if (found.ended) return report;

  // 3. Steady window: record impacts, forces, amplitudes and the portrait over k periods.
  record_steady_window(setup, found.steady_start, report);
  add_lyapunov_exponent(setup, report);
  if (cancelled(o)) return cancelled_report("steady window", report);
  return report;
}

}  // namespace vibroimpact
