// SPDX-License-Identifier: MIT
// Identification from synthetic measurements with known truth and seeded noise.
//
// Reference for every fit: the truth the data were simulated with. The data come from
// sample_simulation(SamplingMethod::Restart) at a tighter tolerance (rtol 1e-12) than the fit
// uses, and the fit samples the model by the other method (DenseOutput), so the data are not
// the fit's own numbers. Noise: white Gaussian from std::mt19937 with fixed seeds through a
// Box-Muller transform (std::normal_distribution is implementation-defined; this is not).
// Statistical reference: for a correct model and white noise the least-squares estimate is
// unbiased to first order with the covariance s^2 (J^T J)^-1, so the truth lies within 3
// standard errors (99.7 %), and the standard errors scale linearly with the noise level.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

#include <nlohmann/json.hpp>
#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"

#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/identification/identify.hpp"
#include "vibroimpact/identification/measurement_csv.hpp"
#include "vibroimpact/identification/model_sampling.hpp"
#include "vibroimpact/identification/signal_estimates.hpp"
#include "vibroimpact/output/identification_report.hpp"

namespace vibroimpact {
namespace {

using testing::CliRun;
using testing::quoted;
using testing::read_text_file;
using testing::run_cli;
using testing::TempDir;

constexpr double kAlpha10 = 2e7;     // N/m, the paper machine's contact stiffness
constexpr double kAlpha01 = 127680;  // N s/m
constexpr double kAlpha20 = 1e9;     // N/m^2: ~25 % of the elastic force at 5 mm penetration

/// The paper machine (m1 = 15960 kg, m2 = 5000 kg, C = 5280 kN/m, H = 127680 N s/m,
/// A = 293 kN, nu = 16 Hz) with the Taylor law, starting from static equilibrium.
Case paper_taylor_case(double duration_s) {
  Case c;
  c.name = "paper machine, Taylor law";
  TaylorSeriesContact law;
  law.alpha[1][0] = kAlpha10;
  law.alpha[0][1] = kAlpha01;
  law.alpha[2][0] = kAlpha20;
  c.contact = law;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  c.duration_s = duration_s;
  return c;
}

/// Standard normal deviates from std::mt19937 (Box-Muller on its fixed 32-bit sequence).
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint32_t seed) : gen_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(gen_()) + 1.0) / 4294967297.0;
    const double u2 = static_cast<double>(gen_()) / 4294967296.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937 gen_;
};

std::vector<double> uniform_times(double t0, double t1, double rate_hz) {
  std::vector<double> t;
  const long first = std::lround(t0 * rate_hz), last = std::lround(t1 * rate_hz);
  for (long k = first; k <= last; ++k) t.push_back(static_cast<double>(k) / rate_hz);
  return t;
}

/// Synthetic measurement of `truth` at `times`: the channels with a noise std > 0 are kept,
/// each with its white noise added.
MeasuredData synthetic_measurement(const Case& truth, const std::vector<double>& times,
                                   const std::array<double, kMeasuredChannelCount>& noise_std, std::uint32_t seed) {
  SolverOptions tight;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance_m = 1e-14;
  const SampledSimulation s = sample_simulation(truth, times, {SamplingMethod::Restart, 8.0, tight});
  EXPECT_EQ(s.status, RunStatus::Finished) << s.status_message;
  MeasuredData d;
  d.source = "synthetic";
  d.t_s = times;
  d.record_start_s = 0.0;  // the simulated record starts at t = 0, whatever the first sample
  GaussianNoise noise(seed);
  for (MeasuredChannel ch : kMeasuredChannels) {
    const double sd = noise_std[channel_index(ch)];
    if (sd <= 0.0) continue;
    d[ch] = s.motion[ch];
    for (double& v : d[ch]) v += sd * noise();
  }
  return d;
}

const ParameterEstimate& estimate(const IdentificationResult& r, const std::string& key) {
  for (const auto& p : r.parameters)
    if (p.key == key) return p;
  ADD_FAILURE() << "no estimate for " << key;
  static ParameterEstimate none;
  return none;
}

