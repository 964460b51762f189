// SPDX-License-Identifier: MIT
// Compares simulate() with an independent reference implementation written in Python on
// SciPy's solve_ivp (tests/reference/scipy_reference.py, DOP853, rtol 1e-10, atol 1e-12, one
// terminal event per mode switch). The script is written from the model equations only
// (docs/model.md), not from our sources, so agreement checks the equations, the contact
// switching logic and the integrator at once.
//
// The reference itself is accurate far beyond the tolerances used here: for the paper case
// it agrees with itself run by DOP853 at rtol 1e-13, RK45 at rtol 1e-11 and Radau at
// rtol 1e-12 to 3e-14 s in onset times, 3e-13 relative in peak forces and 1e-14 m in w1.
// So every tolerance below is a bound on OUR error.
//
// Skipped (not failed) when /usr/bin/python3 with SciPy (Debian python3-scipy) is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace fs = std::filesystem;
using namespace vibroimpact;

namespace {

constexpr const char* kPython = "/usr/bin/python3";
constexpr double kDuration = 3.0;       // s of machine time: transient plus ~25 steady periods
constexpr double kSampleRate = 1000.0;  // Hz, both sides sample on the same 1 ms grid

// --- Tolerances ------------------------------------------------------------------------
// Onset / release times. Both solvers locate the switch to ~1e-12 s (a state error of
// ~1e-13 m divided by a relative velocity of ~0.2 m/s); sensitivity grows through the
// transient. 1e-6 s is still 1/60000 of a period and far below what any modelling
// difference (contact law, switching rule, damping placement) would produce (>> 1e-4 s).
constexpr double kTimeTol = 1e-6;
// Peak forces, relative. 1e-5 of ~1.2e5 N is ~1 N, i.e. a penetration error of 5e-8 m at
// k = 2e7 N/m. The peak is flat (dF/dt = 0), so a slightly misplaced maximum costs only
// second order: F'' ~ 5e8 N/s^2 times (1e-5 s)^2 / 2 = 0.03 N.
constexpr double kPeakRelTol = 1e-5;
// Approach velocity at onset, m/s: same reasoning as for the times (|v| ~ 0.2 m/s).
constexpr double kVelocityTol = 1e-6;
// Frame displacement on the 1 ms grid. w1 ~ 0.04 m, rtol 1e-10 gives ~4e-12 m per step;
// the damped motion does not amplify it much over 48 periods. 1e-8 m is 5e-6 of the
// ~2 mm vibration amplitude.
constexpr double kW1Tol = 1e-8;
// Sample times of the two series are matched to this (they are both k / 1000 s).
constexpr double kSampleTimeMatch = 1e-9;

struct RefImpact {
  double onset_s, release_s, peak_force_n, impact_velocity_mps;
};
struct RefSample {
  double t, w1, w2, v1, v2;
};
struct Reference {
  std::vector<RefImpact> impacts;
  std::vector<RefSample> samples;
};

std::vector<std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));  // stod reads "nan"
    rows.push_back(std::move(row));
  }
  return rows;
}

bool scipy_available() {
  const std::string cmd = std::string(kPython) + " -c 'import scipy.integrate' >/dev/null 2>&1";
  return fs::exists(kPython) && std::system(cmd.c_str()) == 0;
}

/// Runs the reference script into `dir`; extra_args e.g. "--c2 3.168e7 --offset 0.04".
Reference run_reference(const fs::path& dir, const std::string& extra_args) {
  const fs::path script = fs::path(VIBROIMPACT_SOURCE_DIR) / "tests/reference/scipy_reference.py";
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << kPython << " '" << script.string() << "' --duration " << kDuration << " --rate " << kSampleRate << " --out '"
      << dir.string() << "' " << extra_args << " 2>&1";
  std::string output;
  FILE* pipe = ::popen(cmd.str().c_str(), "r");
  EXPECT_NE(pipe, nullptr) << "popen failed: " << cmd.str();
  if (pipe == nullptr) return {};
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  const int rc = ::pclose(pipe);
  EXPECT_EQ(rc, 0) << "reference script failed:\n" << cmd.str() << "\n" << output;
  Reference ref;
  for (const auto& r : read_csv(dir / "impacts.csv")) {
    if (r.size() == 4) ref.impacts.push_back({r[0], r[1], r[2], r[3]});
  }
  for (const auto& r : read_csv(dir / "samples.csv")) {
    if (r.size() == 5) ref.samples.push_back({r[0], r[1], r[2], r[3], r[4]});
  }
  return ref;
}

/// The paper's machine (Case defaults) from rest, 3 s.
Case paper_case() {
  Case c;
  c.duration_s = kDuration;
  c.initial.kind = InitialConditionKind::Zero;
  return c;
}

/// Tight tolerances, the time series at the reference's sample rate.
SimulateOptions comparison_options() {
  SimulateOptions o;
  o.solver.relative_tolerance = 1e-10;
  o.solver.absolute_tolerance_m = 1e-12;  // as the reference's atol
  o.output.sample_rate_hz = kSampleRate;
  o.output.timeseries = true;
  return o;
}

