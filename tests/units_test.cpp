// SPDX-License-Identifier: MIT
// Reference: SI definitions of the units (BIPM SI brochure); values are exact conversions.
#include "vibroimpact/formats/units.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

using namespace dimensions;

double si(std::string_view text, Dimension d) { return parse_quantity_as(text, d); }

TEST(ParseQuantity, ConvertsTheCaseFileUnitsToSi) {
  EXPECT_DOUBLE_EQ(si("5280 kN/m", kStiffness), 5.28e6);
  EXPECT_DOUBLE_EQ(si("16 Hz", kFrequency), 16.0);
  EXPECT_DOUBLE_EQ(si("45 mm", kLength), 0.045);
  EXPECT_DOUBLE_EQ(si("127680 N*s/m", kDamping), 127680.0);
  EXPECT_DOUBLE_EQ(si("1e-5 kg/J", kMassPerEnergy), 1e-5);
  EXPECT_DOUBLE_EQ(si("9.81 m/s^2", kAcceleration), 9.81);
  EXPECT_DOUBLE_EQ(si("30 deg", kDimensionless), std::numbers::pi / 6.0);
  EXPECT_DOUBLE_EQ(si("2 Hz/s", kFrequencyRate), 2.0);
  EXPECT_DOUBLE_EQ(si("10 kg*m", kMassLength), 10.0);
  EXPECT_DOUBLE_EQ(si("293 kN", kForce), 293e3);
}

TEST(ParseQuantity, HandlesPrefixesAndTimeUnits) {
  EXPECT_DOUBLE_EQ(si("2 t", kMass), 2000.0);
  EXPECT_DOUBLE_EQ(si("500 g", kMass), 0.5);
  EXPECT_DOUBLE_EQ(si("3 cm", kLength), 0.03);
  EXPECT_DOUBLE_EQ(si("1.5 km", kLength), 1500.0);
  EXPECT_DOUBLE_EQ(si("20 ms", kTime), 0.02);
  EXPECT_DOUBLE_EQ(si("2 min", kTime), 120.0);
  EXPECT_DOUBLE_EQ(si("1 h", kTime), 3600.0);
  EXPECT_DOUBLE_EQ(si("3 MN", kForce), 3e6);
  EXPECT_DOUBLE_EQ(si("4 kJ", kEnergy), 4000.0);
  EXPECT_DOUBLE_EQ(si("7 kW", kPower), 7000.0);
  EXPECT_DOUBLE_EQ(si("1.2 kHz", kFrequency), 1200.0);
  EXPECT_DOUBLE_EQ(si("960 rpm", kFrequency), 16.0);
  EXPECT_DOUBLE_EQ(si("0.5 rad", kDimensionless), 0.5);
  EXPECT_DOUBLE_EQ(si("2 MPa", Dimension{1, -1, -2}), 2e6);
  EXPECT_DOUBLE_EQ(si("5 GN/m", kStiffness), 5e9);
  EXPECT_DOUBLE_EQ(si("3 um", kLength), 3e-6);
  EXPECT_DOUBLE_EQ(si("3 \xC2\xB5m", kLength), 3e-6);                          // µm
  EXPECT_DOUBLE_EQ(si("90\xC2\xB0", kDimensionless), std::numbers::pi / 2.0);  // 90°
}

TEST(ParseQuantity, HandlesProductsQuotientsPowersAndParentheses) {
  EXPECT_DOUBLE_EQ(si("127680 N\xC2\xB7s/m", kDamping), 127680.0);  // N·s/m
  EXPECT_DOUBLE_EQ(si("127680 N s/m", kDamping), 127680.0);
  EXPECT_DOUBLE_EQ(si("1 kg/m/s", Dimension{1, -1, -1}), 1.0);
  EXPECT_DOUBLE_EQ(si("2 N/(m/s)", kDamping), 2.0);
  EXPECT_DOUBLE_EQ(si("1e9 N/m^1.5", Dimension{1, -0.5, -2}), 1e9);
  EXPECT_DOUBLE_EQ(si("3 kN/mm", kStiffness), 3e6);
  EXPECT_DOUBLE_EQ(si("4 1/s", kFrequency), 4.0);
  EXPECT_DOUBLE_EQ(si("1 m*s^-2", kAcceleration), 1.0);
  EXPECT_DOUBLE_EQ(si("2 mm^2", Dimension{0, 2, 0}), 2e-6);
  EXPECT_DOUBLE_EQ(si("45mm", kLength), 0.045);
  EXPECT_DOUBLE_EQ(si("  -3.5e2 mm ", kLength), -0.35);
  EXPECT_DOUBLE_EQ(si("+2 s", kTime), 2.0);
}