bool has_warning(const IdentificationResult& r, IdentifiabilityIssue issue, const std::string& key) {
  for (const auto& w : r.warnings)
    if (w.issue == issue && std::find(w.keys.begin(), w.keys.end(), key) != w.keys.end()) return true;
  return false;
}

std::string describe(const IdentificationResult& r) {
  std::string s = std::string(to_string(r.status)) + ": " + r.message + "\n";
  for (const auto& p : r.parameters)
    s += "  " + p.key + " = " + std::to_string(p.value) + " +- " + std::to_string(p.standard_error) + "\n";
  for (const auto& w : r.warnings) s += "  warning: " + w.message + "\n";
  return s;
}

/// |fitted - truth| <= k standard errors.
::testing::AssertionResult within_standard_errors(const ParameterEstimate& e, double truth, double k) {
  const double z = std::abs(e.value - truth) / e.standard_error;
  if (std::isfinite(z) && z <= k) return ::testing::AssertionSuccess() << z;
  return ::testing::AssertionFailure() << e.key << " = " << e.value << " +- " << e.standard_error << ", truth " << truth
                                       << ": " << z << " standard errors off (limit " << k << ")";
}

std::array<double, kMeasuredChannelCount> noise_levels(double w, double v, double m = 0.0) { return {w, w, v, v, m}; }

std::string fmt_row(double t, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", t, a, b);
  return buf;
}

// ------------------------------------------------------------------------------------------

TEST(Identification, RecoversTaylorCoefficientsWithinStandardErrors) {
  const Case truth = paper_taylor_case(1.5);
  const auto sd = noise_levels(10e-6, 1e-3);  // 10 um, 1 mm/s
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 1.5, 2000.0), sd, 20240501);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 1.5e7, 1e6, 1e9},
                  {"contact.alpha_01", 1.0e5, 1e3, 1e7},
                  {"contact.alpha_20", 5e8, -1e11, 1e11}};
  p.options.starts = 2;
  const IdentificationResult r = identify(p);
  ASSERT_EQ(r.status, IdentificationStatus::Converged) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_10"), kAlpha10, 3.0)) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_01"), kAlpha01, 3.0)) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_20"), kAlpha20, 3.0)) << describe(r);
  // Correct model and weights: the reduced chi-square is 1 and the residuals are the noise.
  EXPECT_NEAR(r.residual_variance, 1.0, 0.05);
  for (const auto& ch : r.channels) EXPECT_NEAR(ch.rms_residual / ch.noise_std, 1.0, 0.05);
  EXPECT_EQ(r.channels.size(), 4u);
  for (const auto& key : {"contact.alpha_10", "contact.alpha_01", "contact.alpha_20"})
    EXPECT_TRUE(r.identifiable(key)) << describe(r);
  // The fitted case carries the values.
  EXPECT_DOUBLE_EQ(get_case_value(r.fitted_case, "contact.alpha_10"), estimate(r, "contact.alpha_10").value);
  // About one impact per excitation period (16 Hz) in 1.5 s.
  EXPECT_GE(r.impacts_in_window, 20u);
  EXPECT_LE(r.impacts_in_window, 26u);
  EXPECT_GT(r.simulations, 0);
  EXPECT_EQ(r.correlation.rows(), 3);
  EXPECT_NEAR(r.correlation(0, 0), 1.0, 1e-12);
}

TEST(Identification, StandardErrorsShrinkAsTheNoiseFalls) {
  // Linear least-squares theory: the standard error is proportional to the noise level.
  const Case truth = paper_taylor_case(1.0);
  const auto times = uniform_times(0.0, 1.0, 2000.0);
  std::vector<double> se10, se01;
  for (double w_noise : {30e-6, 3e-6}) {
    const auto sd = noise_levels(w_noise, 0.0);  // displacements only
    IdentificationProblem p;
    p.base_case = truth;
    p.measured = synthetic_measurement(truth, times, sd, 7);
    p.noise_std = sd;
    p.parameters = {{"contact.alpha_10", 2.4e7, 1e6, 1e9}, {"contact.alpha_01", 1.5e5, 1e3, 1e7}};
    p.options.starts = 1;
    const IdentificationResult r = identify(p);
    ASSERT_EQ(r.status, IdentificationStatus::Converged) << describe(r);
    EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_10"), kAlpha10, 3.0)) << describe(r);
    EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_01"), kAlpha01, 3.0)) << describe(r);
    se10.push_back(estimate(r, "contact.alpha_10").standard_error);
    se01.push_back(estimate(r, "contact.alpha_01").standard_error);
  }
  EXPECT_NEAR(se10[0] / se10[1], 10.0, 1.0);
  EXPECT_NEAR(se01[0] / se01[1], 10.0, 1.0);
}