class ScipyComparison : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!scipy_available()) {
      GTEST_SKIP() << kPython << " with SciPy not found (Debian package python3-scipy); "
                   << "the independent reference comparison is skipped";
    }
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("vibroimpact_scipy_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (dir_.empty()) return;
    if (HasFailure()) {
      std::printf("reference output kept in %s\n", dir_.string().c_str());
    } else {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }

  void compare(const Case& c, const std::string& extra_args) {
    const Reference ref = run_reference(dir_, extra_args);
    ASSERT_FALSE(ref.impacts.empty()) << "reference produced no impacts";
    ASSERT_FALSE(ref.samples.empty()) << "reference produced no samples";

    const SimulationResult res = simulate(c, comparison_options());
    ASSERT_EQ(res.status, RunStatus::Finished) << res.status_message;

    // --- Impacts. At t = 0 the load rests on the grid with zero force; the reference
    // starts "separated" and its onset event fires at t = 0 itself, so its first episode
    // has onset 0 and approach velocity 0. Whether that initial resting phase is listed as
    // an impact is a reporting convention, not physics: it is compared only when both
    // sides list it.
    std::vector<RefImpact> r = ref.impacts;
    std::vector<ImpactRecord> s = res.impacts;
    const bool ref_initial = !r.empty() && r.front().onset_s < 1e-12;
    const bool sim_initial = !s.empty() && s.front().onset_s < 1e-12;
    if (ref_initial != sim_initial) {
      std::printf("note: initial contact episode at t = 0 listed by %s only; not compared\n",
                  ref_initial ? "the reference" : "simulate()");
      if (ref_initial) r.erase(r.begin());
      if (sim_initial) s.erase(s.begin());
    }
    ASSERT_EQ(s.size(), r.size()) << "number of impacts differs";

    double max_onset = 0, max_release = 0, max_peak_rel = 0, max_vel = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      SCOPED_TRACE("impact " + std::to_string(i) + " (reference onset " + std::to_string(r[i].onset_s) + " s)");
      EXPECT_NEAR(s[i].onset_s, r[i].onset_s, kTimeTol);
      EXPECT_NEAR(s[i].impact_velocity_mps, r[i].impact_velocity_mps, kVelocityTol);
      EXPECT_NEAR(s[i].peak_force_n, r[i].peak_force_n, kPeakRelTol * r[i].peak_force_n);
      max_onset = std::max(max_onset, std::abs(s[i].onset_s - r[i].onset_s));
      max_vel = std::max(max_vel, std::abs(s[i].impact_velocity_mps - r[i].impact_velocity_mps));
      max_peak_rel = std::max(max_peak_rel, std::abs(s[i].peak_force_n - r[i].peak_force_n) / r[i].peak_force_n);
      if (std::isfinite(r[i].release_s)) {  // NaN: the run ended inside this pulse
        EXPECT_NEAR(s[i].release_s, r[i].release_s, kTimeTol);
        max_release = std::max(max_release, std::abs(s[i].release_s - r[i].release_s));
      }
    }

    // --- Frame displacement on the common 1 ms grid (matched by time, not by index, so a
    // series that also holds extra rows still compares).
    const TimeSeries& ts = res.series;
    ASSERT_GT(ts.size(), 0u) << "simulate() recorded no time series";
    std::size_t j = 0, matched = 0;
    double max_w1 = 0, max_w2 = 0;
    for (const RefSample& q : ref.samples) {
      while (j < ts.size() && ts.t_s[j] < q.t - kSampleTimeMatch) ++j;
      if (j == ts.size()) break;
      if (std::abs(ts.t_s[j] - q.t) > kSampleTimeMatch) continue;
      ++matched;
      EXPECT_NEAR(ts.w1_m[j], q.w1, kW1Tol) << "t = " << q.t;
      max_w1 = std::max(max_w1, std::abs(ts.w1_m[j] - q.w1));
      max_w2 = std::max(max_w2, std::abs(ts.w2_m[j] - q.w2));
    }
    // Every reference sample except possibly the last (t = duration) must have a partner.
    EXPECT_GE(matched + 1, ref.samples.size()) << "sample grids do not line up";

    std::printf(
        "agreement with SciPy: %zu impacts, |d onset| <= %.3g s, |d release| <= %.3g s, "
        "|d peak|/peak <= %.3g, |d v_imp| <= %.3g m/s, |d w1| <= %.3g m, "
        "|d w2| <= %.3g m over %zu samples\n",
        r.size(), max_onset, max_release, max_peak_rel, max_vel, max_w1, max_w2, matched);
    RecordProperty("max_onset_error_s", std::to_string(max_onset));
    RecordProperty("max_peak_rel_error", std::to_string(max_peak_rel));
    RecordProperty("max_w1_error_m", std::to_string(max_w1));
  }

  fs::path dir_;
};

// The paper's machine: constant mass, linear supports, Kelvin-Voigt contact, from rest.
TEST_F(ScipyComparison, PaperMachineFromRest) { compare(paper_case(), ""); }

// Dual spring (paper section 1.3): the second coil engages near the lowest point of every swing (w1 is positive down)
// (static deflection 38.9 mm, amplitude ~2 mm), so the support kink is crossed twice per
// period and must be located as an event by both sides.
TEST_F(ScipyComparison, DualSpringCrossedEveryPeriod) {
  Case c = paper_case();
  const double c2 = 31680e3, offset = 0.040;
  c.support = dual_spring(c.support.base_stiffness_n_per_m, c2, offset, c.support.damping_n_s_per_m);
  std::ostringstream args;
  args.precision(17);
  args << "--c2 " << c2 << " --offset " << offset;
  compare(c, args.str());
}

}  // namespace
