// SPDX-License-Identifier: MIT
// The measured-data CSV reader: units, column names, windows, and the errors that name the
// file, line and column. References: the values written in each test's CSV text.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/identification/measurement_csv.hpp"

namespace vibroimpact {
namespace {

using testing::TempDir;

MeasuredData parse(const std::string& text, const MeasurementCsvOptions& options = {}) {
  return parse_measurement_csv(text, "data.csv", options);
}

TEST(MeasurementCsv, ConvertsHeaderUnitsToSi) {
  const MeasuredData d = parse(
      "t [ms],w1 [mm],w2 (mm),v1 [mm/s],m2 [t]\n"
      "0,1.5,2,100,5\n"
      "0.5,1.25,2.5,-50,4.999\n");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d.t_s[1], 0.5e-3);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::W1][0], 1.5e-3);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::W2][1], 2.5e-3);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::V1][1], -0.05);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::M2][1], 4999.0);
  EXPECT_FALSE(d.has(MeasuredChannel::V2));
  EXPECT_EQ(d.source, "data.csv");
}

TEST(MeasurementCsv, ReadsASimulationTimeseriesAsIs) {
  // The header `vibroimpact simulate` writes (output/result_writers.cpp); extra columns ignored.
  const MeasuredData d = parse(
      "t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,contact_force_n,support_force_n,dissipated_energy_j\n"
      "0,0.0389,0.0414,0,0,5000,49050,205600,0\n"
      "0.0005,0.0388,0.0413,-0.01,-0.02,5000,49000,205000,0.1\n");
  EXPECT_EQ(d.channels().size(), 5u);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::V2][1], -0.02);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::M2][0], 5000.0);
}

TEST(MeasurementCsv, ConfigurableColumnNamesAndUnits) {
  MeasurementCsvOptions o;
  o.time_column = "time_ms";
  o.time_unit = "ms";
  o.channel_columns[channel_index(MeasuredChannel::W1)] = "Frame";
  o.channel_units[channel_index(MeasuredChannel::W1)] = "mm";
  const MeasuredData d = parse(
      "# bench test 2024-05-02\n"
      "time_ms;frame;w2 [m];note\n"
      "0;1;0.002;x\n"
      "\n"
      "2;3;0.004;y\n",
      o);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d.t_s[1], 2e-3);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::W1][1], 3e-3);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::W2][1], 0.004);
}

TEST(MeasurementCsv, WhitespaceSeparatedWithCrlfAndQuotes) {
  const MeasuredData d = parse("\xEF\xBB\xBFt   w2\r\n0  \"1e-3\"\r\n0.1 2e-3\r\n");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::W2][0], 1e-3);
  EXPECT_DOUBLE_EQ(d.t_s[1], 0.1);
}

TEST(MeasurementCsv, NonUniformSamplingAndTimeWindow) {
  MeasurementCsvOptions o;
  o.t_begin_s = 0.15;
  o.t_end_s = 0.5;
  const MeasuredData d = parse("t,w1\n0,1\n0.1,2\n0.15,3\n0.35,4\n0.5,5\n0.51,6\n", o);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d.t_s.front(), 0.15);
  EXPECT_DOUBLE_EQ(d.t_s.back(), 0.5);
  EXPECT_DOUBLE_EQ(d[MeasuredChannel::W1][1], 4.0);
}

TEST(MeasurementCsv, WriteThenReadIsExact) {
  TempDir dir;
  MeasuredData d;
  d.t_s = {0.0, 1.0 / 3.0, 0.7};
  d[MeasuredChannel::W2] = {0.1, 1e-17, -2.0 / 7.0};
  d[MeasuredChannel::M2] = {5000.0, 4999.123456789012, 4998.0};
  const auto path = dir.path() / "m.csv";
  write_measurement_csv(path, d);
  const MeasuredData back = read_measurement_csv(path);
  EXPECT_EQ(back.t_s, d.t_s);
  EXPECT_EQ(back[MeasuredChannel::W2], d[MeasuredChannel::W2]);
  EXPECT_EQ(back[MeasuredChannel::M2], d[MeasuredChannel::M2]);
  EXPECT_FALSE(back.has(MeasuredChannel::W1));
}

// --- Bad input: every message names the file, the line and (where it applies) the column.

TEST(MeasurementCsvErrors, MissingRequiredColumn) {
  MeasurementCsvOptions o;
  o.required = {MeasuredChannel::W2};
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n1,2\n", o), InputError, "data.csv:1:", "missing column 'w2'",
                                "channel w2", "'t', 'w1'");
}