TEST(Identification, VelocitiesEstimatedBySavitzkyGolayWhenNotMeasured) {
  const Case truth = paper_taylor_case(1.0);
  const auto sd = noise_levels(5e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 1.0, 2000.0), sd, 99);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 2.4e7, 1e6, 1e9}, {"contact.alpha_01", 1.5e5, 1e3, 1e7}};
  p.options.starts = 1;
  p.options.velocity_estimate = VelocityEstimate::SavitzkyGolay;
  const IdentificationResult r = identify(p);
  ASSERT_EQ(r.status, IdentificationStatus::Converged) << describe(r);
  ASSERT_EQ(r.channels.size(), 4u);
  int estimated = 0;
  for (const auto& ch : r.channels) estimated += ch.estimated ? 1 : 0;
  EXPECT_EQ(estimated, 2);
  // The smoothed velocities are biased at the impacts' kinks, so only closeness is asked for.
  EXPECT_NEAR(estimate(r, "contact.alpha_10").value / kAlpha10, 1.0, 0.01) << describe(r);
  EXPECT_NEAR(estimate(r, "contact.alpha_01").value / kAlpha01, 1.0, 0.02) << describe(r);
}

TEST(Identification, NonUniformSamplesInALaterWindow) {
  // A logger with jittered sample times, and only [0.4, 1.2] s used: the model is interpolated
  // between its output grid (SamplingMethod::DenseOutput) and simulated from t = 0.
  const Case truth = paper_taylor_case(1.2);
  std::vector<double> times;
  GaussianNoise jitter(77);
  for (int k = 0; k <= 2400; ++k) times.push_back(k / 2000.0 + 1e-4 * std::abs(jitter()) * 0.5);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = restrict_to_window(synthetic_measurement(truth, times, sd, 4), 0.4, 1.2);
  ASSERT_EQ(aligned_uniform_rate(p.measured.t_s), 0.0);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 2.4e7, 1e6, 1e9}, {"contact.alpha_01", 1.5e5, 1e3, 1e7}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  ASSERT_EQ(r.status, IdentificationStatus::Converged) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_10"), kAlpha10, 3.0)) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_01"), kAlpha01, 3.0)) << describe(r);
  EXPECT_NEAR(r.residual_variance, 1.0, 0.1);
  EXPECT_DOUBLE_EQ(r.measured.t_s.front(), p.measured.t_s.front());
  // Impacts counted in the window only: about 0.8 s * 16 Hz.
  EXPECT_GE(r.impacts_in_window, 11u);
  EXPECT_LE(r.impacts_in_window, 15u);
}

TEST(Identification, RecoversKeFromAMeasuredMassCurve) {
  // Energy law dm2/dt = -Ke N (paper eqs. 6-7): the mass lost is Ke times the energy dissipated.
  constexpr double kKe = 2e-3;  // kg/J: ~20 kg of mould per second at ~10 kJ/s
  Case truth = paper_taylor_case(1.5);
  truth.load_mass = EnergyDissipationMassLaw{5000.0, 2500.0, kKe};
  const std::array<double, kMeasuredChannelCount> sd{10e-6, 0.0, 0.0, 0.0, 0.2};  // w1, m2 (0.2 kg)
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 1.5, 1000.0), sd, 31);
  p.noise_std = sd;
  const double lost = p.measured[MeasuredChannel::M2].front() - p.measured[MeasuredChannel::M2].back();
  ASSERT_GT(lost, 10.0);  // the mass curve says something
  p.parameters = {{"load.ke", 1e-3, 0.0, 1.0}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  ASSERT_EQ(r.status, IdentificationStatus::Converged) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "load.ke"), kKe, 3.0)) << describe(r);
  EXPECT_LT(estimate(r, "load.ke").standard_error / kKe, 0.01);
  EXPECT_TRUE(r.identifiable("load.ke"));
}

