// SPDX-License-Identifier: MIT
// Result files: exact round trip of doubles (shortest representation, C++17 to_chars
// guarantee), headers as documented, atomic writes leave no temporary files.
#include "vibroimpact/output/result_writers.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "../src/output/shortest_number.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_file.hpp"

namespace vibroimpact {
namespace {

using testing::read_text_file;
using testing::TempDir;

SimulationResult sample_result() {
  SimulationResult r;
  r.status = RunStatus::Diverged;
  r.status_message = "|w1| above 10 m";
  for (int i = 0; i < 3; ++i) {
    const double t = i / 3.0;
    r.series.t_s.push_back(t);
    r.series.w1_m.push_back(std::numbers::pi * t);
    r.series.w2_m.push_back(-1e-300 * i);
    r.series.v1_mps.push_back(0.1 + 0.2);
    r.series.v2_mps.push_back(1.0 / 7.0);
    r.series.m2_kg.push_back(5000.0 - i);
    r.series.contact_force_n.push_back(123456.789);
    r.series.support_force_n.push_back(std::nextafter(1.0, 2.0));
    r.series.dissipated_energy_j.push_back(i * 1e20);
  }
  ImpactRecord impact;
  impact.onset_s = 0.1;
  impact.release_s = 0.1;
  impact.peak_force_n = std::numeric_limits<double>::quiet_NaN();  // rigid law
  impact.impulse_n_s = 42.0;
  r.impacts.push_back(impact);
  r.max_contact_force_n = 1.0 / 3.0;
  r.final_mass_kg = 4998.0;
  r.stats.steps = 1234;
  return r;
}

std::vector<std::vector<std::string>> csv_cells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string cell; std::getline(l, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(ResultWriters, TimeseriesRoundTripsEveryDoubleExactly) {
  TempDir dir;
  const SimulationResult r = sample_result();
  write_timeseries_csv(dir.path() / "timeseries.csv", r.series);
  const auto rows = csv_cells(read_text_file(dir.path() / "timeseries.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t_s", "w1_m", "w2_m", "v1_mps", "v2_mps", "m2_kg", "contact_force_n",
                                               "support_force_n", "dissipated_energy_j"}));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(std::stod(rows[i + 1][0]), r.series.t_s[i]);
    EXPECT_EQ(std::stod(rows[i + 1][1]), r.series.w1_m[i]);
    EXPECT_EQ(std::stod(rows[i + 1][2]), r.series.w2_m[i]);
    EXPECT_EQ(std::stod(rows[i + 1][4]), r.series.v2_mps[i]);
    EXPECT_EQ(std::stod(rows[i + 1][7]), r.series.support_force_n[i]);
    EXPECT_EQ(std::stod(rows[i + 1][8]), r.series.dissipated_energy_j[i]);
  }
}

// The rows are written by our own layout of fmt's shortest digits (output/shortest_number.cpp);
// the reference is fmt's own "{}" formatting, on random bit patterns of every exponent and on
// the values where its fixed / exponent choice or rounding turns.
TEST(ResultWriters, TimeseriesRowsAreFmtShortestRoundTripText) {
  std::vector<double> values{0.0,
                             -0.0,
                             1.0,
                             0.0005,
                             1e-4,
                             1e-5,
                             5000.0,
                             1e15,
                             1e16,
                             9999999999999998.0,
                             1.5e300,
                             5e-324,
                             2.2250738585072014e-308,
                             1.7976931348623157e308,
                             123456.789,
                             -0.1};
  std::mt19937_64 bits(20261215);
  while (values.size() < 90000) {
    const std::uint64_t b = bits();
    double v = 0;
    std::memcpy(&v, &b, sizeof v);
    values.push_back(std::isfinite(v) ? v : std::ldexp(static_cast<double>(b >> 11), -30));
  }
  values.push_back(std::numeric_limits<double>::quiet_NaN());
  values.push_back(-std::numeric_limits<double>::infinity());
  while (values.size() % 9 != 0) values.push_back(0.25);
  for (std::size_t i = 0; i < values.size(); i += 9) {
    const TimeSeriesRow row{values[i],     values[i + 1], values[i + 2], values[i + 3], values[i + 4],
                            values[i + 5], values[i + 6], values[i + 7], values[i + 8]};
    char text[512];
    const std::string written(text, format_timeseries_row(text, row));
    const std::string expected =
        fmt::format("{},{},{},{},{},{},{},{},{}\n", values[i], values[i + 1], values[i + 2], values[i + 3],
                    values[i + 4], values[i + 5], values[i + 6], values[i + 7], values[i + 8]);
    ASSERT_EQ(written, expected) << "row " << i / 9;
  }
}

// The eight-digit block of the shortest-number writer (fixed-point multiplications, no
// division) against the definition of the decimal digits, for every x < 10^8: exhaustive.
TEST(ResultWriters, EightDigitBlockIsExactForEveryValue) {
  char text[8];
  std::uint32_t wrong = 0, first_wrong = 0;
  for (std::uint32_t x = 0; x < 100000000u; ++x) {
    detail::write_eight_digits(text, x);
    std::uint32_t read = 0;
    for (const char c : text) read = read * 10 + static_cast<std::uint32_t>(c - '0');
    if (read != x && wrong++ == 0) first_wrong = x;
  }
  EXPECT_EQ(wrong, 0u) << "first at " << first_wrong;
  detail::write_eight_digits(text, 4020051u);
  EXPECT_EQ(std::string(text, 8), "04020051");
}

TEST(ResultWriters, ImpactsHeaderAndNaN) {
  TempDir dir;
  write_impacts_csv(dir.path() / "impacts.csv", sample_result().impacts);
  const auto rows = csv_cells(read_text_file(dir.path() / "impacts.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"onset_s", "release_s", "duration_s", "impact_velocity_mps",
                                               "peak_force_n", "impulse_n_s", "dissipated_energy_j", "mass_lost_kg"}));
  EXPECT_EQ(rows[1][4], "nan");
  EXPECT_EQ(rows[1][5], "42");
}

