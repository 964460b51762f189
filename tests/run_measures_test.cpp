// SPDX-License-Identifier: MIT
// Steady-state measures of a run, amplitude spectra, accelerations and plausibility warnings.
#include <complex>
#include <numbers>

#include <gtest/gtest.h>

#include "support/test_helpers.hpp"
#include "vibroimpact/analysis/amplitude_spectrum.hpp"
#include "vibroimpact/analysis/plausibility.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/run_measures.hpp"
#include "vibroimpact/analysis/steady_window_collector.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/plot/run_measure_figures.hpp"

namespace vibroimpact {
namespace {

using testing::near_relative;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Reference: the discrete Fourier transform of a sinusoid with a whole number of periods in
// the record puts its amplitude on one bin exactly (Hann window, coherent gain removed).
TEST(AmplitudeSpectrum, SinusoidOnABinShowsItsAmplitude) {
  const double dt = 1.0 / 1000.0;
  std::vector<double> x(2000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    x[i] = 3.0 + 2.5 * std::sin(kTwoPi * 16.0 * t + 0.3) + 0.4 * std::cos(kTwoPi * 48.0 * t);
  }
  const AmplitudeSpectrum s = hann_amplitude_spectrum(x, dt);
  ASSERT_EQ(s.frequency_hz.size(), 1001u);
  EXPECT_DOUBLE_EQ(s.frequency_hz[32], 16.0);
  EXPECT_TRUE(near_relative(s.amplitude[32], 2.5, 1e-12));
  EXPECT_TRUE(near_relative(s.amplitude[96], 0.4, 1e-12));
  EXPECT_EQ(s.amplitude[0], 0.0);  // mean removed
  // Hann leaks into the two neighbouring bins only (half the amplitude each), nowhere else.
  EXPECT_TRUE(near_relative(s.amplitude[31], 1.25, 1e-12));
  EXPECT_LT(s.amplitude[60], 1e-12);
  EXPECT_TRUE(near_relative(s.amplitude_near(16.2, 0.3), 2.5, 1e-12));
}

TEST(AmplitudeSpectrum, TooShortIsEmpty) {
  EXPECT_TRUE(hann_amplitude_spectrum({1.0, 2.0}, 0.01).frequency_hz.empty());
  EXPECT_TRUE(hann_amplitude_spectrum({1.0, 2.0, 3.0, 4.0}, 0.0).frequency_hz.empty());
}

// The paper's machine with a drive small enough that the load never lifts off: a linear
// two-mass system (frame on C1, H; load on the Kelvin-Voigt contact k, c).
Case always_in_contact_case() {
  Case c;
  c.name = "linear, load always in contact";
  c.excitation.force_amplitude_n = 20e3;  // contact force stays within m2 g +- 20 kN
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  c.duration_s = 30.0;
  return c;
}

// Reference: the closed-form harmonic response of the linear two-mass system,
// X = Z(omega)^-1 [A, 0] with Z = K - omega^2 M + i omega C; frame acceleration amplitude
// omega^2 |X1|, force to the foundation |C1 + i omega H| |X1|.
TEST(SteadyStateMeasures, LinearResponseMatchesClosedForm) {
  const Case c = always_in_contact_case();
  SimulateOptions options;
  options.output.sample_rate_hz = 1600.0;  // 100 samples per period
  options.stroboscope_period_s = c.excitation.period_s();
  const SimulationResult r = simulate(c, options);
  ASSERT_EQ(r.status, RunStatus::Finished);
  ASSERT_TRUE(r.impacts.empty());  // pressing the whole run: no contact episode begins

  const auto& law = std::get<KelvinVoigtContact>(c.contact);
  const double w = kTwoPi * c.excitation.frequency_hz;
  const std::complex<double> i(0.0, 1.0);
  const double m1 = c.frame_mass_kg, m2 = 5000.0, c1 = c.support.base_stiffness_n_per_m, h = c.support.damping_n_s_per_m;
  const std::complex<double> kc = law.stiffness_n_per_m + i * w * law.damping_n_s_per_m;
  const std::complex<double> z11 = c1 + i * w * h + kc - w * w * m1, z12 = -kc, z22 = kc - w * w * m2;
  const std::complex<double> x1 = c.excitation.force_amplitude_n * z22 / (z11 * z22 - z12 * z12);
  const double frame_acceleration = w * w * std::abs(x1);
  const double foundation_force = std::abs(c1 + i * w * h) * std::abs(x1);

  const SteadyStateMeasures m = steady_state_measures(c, r);
  ASSERT_TRUE(m.available);
  EXPECT_EQ(m.window_periods, 96);
  EXPECT_EQ(m.regime, "no impacts");
  // Sampled peaks: 100 samples per period, a quarter-sample phase walk: within 1e-3.
  EXPECT_TRUE(near_relative(m.frame_acceleration_amplitude_mps2, frame_acceleration, 1e-3));
  EXPECT_TRUE(near_relative(m.frame_amplitude_m, std::abs(x1), 1e-3));
  EXPECT_TRUE(near_relative(m.foundation_force_amplitude_n, foundation_force, 1e-3));
  // The spectral line at the drive frequency falls on a bin: exact up to the integrator.
  ASSERT_GE(m.frame_acceleration_lines.size(), 2u);
  double line_1f = 0.0, line_f3 = 1.0;
  for (const SpectralLine& l : m.frame_acceleration_lines) {
    if (l.order == 1) line_1f = l.amplitude;
    if (l.order == -3) line_f3 = l.amplitude;
  }
  EXPECT_TRUE(near_relative(line_1f, frame_acceleration, 1e-5));
  EXPECT_LT(line_f3, 1e-6 * frame_acceleration);  // a linear system has no subharmonic
  ASSERT_TRUE(m.transmissibility.has_value());
  EXPECT_TRUE(near_relative(*m.transmissibility, foundation_force / c.excitation.force_amplitude_n, 1e-5));
}

// Reference: the acceleration a1 = dv1/dt, checked against a central difference of the recorded
// velocity (second order in the sample interval).
TEST(SteadyStateMeasures, AccelerationIsTheDerivativeOfTheVelocity) {
  Case c;
  c.duration_s = 2.0;
  SimulateOptions options;
  options.output.sample_rate_hz = 20000.0;
  const SimulationResult r = simulate(c, options);
  const AccelerationSeries a = accelerations_of(c, r.series);
  ASSERT_EQ(a.frame_mps2.size(), r.series.size());
  const double dt = 1.0 / options.output.sample_rate_hz;
  int compared = 0;
  for (std::size_t j = 1; j + 1 < r.series.size(); j += 97) {
    // Skip samples next to a contact switch, where the acceleration jumps.
    if ((r.series.contact_force_n[j - 1] > 0.0) != (r.series.contact_force_n[j + 1] > 0.0)) continue;
    const double fd1 = (r.series.v1_mps[j + 1] - r.series.v1_mps[j - 1]) / (2 * dt);
    const double fd2 = (r.series.v2_mps[j + 1] - r.series.v2_mps[j - 1]) / (2 * dt);
    EXPECT_NEAR(a.frame_mps2[j], fd1, 2e-3 * 30.0) << "t = " << r.series.t_s[j];
    EXPECT_NEAR(a.load_mps2[j], fd2, 2e-3 * 30.0) << "t = " << r.series.t_s[j];
    ++compared;
  }
  EXPECT_GT(compared, 300);
}

// Reference: the whole-run maximum includes the start-up transient; the steady value is the
// largest peak among the impacts of the last window, read here straight from the records.
TEST(SteadyStateMeasures, SteadyForceIsTheLastWindowsNotTheStartUp) {
  const Case c = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_constant_mass.toml").machine;
  SimulateOptions options;
  options.stroboscope_period_s = c.excitation.period_s();
  const SimulationResult r = simulate(c, options);
  const SteadyStateMeasures m = steady_state_measures(c, r);
  ASSERT_TRUE(m.available);
  double expected = 0.0;
  int count = 0;
  for (const ImpactRecord& impact : r.impacts)
    if (impact.onset_s >= c.duration_s - 32 * c.excitation.period_s()) {
      expected = std::max(expected, impact.peak_force_n);
      ++count;
    }
  EXPECT_EQ(m.impacts_in_window, count);
  EXPECT_DOUBLE_EQ(m.max_contact_force_n, expected);
  EXPECT_LT(m.max_contact_force_n, 0.8 * r.max_contact_force_n);  // 117.6 kN against 167.5 kN
  EXPECT_EQ(m.multiplicity, 1);
  EXPECT_DOUBLE_EQ(m.impacts_per_period, 1.0);
}

// Reference: the regime analysis (stroboscopic map from the same start, its own repeat test)
// finds k = 3 for the dual-spring example; the run's own stroboscope must agree.
TEST(SteadyStateMeasures, MultiplicityAgreesWithTheRegimeAnalysis) {
  const Case c = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml").machine;
  SimulateOptions options;
  options.stroboscope_period_s = c.excitation.period_s();
  options.output.timeseries = false;
  const SteadyStateMeasures m = steady_state_measures(c, simulate(c, options));
  const RegimeReport regime = analyse_regime(c, initial_state(c));
  ASSERT_EQ(regime.regime, RegimeClass::Periodic);
  ASSERT_TRUE(m.multiplicity.has_value());
  EXPECT_EQ(*m.multiplicity, regime.multiplicity);
  // The 20 s run's last window is still settling (0.3 % above the converged orbit's Fmax).
  EXPECT_TRUE(near_relative(m.max_contact_force_n, regime.max_impact_force_n, 1e-2));
}

TEST(SteadyStateMeasures, ShorterThanOnePeriodIsNotAvailable) {
  Case c;
  c.duration_s = 0.03;
  const SteadyStateMeasures m = steady_state_measures(c, simulate(c));
  EXPECT_FALSE(m.available);
  EXPECT_NE(m.note.find("shorter than one excitation period"), std::string::npos);
}

TEST(RunMeasureFigures, ZoomHoldsWholeCyclesOfK) {
  EXPECT_EQ(plot::zoom_periods_for(1), 5);
  EXPECT_EQ(plot::zoom_periods_for(3), 6);
  EXPECT_EQ(plot::zoom_periods_for(4), 8);
  EXPECT_EQ(plot::zoom_periods_for(std::nullopt), 5);
}

bool has_warning(const std::vector<PlausibilityWarning>& ws, const std::string& key, const std::string& text) {
  for (const auto& w : ws)
    if (w.key == key && w.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(Plausibility, PaperMachineHasNoWarning) {
  const Case c = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml").machine;
  EXPECT_TRUE(machine_plausibility(c).empty());
  Case short_run = c;
  short_run.duration_s = 2.0;
  EXPECT_TRUE(run_plausibility(short_run, simulate(short_run)).empty());
}

TEST(Plausibility, OffsetInMetresByMistakeIsNamed) {
  Case c = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml").machine;
  c.support.extra_stages[0].offset_m = 33.0;  // `offset = 33` meant 33 mm
  EXPECT_TRUE(has_warning(machine_plausibility(c), "support.offset", "write \"33 mm\""));
  c.duration_s = 1.0;
  EXPECT_TRUE(has_warning(run_plausibility(c, simulate(c)), "support.offset", "never engages"));
}

TEST(Plausibility, AbsurdMassesAndStiffnessesAreNamed) {
  Case c;
  c.load_mass = ConstantMass{5e22};
  EXPECT_TRUE(has_warning(machine_plausibility(c), "load.initial_mass", "times the frame mass"));
  Case soft;
  soft.contact = KelvinVoigtContact{2e-8, 0.0};
  EXPECT_TRUE(has_warning(machine_plausibility(soft), "contact.stiffness", "sinks into the grid"));
  Case stiff_support;
  stiff_support.support.base_stiffness_n_per_m = 5.28e16;
  EXPECT_TRUE(has_warning(machine_plausibility(stiff_support), "support.stiffness", "natural frequency"));
}

// Reference: the same run kept whole in memory (the measures' own input). The streamed
// collector must hand the measures exactly the window's rows and the whole run's extremes:
// a window started too late, or a missed row, changes a peak or a spectrum bin.
TEST(SteadyWindowCollector, StreamedRunMeasuresAsTheFullSeries) {
  Case c = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml").machine;
  c.support.extra_stages[0].offset_m = 0.5;  // never engages: a run plausibility warning
  SimulateOptions options;
  options.stroboscope_period_s = c.excitation.period_s();
  const SimulationResult whole = simulate(c, options);
  SteadyWindowCollector collector(c, c.duration_s, options.output.sample_rate_hz);
  options.on_timeseries_row = [&collector](const TimeSeriesRow& row) { collector.add(row); };
  const SimulationResult streamed = simulate(c, options);
  ASSERT_EQ(streamed.series.size(), 0u);
  ASSERT_EQ(collector.stride(), 1u);
  const std::vector<PlausibilityWarning> expected_warnings = run_plausibility(c, whole);
  const std::vector<PlausibilityWarning> warnings = run_plausibility(c, collector.extremes());
  ASSERT_EQ(warnings.size(), expected_warnings.size());
  ASSERT_FALSE(warnings.empty());
  for (std::size_t i = 0; i < warnings.size(); ++i) EXPECT_EQ(to_string(warnings[i]), to_string(expected_warnings[i]));
  const TimeSeries window = collector.finish();
  EXPECT_LT(window.size(), whole.series.size() / 3);  // a window, not the run
  const SteadyStateMeasures a = steady_state_measures(c, whole);
  const SteadyStateMeasures b = steady_state_measures(c, streamed, window);
  ASSERT_TRUE(a.available && b.available);
  EXPECT_EQ(a.multiplicity, b.multiplicity);
  EXPECT_EQ(a.max_support_force_n, b.max_support_force_n);
  EXPECT_EQ(a.frame_amplitude_m, b.frame_amplitude_m);
  EXPECT_EQ(a.load_amplitude_m, b.load_amplitude_m);
  EXPECT_EQ(a.frame_acceleration_peak_mps2, b.frame_acceleration_peak_mps2);
  EXPECT_EQ(a.load_acceleration_peak_mps2, b.load_acceleration_peak_mps2);
  EXPECT_EQ(a.foundation_force_amplitude_n, b.foundation_force_amplitude_n);
  EXPECT_EQ(a.frame_acceleration_spectrum.amplitude, b.frame_acceleration_spectrum.amplitude);
  EXPECT_EQ(a.foundation_force_spectrum.amplitude, b.foundation_force_spectrum.amplitude);
}

// Reference: the arithmetic of a row grid. A 640 s run at 2 kHz has a 128 s window of 256 000
// rows: stride ceil(258 002 / 32768) = 8 (the window planned one period longer), rows 8 / 2 kHz
// apart up to the last, never more than the cap, whatever the run's length.
TEST(SteadyWindowCollector, LongWindowIsStrideDecimatedToTheCap) {
  Case c;  // the paper's machine, 16 Hz
  c.duration_s = 640.0;
  const double rate_hz = 2000.0;
  SteadyWindowCollector collector(c, c.duration_s, rate_hz);
  EXPECT_EQ(collector.stride(), 8u);
  const long rows = static_cast<long>(c.duration_s * rate_hz);
  for (long i = 0; i <= rows; ++i) {
    TimeSeriesRow row;
    row.t_s = static_cast<double>(i) / rate_hz;
    row.w1_m = std::sin(row.t_s);
    row.w2_m = row.w1_m + (i == 1000 ? 0.25 : 0.0);
    collector.add(row);
  }
  EXPECT_DOUBLE_EQ(collector.extremes().max_penetration_m, 0.25);
  EXPECT_EQ(collector.extremes().rows, static_cast<std::size_t>(rows + 1));
  const TimeSeries kept = collector.finish();
  ASSERT_LE(kept.size(), SteadyWindowCollector::kMaxRows);
  EXPECT_LE(kept.t_s.front(), 512.0);
  EXPECT_GE(kept.t_s.back(), 640.0 - 8 / rate_hz);
  for (std::size_t i = 1; i < kept.size(); ++i) ASSERT_NEAR(kept.t_s[i] - kept.t_s[i - 1], 8 / rate_hz, 1e-9);
}

}  // namespace
}  // namespace vibroimpact