TEST(Identification, ParameterWithoutEffectIsReportedAsAFlatDirection) {
  // load.fragment_velocity only enters with reactive_term = meshchersky; here it is inert.
  const Case truth = paper_taylor_case(0.6);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.6, 2000.0), sd, 5);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 2.2e7, 1e6, 1e9}, {"load.fragment_velocity", 1.0, -10.0, 10.0}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  ASSERT_NE(r.status, IdentificationStatus::Failed) << describe(r);
  EXPECT_TRUE(has_warning(r, IdentifiabilityIssue::FlatDirection, "load.fragment_velocity")) << describe(r);
  EXPECT_FALSE(r.identifiable("load.fragment_velocity"));
  EXPECT_TRUE(std::isinf(estimate(r, "load.fragment_velocity").standard_error));
  // The other parameter is still determined, with a finite standard error.
  EXPECT_TRUE(r.identifiable("contact.alpha_10")) << describe(r);
  EXPECT_TRUE(within_standard_errors(estimate(r, "contact.alpha_10"), kAlpha10, 3.0)) << describe(r);
  EXPECT_LT(r.relative_singular_values.back(), 1e-7);
}

TEST(Identification, CubicTermIsNotIdentifiableWhenPenetrationsAreTiny) {
  // Penetrations of a few mm make delta^3 ~ 1e-8 m^3: a cubic coefficient of the order of the
  // start (1e9 N/m^3) changes the force by ~10 N of ~1e5 N, far below what 30 um noise resolves.
  const Case truth = paper_taylor_case(1.0);
  const auto sd = noise_levels(30e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 1.0, 2000.0), sd, 11);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 2.2e7, 1e6, 1e9}, {"contact.alpha_30", 1e9, -1e13, 1e13}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  ASSERT_NE(r.status, IdentificationStatus::Failed) << describe(r);
  EXPECT_FALSE(r.identifiable("contact.alpha_30")) << describe(r);
  EXPECT_TRUE(has_warning(r, IdentifiabilityIssue::LargeStandardError, "contact.alpha_30") ||
              has_warning(r, IdentifiabilityIssue::FlatDirection, "contact.alpha_30"))
      << describe(r);
  EXPECT_TRUE(r.identifiable("contact.alpha_10")) << describe(r);
}

TEST(Identification, FitEndingAtABoundIsReported) {
  const Case truth = paper_taylor_case(0.6);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.6, 2000.0), sd, 3);
  p.noise_std = sd;
  // The truth (127680 N s/m) lies above the upper bound.
  p.parameters = {{"contact.alpha_01", 8e4, 1e3, 1e5}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  ASSERT_NE(r.status, IdentificationStatus::Failed) << describe(r);
  EXPECT_TRUE(estimate(r, "contact.alpha_01").at_bound) << describe(r);
  EXPECT_DOUBLE_EQ(estimate(r, "contact.alpha_01").value, 1e5);
  EXPECT_TRUE(has_warning(r, IdentifiabilityIssue::AtBound, "contact.alpha_01")) << describe(r);
}

TEST(Identification, MultiStartIsDeterministicAndKeepsTheBest) {
  const Case truth = paper_taylor_case(0.5);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.5, 2000.0), sd, 17);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 3e7, 1e6, 1e9}, {"contact.alpha_01", 2e5, 1e3, 1e7}};
  p.options.starts = 3;
  p.options.threads = 1;
  const IdentificationResult a = identify(p);
  p.options.threads = 2;
  const IdentificationResult b = identify(p);
  ASSERT_EQ(a.starts.size(), 3u);
  for (std::size_t s = 0; s < a.starts.size(); ++s) {
    EXPECT_EQ(a.starts[s].start, b.starts[s].start);
    EXPECT_EQ(a.starts[s].end, b.starts[s].end);
  }
  EXPECT_EQ(a.starts[0].start[0], 3e7);  // the first start is the given one
  ASSERT_GE(a.best_start, 0);
  for (const auto& s : a.starts)
    if (s.usable) {
      EXPECT_LE(a.starts[static_cast<std::size_t>(a.best_start)].cost, s.cost);
    }
  EXPECT_EQ(estimate(a, "contact.alpha_10").value, estimate(b, "contact.alpha_10").value);
  // Another seed gives other further starts.
  p.options.seed = 2;
  const IdentificationResult c = identify(p);
  EXPECT_NE(c.starts[1].start, a.starts[1].start);
}