TEST(ResultWriters, SummaryHasStatusFiguresAndTheCase) {
  Case c;
  c.name = "summary test";
  c.excitation.frequency_hz = 15.5;
  const SimulationResult r = sample_result();
  CaseFile file{c};
  file.solver.relative_tolerance = 1e-9;  // the run settings are in the summary's case echo
  const auto j = nlohmann::json::parse(simulation_summary_json(file, r));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(j["status_message"], "|w1| above 10 m");
  EXPECT_EQ(j["finished"], false);
  EXPECT_EQ(j["impact_count"], 1);
  EXPECT_EQ(j["max_contact_force_n"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j["solver"]["steps"], 1234);
  EXPECT_EQ(j["case"]["excitation"]["frequency"].get<double>(), 15.5);
  EXPECT_EQ(j["case"]["name"], "summary test");
  EXPECT_EQ(j["case"]["solver"]["rtol"].get<double>(), 1e-9);
  // The TOML echo reads back to the same case.
  const CaseFile back = parse_case_toml(j["case_toml"].get<std::string>(), "summary.json");
  EXPECT_EQ(back.machine.excitation.frequency_hz, 15.5);
  EXPECT_EQ(back.solver.relative_tolerance, 1e-9);
}

TEST(ResultWriters, WritesTheRunFolderWithoutTemporaryFiles) {
  TempDir dir;
  CaseFile c;
  const auto files = write_simulation_result(dir.path() / "a" / "b", c, sample_result());
  EXPECT_EQ(files.size(), 4u);
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "a" / "b")) {
    ++count;
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(count, 4u);
  c.output.timeseries = false;
  TempDir other;
  EXPECT_EQ(write_simulation_result(other.path(), c, sample_result()).size(), 3u);
  EXPECT_FALSE(std::filesystem::exists(other.path() / "timeseries.csv"));
}

TEST(AtomicFile, FailedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  TempDir dir;
  const auto path = dir.write("out.txt", "old");
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "partial";
                                       throw std::runtime_error("interrupted");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text_file(path), "old");
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++count;
  EXPECT_EQ(count, 1u);
  write_file_atomically(path, "new");
  EXPECT_EQ(read_text_file(path), "new");
}

TEST(AtomicFile, UnwritableFolderThrowsOutputError) {
  TempDir dir;
  dir.write("file", "x");
  VIBROIMPACT_EXPECT_THROW_WITH(write_file_atomically(dir.path() / "file" / "sub" / "x.txt", "y"), OutputError,
                                "cannot create folder");
}

}  // namespace
}  // namespace vibroimpact