TEST(MeasurementCsvErrors, MissingNamedColumn) {
  MeasurementCsvOptions o;
  o.channel_columns[channel_index(MeasuredChannel::W1)] = "frame";
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n1,2\n", o), InputError, "data.csv:1:", "'frame'");
}

TEST(MeasurementCsvErrors, MissingTimeColumn) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("seconds,w1\n0,1\n1,2\n"), InputError, "data.csv:1:", "no time column",
                                "'seconds', 'w1'");
}

TEST(MeasurementCsvErrors, NoChannelAtAll) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,force\n0,1\n1,2\n"), InputError, "data.csv:1:", "no measured channel");
}

TEST(MeasurementCsvErrors, NonMonotonicTime) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n0.2,2\n0.1,3\n"), InputError, "data.csv:4:", "column 1 't'",
                                "not after the previous row's", "(line 3)");
}

TEST(MeasurementCsvErrors, RepeatedTime) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n0,2\n"), InputError, "data.csv:3:", "strictly increase");
}

TEST(MeasurementCsvErrors, NanValue) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1,w2\n0,1,2\n0.1,nan,3\n"), InputError, "data.csv:3:", "column 2 'w1'",
                                "not a finite number");
}

TEST(MeasurementCsvErrors, TextInNumber) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("# header follows\nt,w1,w2\n0,1,2\n0.1,2,3.0abc\n"), InputError,
                                "data.csv:4:", "column 3 'w2'", "\"3.0abc\" is not a number");
}

TEST(MeasurementCsvErrors, EmptyField) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n0.1,\n"), InputError, "data.csv:3:", "column 2 'w1'", "empty field");
}

TEST(MeasurementCsvErrors, WrongFieldCount) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1,w2\n0,1,2\n0.1,2\n"), InputError,
                                "data.csv:3:", "2 field(s), the header has 3");
}

TEST(MeasurementCsvErrors, UnitOfWrongDimensionInHeader) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t [s],w1 [Hz]\n0,1\n1,2\n"), InputError, "data.csv:1:", "column 2 'w1 [Hz]'",
                                "unit 'Hz'", "frequency", "length");
}

TEST(MeasurementCsvErrors, UnitOfWrongDimensionInOptions) {
  MeasurementCsvOptions o;
  o.channel_units[channel_index(MeasuredChannel::V1)] = "mm";
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,v1\n0,1\n1,2\n", o), InputError, "unit of v1 'mm'", "velocity");
}

TEST(MeasurementCsvErrors, UnknownUnit) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t [s],w2 [furlong]\n0,1\n1,2\n"), InputError,
                                "data.csv:1:", "column 2 'w2 [furlong]'", "furlong");
}

TEST(MeasurementCsvErrors, EmptyWindow) {
  MeasurementCsvOptions o;
  o.t_begin_s = 5.0;
  o.t_end_s = 6.0;
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n1,2\n", o), InputError, "data.csv", "time window", "[0, 1] s");
}

TEST(MeasurementCsvErrors, TooFewRowsAndMissingFile) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse("t,w1\n0,1\n"), InputError, "data.csv", "1 data row(s)");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("# only a comment\n"), InputError, "data.csv", "no header");
  VIBROIMPACT_EXPECT_THROW_WITH(read_measurement_csv("/nonexistent/dir/m.csv"), InputError, "/nonexistent/dir/m.csv",
                                "cannot open");
}

TEST(MeasuredDataValidation, RejectsInconsistentData) {
  MeasuredData d;
  d.source = "bench";
  d.t_s = {0.0, 0.1, 0.2};
  VIBROIMPACT_EXPECT_THROW_WITH(validate(d), InputError, "bench", "no measured channel");
  d[MeasuredChannel::W1] = {1.0, 2.0};
  VIBROIMPACT_EXPECT_THROW_WITH(validate(d), InputError, "bench", "w1 has 2 values for 3");
  d[MeasuredChannel::W1] = {1.0, NAN, 2.0};
  VIBROIMPACT_EXPECT_THROW_WITH(validate(d), InputError, "sample 2", "w1 is not finite");
  d[MeasuredChannel::W1] = {1.0, 1.5, 2.0};
  d.t_s = {0.0, 0.2, 0.1};
  VIBROIMPACT_EXPECT_THROW_WITH(validate(d), InputError, "sample 3", "not after");
}

}  // namespace
}  // namespace vibroimpact