TEST(Identification, RejectsBadProblems) {
  const Case truth = paper_taylor_case(0.2);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.2, 1000.0), sd, 1);
  p.noise_std = sd;
  auto with = [&](std::vector<FittedParameter> ps) {
    IdentificationProblem q = p;
    q.parameters = std::move(ps);
    return q;
  };
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({})), InputError, "no parameter to fit");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"contact.alpha_1O", 2e7}})), InvalidCase, "contact.alpha_1O");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"contact.stiffness", 2e7}})), InvalidCase, "contact.stiffness",
                                "kelvin_voigt");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"contact.alpha_10", 2e7}, {"contact.alpha_10", 2e7}})), InputError,
                                "listed twice");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"contact.alpha_10", 2e9, 1e6, 1e9}})), InputError, "contact.alpha_10",
                                "outside the bounds");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"contact.alpha_10", 2e7, 1e9, 1e6}})), InputError, "lower bound");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"contact.alpha_30", std::nullopt}})), InputError, "contact.alpha_30",
                                "give a scale");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"solver.max_steps", 1e6}})), InputError, "solver.max_steps",
                                "a run setting");
  IdentificationProblem q = with({{"contact.alpha_10", 2e7}});
  q.options.use_channel = {false, false, true, true, true};
  VIBROIMPACT_EXPECT_THROW_WITH(identify(q), InputError, "no channel to fit", "w1, w2");
  q = with({{"contact.alpha_10", 2e7}});
  q.options.starts = 0;
  VIBROIMPACT_EXPECT_THROW_WITH(identify(q), InputError, "starts");
  VIBROIMPACT_EXPECT_THROW_WITH(identify(with({{"duration", 1.0}})), InputError, "duration", "cannot be fitted");
  q = with({{"contact.alpha_10", 2e7}});
  q.noise_std[channel_index(MeasuredChannel::V1)] = 1e-3;  // v1 is not measured
  VIBROIMPACT_EXPECT_THROW_WITH(identify(q), InputError, "noise std is given for channel v1", "not fitted");
}

// Reference: a fit of the model far from the truth against data with a known noise. Started
// at alpha_10 = 1e13 N/m (truth 2e7 N/m) with one start, Levenberg-Marquardt stops there (the
// contact is then rigid and the cost flat in alpha_10), converged by its own criteria; the
// residuals are millimetres against 10 um of noise (reduced chi-square ~1e6), which the
// lack-of-fit test must report as a failure, not as converged.
TEST(Identification, FitThatDoesNotFitIsALackOfFit) {
  const Case truth = paper_taylor_case(0.5);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.5, 1000.0), sd, 5);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 1e13, 1e6, 1e14}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  EXPECT_EQ(r.status, IdentificationStatus::LackOfFit) << describe(r);
  EXPECT_GT(r.residual_variance, 1e3) << describe(r);
  EXPECT_NE(r.message.find("lack of fit"), std::string::npos) << r.message;
  // The same problem at the truth passes the test (reduced chi-square ~1).
  p.parameters = {{"contact.alpha_10", kAlpha10, 1e6, 1e14}};
  EXPECT_EQ(identify(p).status, IdentificationStatus::Converged);
}

