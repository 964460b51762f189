// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/run_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "vibroimpact/analysis/period_detection.hpp"

namespace vibroimpact {
namespace {

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double half_span() const { return hi >= lo ? 0.5 * (hi - lo) : 0.0; }
  double largest_magnitude() const { return hi >= lo ? std::max(std::abs(lo), std::abs(hi)) : 0.0; }
};

// The drive's force amplitude at its working frequency (0 for prescribed motion).
double excitation_force_amplitude(const Excitation& e) {
  switch (e.kind) {
    case ExcitationKind::UnbalancedForce: return e.force_amplitude_n;
    case ExcitationKind::UnbalancedMass: {
      const double w = 2.0 * std::numbers::pi * e.frequency_hz;
      return e.unbalance_kg_m * w * w;
    }
    case ExcitationKind::PrescribedMotion: return 0.0;
  }
  return 0.0;
}

std::vector<SpectralLine> spectral_lines(const AmplitudeSpectrum& s, double f_hz, const RunMeasureOptions& o) {
  std::vector<SpectralLine> lines;
  if (s.frequency_hz.size() < 2) return lines;
  // Half a bin either side: the line itself, whether or not it falls exactly on a bin.
  const double half_bin = 0.5 * s.frequency_hz[1];
  for (int k = o.max_subharmonic; k >= 2; --k)
    lines.push_back({-k, f_hz / k, s.amplitude_near(f_hz / k, half_bin)});
  for (int n = 1; n <= o.harmonics; ++n) lines.push_back({n, n * f_hz, s.amplitude_near(n * f_hz, half_bin)});
  return lines;
}

// Indices [begin, end) of the samples with t in [t0, t1].
std::pair<std::size_t, std::size_t> sample_range(const std::vector<double>& t, double t0, double t1) {
  const auto b = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0 - 1e-12) - t.begin());
  const auto e = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t1 + 1e-12) - t.begin());
  return {b, std::max(b, e)};
}

void measure_impacts(const SimulationResult& r, SteadyStateMeasures& m) {
  double velocity_sum = 0.0, energy = 0.0;
  for (const ImpactRecord& impact : r.impacts) {
    if (impact.onset_s < m.window_start_s || impact.onset_s >= m.window_end_s) continue;
    ++m.impacts_in_window;
    if (std::isfinite(impact.peak_force_n)) m.max_contact_force_n = std::max(m.max_contact_force_n, impact.peak_force_n);
    velocity_sum += std::abs(impact.impact_velocity_mps);
    energy += impact.dissipated_energy_j;
  }
  m.impacts_per_period = static_cast<double>(m.impacts_in_window) / m.window_periods;
  m.impact_energy_per_period_j = energy / m.window_periods;
  if (m.impacts_in_window > 0) m.mean_impact_velocity_mps = velocity_sum / m.impacts_in_window;
}

void measure_samples(const Case& c, const TimeSeries& s, SteadyStateMeasures& m, const RunMeasureOptions& o) {
  const auto [b, e] = sample_range(s.t_s, m.window_start_s, m.window_end_s);
  const AccelerationSeries a = accelerations_of(c, s);
  Range w1, w2, a1, a2, support;
  // The spectra take a whole number of periods: [window_start, window_end).
  std::vector<double> a1_record, support_record;
  for (std::size_t i = b; i < e; ++i) {
    w1.add(s.w1_m[i]);
    w2.add(s.w2_m[i]);
    a1.add(a.frame_mps2[i]);
    a2.add(a.load_mps2[i]);
    support.add(s.support_force_n[i]);
    if (s.t_s[i] < m.window_end_s - 1e-12) {
      a1_record.push_back(a.frame_mps2[i]);
      support_record.push_back(s.support_force_n[i]);
    }
  }
  m.frame_amplitude_m = w1.half_span();
  m.load_amplitude_m = w2.half_span();
  m.frame_acceleration_amplitude_mps2 = a1.half_span();
  m.frame_acceleration_peak_mps2 = a1.largest_magnitude();
  m.load_acceleration_peak_mps2 = a2.largest_magnitude();
  m.foundation_force_amplitude_n = support.half_span();
  m.max_support_force_n = support.largest_magnitude();
  const double dt = (m.window_end_s - m.window_start_s) / static_cast<double>(std::max<std::size_t>(1, a1_record.size()));
  m.frame_acceleration_spectrum = hann_amplitude_spectrum(a1_record, dt);
  m.foundation_force_spectrum = hann_amplitude_spectrum(support_record, dt);
  const double f = c.excitation.frequency_hz;
  m.frame_acceleration_lines = spectral_lines(m.frame_acceleration_spectrum, f, o);
  m.foundation_force_lines = spectral_lines(m.foundation_force_spectrum, f, o);
  m.excitation_force_amplitude_n = excitation_force_amplitude(c.excitation);
  if (m.excitation_force_amplitude_n > 0.0 && !m.foundation_force_lines.empty()) {
    for (const SpectralLine& line : m.foundation_force_lines)
      if (line.order == 1) m.transmissibility = line.amplitude / m.excitation_force_amplitude_n;
  }
}