TEST(ParseQuantity, BareNumberIsDimensionless) {
  const Quantity q = parse_quantity("0.5");
  EXPECT_DOUBLE_EQ(q.value, 0.5);
  EXPECT_TRUE(q.dimension.same_as(kDimensionless));
}

TEST(ParseValueAs, TakesABareNumberAsSi) {
  EXPECT_DOUBLE_EQ(parse_value_as("0.03", kLength), 0.03);
  EXPECT_DOUBLE_EQ(parse_value_as("-2e7", kStiffness), -2e7);
  EXPECT_DOUBLE_EQ(parse_value_as("30 mm", kLength), 0.03);
  EXPECT_THROW(parse_value_as("30 Hz", kLength), InputError);
}

TEST(ParseQuantity, RejectsWrongDimensionNamingBoth) {
  VIBROIMPACT_EXPECT_THROW_WITH(si("16 mm", kFrequency), InputError,
                                "\"16 mm\" has dimension length, expected frequency");
  VIBROIMPACT_EXPECT_THROW_WITH(si("5280 kN", kStiffness), InputError, "force", "stiffness", "N/m");
  VIBROIMPACT_EXPECT_THROW_WITH(si("5", kLength), InputError, "has no unit, expected length");
}

TEST(ParseQuantity, RejectsUnknownUnitsAndBadSyntax) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 furlong"), InputError, "unknown unit 'furlong'", "known:");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 kNm"), InputError, "unknown unit 'kNm'");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("Hz"), InputError, "does not start with a number");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity(""), InputError, "empty");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 N/"), InputError, "missing");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 m^"), InputError, "'^'");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 (m"), InputError, "')'");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 m)"), InputError, "unexpected ')'");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("5 m $"), InputError, "'$'");
}

TEST(DimensionName, NamesCommonDimensionsAndSpellsOthers) {
  EXPECT_EQ(dimension_name(kFrequency), "frequency");
  EXPECT_EQ(dimension_name(kDamping), "damping");
  EXPECT_EQ(si_unit(kDamping), "N*s/m");
  EXPECT_EQ(si_unit(Dimension{1, 3, -1}), "N*m^2*s");
  EXPECT_EQ(si_unit(Dimension{1, -0.5, -2}), "N/m^1.5");
  EXPECT_EQ(si_unit(Dimension{1, -0.25, -2}), "N/m^1.25");
  EXPECT_EQ(si_unit(Dimension{1, -1, 0}), "N*s^2/m^2");
  EXPECT_EQ(si_unit(Dimension{1, -1, -2}), "N/m^2");
  EXPECT_EQ(si_unit(Dimension{0, -3, 1}), "s/m^3");
  EXPECT_EQ(si_unit(Dimension{2, 0, 0}), "kg^2");
  // Every unit it spells parses back to the same dimension.
  for (const Dimension d :
       {Dimension{1, -1, 0}, Dimension{1, -2, 1}, Dimension{0, -3, 1}, Dimension{2, 1, -1}, Dimension{1, -0.5, -2}})
    EXPECT_TRUE(parse_quantity("1 " + si_unit(d)).dimension.same_as(d)) << si_unit(d);
}

// Hostile unit strings: 200 000 nested parentheses once overflowed the parser's stack, and
// kg^1e20 printed a dimension "kg^-9223372036854775808" (an out-of-range conversion).
TEST(ParseQuantity, RejectsDeepNestingAndHugeExponentsClearly) {
  const std::string deep = "1 " + std::string(200000, '(') + "kg" + std::string(200000, ')');
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity(deep), InputError, "parentheses nested deeper than 64");
  std::string ok = "1 " + std::string(64, '(') + "kg" + std::string(64, ')');
  EXPECT_TRUE(parse_quantity(ok).dimension.same_as(dimensions::kMass));
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("1 kg^1e20"), InputError, "exponent 1e+20 is out of range");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_quantity("1 (kg^8)^9"), InputError, "exponent 72 beyond 64");
}

}  // namespace
}  // namespace vibroimpact