// Reference: invariance under a shift of the clock. A record logged from t = 1e6 s is the
// record from t = 0 with the case's initial conditions at its first sample: the fit must give
// the same values (and not simulate 1e6 s from 0, which grew memory without bound).
TEST(Identification, RecordLoggedLateIsSimulatedFromItsFirstSample) {
  const Case truth = paper_taylor_case(0.4);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.4, 1000.0), sd, 8);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 2.4e7, 1e6, 1e9}};
  p.options.starts = 1;
  const IdentificationResult at_zero = identify(p);
  IdentificationProblem late = p;
  for (double& t : late.measured.t_s) t += 1e6;
  late.measured.record_start_s = 1e6;
  const IdentificationResult at_late = identify(late);
  ASSERT_EQ(at_zero.status, IdentificationStatus::Converged) << describe(at_zero);
  ASSERT_EQ(at_late.status, IdentificationStatus::Converged) << describe(at_late);
  // The shifted times carry rounding of 1e6 s (1e-10 s): values agree far inside the error.
  const ParameterEstimate& a = estimate(at_zero, "contact.alpha_10");
  const ParameterEstimate& b = estimate(at_late, "contact.alpha_10");
  EXPECT_NEAR(a.value, b.value, 1e-3 * a.standard_error);
  EXPECT_EQ(at_late.measured.t_s.front(), late.measured.t_s.front());  // reported on the data's clock
}

// --- Sampling the model and the signal estimates used by the fit.

TEST(ModelSampling, DenseOutputMatchesRestartedIntegration) {
  // Restart integrates to every sample (no interpolation): the reference for both modes of
  // DenseOutput, on the output grid (exact dense output) and between it (interpolated).
  const Case c = paper_taylor_case(0.5);
  SolverOptions tight;
  tight.relative_tolerance = 1e-11;
  tight.absolute_tolerance_m = 1e-13;
  const auto grid = uniform_times(0.0, 0.5, 2000.0);
  std::vector<double> irregular;
  for (std::size_t i = 0; i + 1 < grid.size(); ++i)
    irregular.push_back(grid[i] + 0.37 * (grid[i + 1] - grid[i]) * static_cast<double>(i % 3));
  for (const bool on_grid : {true, false}) {
    const std::vector<double>& times = on_grid ? grid : irregular;
    const auto ref = sample_simulation(c, times, {SamplingMethod::Restart, 8.0, tight});
    const auto dense = sample_simulation(c, times, {SamplingMethod::DenseOutput, 8.0, tight});
    ASSERT_EQ(ref.status, RunStatus::Finished);
    ASSERT_EQ(dense.status, RunStatus::Finished);
    EXPECT_EQ(dense.exact_grid, on_grid);
    double dw = 0.0, dv = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      dw = std::max(dw, std::abs(ref.motion[MeasuredChannel::W2][i] - dense.motion[MeasuredChannel::W2][i]));
      dv = std::max(dv, std::abs(ref.motion[MeasuredChannel::V2][i] - dense.motion[MeasuredChannel::V2][i]));
    }
    // Displacements: Hermite O(h^4) (h = 1/16 ms); velocities: Lagrange, worse next to onsets.
    EXPECT_LT(dw, 1e-9) << (dense.exact_grid ? "grid" : "interpolated");
    EXPECT_LT(dv, dense.exact_grid ? 1e-8 : 1e-4) << (dense.exact_grid ? "grid" : "interpolated");
  }
  EXPECT_GT(aligned_uniform_rate(grid), 1999.999);
  EXPECT_EQ(aligned_uniform_rate(irregular), 0.0);
  VIBROIMPACT_EXPECT_THROW_WITH(sample_simulation(c, std::vector<double>{0.1, 0.05}), InputError, "strictly increase");
}