void detect_run_multiplicity(const Case& c, const SimulationResult& r, SteadyStateMeasures& m,
                             const RunMeasureOptions& o) {
  std::vector<StroboscopicPoint> points;
  for (const MachineState& s : r.stroboscope)
    if (s.t_s >= m.window_start_s - 1e-9 && s.t_s <= m.window_end_s + 1e-9) points.push_back(stroboscopic_point(s));
  const bool constant = std::holds_alternative<ConstantMass>(c.load_mass);
  const PeriodTest test = constant ? PeriodTest::Repeat : PeriodTest::DriftCompensated;
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  if (!points.empty()) {
    const std::vector<double> residuals =
        period_residuals(points, o.max_multiplicity, 0, test, scale_of(points, omega));
    m.multiplicity = smallest_lag_within(residuals, o.period_tolerance);
  }
  // The test at lag 1 needs default_settle_window(1) + 1 samples (+ 2 drift-compensated).
  const std::size_t needed = default_settle_window(1) + (test == PeriodTest::Repeat ? 1 : 2);
  if (m.impacts_in_window == 0) m.regime = "no impacts";
  else if (m.multiplicity) m.regime = fmt::format("periodic, k = {}", *m.multiplicity);
  else if (points.size() < needed)
    m.regime = fmt::format("not determined (the window holds {} periods, the test needs {})", points.size(), needed);
  else m.regime = fmt::format("not periodic within k <= {}", o.max_multiplicity);
}

}  // namespace

AccelerationSeries accelerations_of(const Case& c, const TimeSeries& s) {
  AccelerationSeries a;
  const std::size_t n = s.size();
  if (s.contact_force_n.size() != n || s.support_force_n.size() != n || s.m2_kg.size() != n) return a;
  a.t_s = s.t_s;
  a.frame_mps2.resize(n);
  a.load_mps2.resize(n);
  const bool kinematic = c.excitation.kind == ExcitationKind::PrescribedMotion;
  const double g = c.gravity_mps2;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = s.t_s[i], force = s.contact_force_n[i];
    a.frame_mps2[i] = kinematic ? c.excitation.prescribed_acceleration(t)
                                : g + (force - s.support_force_n[i] + c.excitation.frame_force(t)) / c.frame_mass_kg;
    a.load_mps2[i] = g - force / s.m2_kg[i];
  }
  return a;
}

SteadyStateMeasures steady_state_measures(const Case& c, const SimulationResult& r, const RunMeasureOptions& o) {
  return steady_state_measures(c, r, r.series, o);
}

SteadyStateMeasures steady_state_measures(const Case& c, const SimulationResult& r, const TimeSeries& series,
                                          const RunMeasureOptions& o) {
  SteadyStateMeasures m;
  const double f = c.excitation.frequency_hz;
  const double end = r.final_state.t_s;
  if (!(f > 0.0) || !(end > 0.0)) {
    m.note = "no working frequency or no time simulated";
    return m;
  }
  const double period = 1.0 / f;
  const double ramp_end = c.excitation.ramp_end_s();
  const double tail = std::min(o.steady_fraction * end, end - ramp_end);
  m.window_periods = static_cast<int>(std::floor(tail / period + 1e-9));
  if (m.window_periods < 1) {
    m.note = "the run is shorter than one excitation period after any frequency ramp";
    return m;
  }
  m.window_end_s = end;
  m.window_start_s = end - m.window_periods * period;
  m.available = true;
  m.note = fmt::format("last {} excitation periods ({:.4g} s to {:.4g} s)", m.window_periods, m.window_start_s,
                       m.window_end_s);
  measure_impacts(r, m);
  // A run that ended early (Ctrl-C, a budget) before the planned run's steady window has no
  // samples of the window of what it ran (the CLI keeps only the planned window's rows): its
  // amplitudes are unknown, not 0.
  const bool samples_cover = series.size() > 0 && series.t_s.front() <= m.window_start_s + period;
  if (!samples_cover && !ended_as_asked(r.status)) {
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    m.frame_amplitude_m = m.load_amplitude_m = m.max_support_force_n = kUnknown;
    m.frame_acceleration_amplitude_mps2 = m.frame_acceleration_peak_mps2 = m.load_acceleration_peak_mps2 = kUnknown;
    m.foundation_force_amplitude_n = kUnknown;
    m.note += "; the run ended early, before the planned steady window: no samples of this window (amplitudes, "
              "accelerations and sampled forces unknown)";
  } else if (series.size() > 0) {
    measure_samples(c, series, m, o);
  }
  detect_run_multiplicity(c, r, m, o);
  return m;
}

double linear_transmissibility(double frequency_hz, double mass_kg, double stiffness_n_per_m,
                               double damping_n_s_per_m) {
  const double natural_hz = std::sqrt(stiffness_n_per_m / mass_kg) / (2.0 * std::numbers::pi);
  const double zeta = damping_n_s_per_m / (2.0 * std::sqrt(stiffness_n_per_m * mass_kg));
  const double r = frequency_hz / natural_hz;
  const double two_zeta_r = 2.0 * zeta * r;
  return std::sqrt(1.0 + two_zeta_r * two_zeta_r) / std::sqrt((1.0 - r * r) * (1.0 - r * r) + two_zeta_r * two_zeta_r);
}

}  // namespace vibroimpact