TEST(SignalEstimates, SavitzkyGolayIsExactForPolynomialsOnNonUniformTimes) {
  // A least-squares polynomial fit of degree 3 reproduces a cubic exactly, hence its derivative.
  std::vector<double> t, y;
  for (int i = 0; i < 60; ++i) {
    const double ti = 0.01 * i + 0.003 * std::sin(1.7 * i);
    t.push_back(ti);
    y.push_back(2.0 - 3.0 * ti + 0.5 * ti * ti + 4.0 * ti * ti * ti);
  }
  const SmoothedDerivative d = savitzky_golay_derivative(t, y, {5, 3});
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(d.derivative[i], -3.0 + t[i] + 12.0 * t[i] * t[i], 1e-9) << i;
  // Uniform grid, centred window: the classical 2nd-order, 5-point gain sqrt(sum c^2) =
  // sqrt(10) / (10 h) (coefficients -2..2 / 10h).
  std::vector<double> tu, yu;
  for (int i = 0; i < 20; ++i) {
    tu.push_back(0.1 * i);
    yu.push_back(0.0);
  }
  const SmoothedDerivative du = savitzky_golay_derivative(tu, yu, {2, 2});
  EXPECT_NEAR(du.noise_gain[10], std::sqrt(10.0) / (10.0 * 0.1), 1e-9);
  VIBROIMPACT_EXPECT_THROW_WITH(savitzky_golay_derivative(tu, yu, {2, 5}), InputError, "polynomial_order");
  VIBROIMPACT_EXPECT_THROW_WITH(savitzky_golay_derivative(std::vector<double>{0, 1}, std::vector<double>{0, 1}, {2, 2}),
                                InputError, "window");
}

TEST(SignalEstimates, NoiseEstimateRecoversWhiteNoiseOnASmoothSignal) {
  GaussianNoise noise(123);
  std::vector<double> t, y;
  for (int i = 0; i < 4000; ++i) {
    const double ti = i / 2000.0 + (i % 2 ? 1e-4 : 0.0);  // non-uniform
    t.push_back(ti);
    y.push_back(5e-3 * std::sin(2.0 * std::numbers::pi * 16.0 * ti) + 1e-5 * noise());
  }
  EXPECT_NEAR(estimate_noise_std(t, y) / 1e-5, 1.0, 0.08);
}

// --- Output files and the command line.

TEST(IdentificationReport, JsonCarriesValuesErrorsCorrelationsAndWarnings) {
  const Case truth = paper_taylor_case(0.5);
  const auto sd = noise_levels(10e-6, 0.0);
  IdentificationProblem p;
  p.base_case = truth;
  p.measured = synthetic_measurement(truth, uniform_times(0.0, 0.5, 2000.0), sd, 8);
  p.noise_std = sd;
  p.parameters = {{"contact.alpha_10", 2.2e7, 1e6, 1e9}, {"load.fragment_velocity", 1.0, -10.0, 10.0}};
  p.options.starts = 1;
  const IdentificationResult r = identify(p);
  const auto j = nlohmann::json::parse(identification_json(p, r));
  EXPECT_EQ(j["status"], to_string(r.status));
  ASSERT_EQ(j["parameters"].size(), 2u);
  EXPECT_EQ(j["parameters"][0]["key"], "contact.alpha_10");
  EXPECT_EQ(j["parameters"][0]["unit"], "N/m");
  EXPECT_DOUBLE_EQ(j["parameters"][0]["value"].get<double>(), r.parameters[0].value);
  EXPECT_DOUBLE_EQ(j["parameters"][0]["standard_error"].get<double>(), r.parameters[0].standard_error);
  EXPECT_TRUE(j["parameters"][0]["identifiable"].get<bool>());
  EXPECT_TRUE(j["parameters"][1]["standard_error"].is_null());  // unbounded: null, not inf
  EXPECT_FALSE(j["parameters"][1]["identifiable"].get<bool>());
  EXPECT_EQ(j["correlation"]["matrix"].size(), 2u);
  EXPECT_EQ(j["channels"].size(), 2u);
  EXPECT_EQ(j["channels"][0]["channel"], "w1");
  EXPECT_GT(j["channels"][0]["rms_residual"].get<double>(), 0.0);
  EXPECT_EQ(j["warnings"][0]["issue"], "flat_direction");
  EXPECT_EQ(j["impacts_in_window"].get<std::size_t>(), r.impacts_in_window);
  EXPECT_EQ(j["solver"]["simulations"].get<long>(), r.simulations);
  EXPECT_EQ(j["solver"]["finite_difference"], "forward");
  // Two channels: two figures, each measured/fitted over residual.
  const auto figures = identification_figures(r);
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].name, "identify_w1");
  EXPECT_EQ(figures[0].panels.size(), 3u);
}

TEST(IdentifyCommand, FitsAndWritesJsonAndAFittedCaseThatReadsBack) {
  TempDir dir;
  const Case truth = paper_taylor_case(0.8);
  CaseFile truth_file{truth};
  truth_file.solver.max_steps = 123456789;  // a run setting the fit does not replace
  dir.write("machine.toml", case_to_toml(truth_file));
  const auto sd = noise_levels(10e-6, 0.0);
  MeasuredData d = synthetic_measurement(truth, uniform_times(0.0, 0.8, 2000.0), sd, 21);
  // Millimetres in the file, as a bench logger might write them.
  std::string csv = "# synthetic bench data\nt [s],w1 [mm],w2 [mm]\n";
  for (std::size_t i = 0; i < d.size(); ++i)
    csv += fmt_row(d.t_s[i], 1e3 * d[MeasuredChannel::W1][i], 1e3 * d[MeasuredChannel::W2][i]);
  dir.write("bench.csv", csv);
  const CliRun r = run_cli(dir,
                           "identify machine.toml --measured bench.csv --fit contact.alpha_10,contact.alpha_01 "
                           "--start contact.alpha_10=\"24 MN/m\" --bounds contact.alpha_10=1e6:1e9 "
                           "--start contact.alpha_01=1.5e5 --noise w1=\"10 um\" --noise w2=0.01mm "
                           "--starts 2 --no-plots -q -o fit");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("contact.alpha_10"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_text_file(dir.path() / "fit" / "identify.json"));
  EXPECT_EQ(j["status"], "converged");
  const double a10 = j["parameters"][0]["value"].get<double>(),
               se10 = j["parameters"][0]["standard_error"].get<double>();
  EXPECT_LT(std::abs(a10 - kAlpha10), 3.0 * se10) << a10 << " +- " << se10;
  EXPECT_DOUBLE_EQ(j["channels"][0]["noise_std"].get<double>(), 10e-6);
  const CaseFile fitted_file = read_case_file(dir.path() / "fit" / "fitted_case.toml");
  EXPECT_EQ(fitted_file.solver.max_steps, 123456789);  // the base file's [solver] is kept
  const Case& fitted = fitted_file.machine;
  EXPECT_DOUBLE_EQ(get_case_value(fitted, "contact.alpha_10"), a10);
  EXPECT_DOUBLE_EQ(get_case_value(fitted, "contact.alpha_01"), j["parameters"][1]["value"].get<double>());
  EXPECT_DOUBLE_EQ(get_case_value(fitted, "contact.alpha_20"), kAlpha20);  // not fitted: unchanged
  // fit.csv: t and measured/fitted/residual per channel, readable as measured data again.
  const MeasuredData back = read_measurement_csv(dir.path() / "fit" / "fit.csv", [] {
    MeasurementCsvOptions o;
    o.channel_columns[0] = "w1_fitted";
    return o;
  }());
  EXPECT_EQ(back.size(), d.size());
}

TEST(IdentifyCommand, BadInputExitsWithTwoAndNamesTheFileLineAndColumn) {
  TempDir dir;
  dir.write("machine.toml", case_to_toml(CaseFile{paper_taylor_case(0.5)}));
  dir.write("bad.csv", "t,w1\n0,0.0389\n0.0005,0.0389x\n");
  CliRun r = run_cli(dir, "identify machine.toml --measured bad.csv --fit contact.alpha_10 --no-plots -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: column 2 'w1'"), std::string::npos) << r.err;
  dir.write("good.csv", "t,w1\n0,0.0389\n0.0005,0.0389\n0.001,0.0389\n");
  r = run_cli(dir, "identify machine.toml --measured good.csv --fit contact.stifness --no-plots -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("contact.stifness"), std::string::npos) << r.err;
  r = run_cli(dir,
              "identify machine.toml --measured good.csv --fit contact.alpha_10 --start contact.alpha_10=\"3 mm\" "
              "--no-plots -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--start contact.alpha_10"), std::string::npos) << r.err;
  r = run_cli(dir, "identify machine.toml --measured good.csv --fit contact.alpha_10 --noise w3=1 --no-plots -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown channel 'w3'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vibroimpact
