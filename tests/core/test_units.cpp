// Tests of raildyn/core/units: parsing of quantity strings into SI values.

#include "raildyn/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace raildyn {
namespace {

/// Expects `text` to parse to `expected` (relative tolerance 1e-12) with dimension `d`.
void expect_quantity(const std::string& text, double expected, const Dimension& d) {
  SCOPED_TRACE(text);
  const Quantity q = parse_quantity(text);
  EXPECT_NEAR(q.value, expected, 1e-12 * std::abs(expected)) << text;
  EXPECT_EQ(q.dim, d) << text << " -> " << si_unit(q.dim);
}

/// Returns the message of the UnitError thrown by parse_quantity(text), or fails.
std::string error_of(const std::string& text) {
  try {
    parse_quantity(text);
  } catch (const UnitError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no UnitError for \"" << text << "\"";
  return {};
}

TEST(Units, ParsesStiffnessInMegaNewtonPerMetre) { expect_quantity("120 MN/m", 120e6, dim::stiffness); }

TEST(Units, ParsesDampingInKiloNewtonSecondPerMetre) {
  expect_quantity("25 kN s/m", 25e3, dim::damping);
  expect_quantity("25 kN*s/m", 25e3, dim::damping);
}

TEST(Units, ConvertsKilometresPerHourToMetresPerSecond) {
  expect_quantity("100 km/h", 100.0 / 3.6, dim::velocity);
  EXPECT_NEAR(parse_quantity("100 km/h").value, 27.777777777777778, 1e-12 * 27.8);
}

TEST(Units, ParsesSmallLengthsWithPrefixes) {
  expect_quantity("0.1 mm", 1e-4, dim::length);
  expect_quantity("40 mm", 0.04, dim::length);
  expect_quantity("3 um", 3e-6, dim::length);
  expect_quantity("3 \xC2\xB5m", 3e-6, dim::length);  // micro sign
  expect_quantity("3 \xCE\xBCm", 3e-6, dim::length);  // Greek mu
  expect_quantity("5 cm", 0.05, dim::length);
  expect_quantity("2 nm", 2e-9, dim::length);
}

TEST(Units, ParsesTimeWithExponentNumber) {
  expect_quantity("2e-5 s", 2e-5, dim::time);
  expect_quantity("4 ms", 4e-3, dim::time);
}

TEST(Units, ParsesBendingStiffness) { expect_quantity("6.4 MN m^2", 6.4e6, dim::bending_stiffness); }

TEST(Units, ParsesHertzCoefficientWithFractionalExponent) {
  expect_quantity("9.3e10 N/m^1.5", 9.3e10, dim::hertz_coefficient);
  EXPECT_DOUBLE_EQ(parse_quantity("1 N/m^1.5").dim.length, -0.5);
}

TEST(Units, ParsesRotaryInertiaAndMassPerLength) {
  expect_quantity("0.24 kg m", 0.24, dim::rotary_inertia_per_length);
  expect_quantity("60 kg/m", 60.0, dim::mass_per_length);
}

TEST(Units, ParsesPressureInGigaPascal) { expect_quantity("210 GPa", 210e9, dim::pressure); }

TEST(Units, ParsesMassInKilogramsAndTonnes) {
  expect_quantity("1135 kg", 1135.0, dim::mass);
  expect_quantity("24 t", 24000.0, dim::mass);
  expect_quantity("500 g", 0.5, dim::mass);
}

TEST(Units, ParsesFrequencyInKiloHertzAndPerSecond) {
  expect_quantity("5 kHz", 5000.0, dim::frequency);
  expect_quantity("1/s", 1.0, dim::frequency);
  expect_quantity("20 1/s", 20.0, dim::frequency);
}

TEST(Units, BareNumberIsDimensionless) {
  expect_quantity("0.3", 0.3, dim::dimensionless);
  expect_quantity("  -1.5e3  ", -1500.0, dim::dimensionless);
}

TEST(Units, RadianIsDimensionless) {
  expect_quantity("1 rad", 1.0, dim::dimensionless);
  expect_quantity("2 mrad", 2e-3, dim::dimensionless);
}

TEST(Units, ParsesAccelerationAndRepeatedDivision) {
  expect_quantity("9.81 m/s^2", 9.81, dim::acceleration);
  expect_quantity("9.81 m/s/s", 9.81, dim::acceleration);
  expect_quantity("2 m s^-2", 2.0, dim::acceleration);
}

TEST(Units, WholeTokenIsTriedBeforePrefixSoMinIsMinute) {
  expect_quantity("2 min", 120.0, dim::time);
  expect_quantity("1 h", 3600.0, dim::time);
  expect_quantity("3 m", 3.0, dim::length);
}

TEST(Units, ParsesRotationalAndEnergyUnits) {
  expect_quantity("3 MN m/rad", 3e6, dim::rotational_stiffness);
  expect_quantity("2 kN m s/rad", 2e3, dim::rotational_damping);
  expect_quantity("1500 kg m^2", 1500.0, dim::inertia);
  expect_quantity("2 kJ", 2e3, dim::rotational_stiffness);  // J has the same dimension as N m
  expect_quantity("3 kW", 3e3, Dimension{1, 2, -3});
  expect_quantity("0.002 1/m", 0.002, dim::curvature);
}

TEST(Units, ToleratesWhitespaceAndMissingSpaceAfterNumber) {
  expect_quantity("  120   MN/m ", 120e6, dim::stiffness);
  expect_quantity("40mm", 0.04, dim::length);
  expect_quantity("+5 kN / m", 5e3, dim::stiffness);
  expect_quantity("25 kN s / m", 25e3, dim::damping);
}

TEST(Units, RejectsUnknownUnitAndListsKnownOnes) {
  const std::string msg = error_of("12 apples");
  EXPECT_NE(msg.find("\"12 apples\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown unit 'apples'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("known units: m, g, s, N, Pa"), std::string::npos) << msg;
  EXPECT_NE(error_of("3 mh").find("unknown unit 'mh'"), std::string::npos);  // no prefix on hours
  EXPECT_NE(error_of("3 kt").find("unknown unit 'kt'"), std::string::npos);
}

TEST(Units, RejectsTrailingDigitExponentWithHint) {
  const std::string msg = error_of("3 kN/mm2");
  EXPECT_NE(msg.find("unknown unit 'mm2' in 'kN/mm2'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'mm^2'"), std::string::npos) << msg;
}

TEST(Units, RejectsMissingNumber) {
  const std::string msg = error_of("abc");
  EXPECT_EQ(msg, R"("abc": expected a number followed by a unit, e.g. "120 MN/m")");
  EXPECT_NE(error_of("MN/m").find("expected a number"), std::string::npos);
  EXPECT_NE(error_of("").find("empty value"), std::string::npos);
  EXPECT_NE(error_of("   ").find("empty value"), std::string::npos);
}

TEST(Units, RejectsBadExponent) {
  EXPECT_NE(error_of("1 m^").find("bad exponent '' in 'm^'"), std::string::npos);
  EXPECT_NE(error_of("1 m^x").find("bad exponent 'x'"), std::string::npos);
  EXPECT_NE(error_of("1 m^2^3").find("bad exponent '2^3'"), std::string::npos);
  EXPECT_NE(error_of("1 m^1.5.2").find("bad exponent"), std::string::npos);
  EXPECT_NE(error_of("1 ^2").find("missing unit before '^'"), std::string::npos);
}

TEST(Units, RejectsMalformedExpressions) {
  EXPECT_NE(error_of("1 kN//m").find("two '/'"), std::string::npos);
  EXPECT_NE(error_of("1 kN/").find("nothing after '/'"), std::string::npos);
  EXPECT_NE(error_of("1 kN**m").find("misplaced '*'"), std::string::npos);
  EXPECT_NE(error_of("1 *kN").find("misplaced '*'"), std::string::npos);
  EXPECT_NE(error_of("1 kN*").find("misplaced '*'"), std::string::npos);
  EXPECT_NE(error_of("1 kN*/m").find("misplaced '*'"), std::string::npos);
  EXPECT_NE(error_of("5 m 1/s").find("unexpected number '1'"), std::string::npos);
  EXPECT_NE(error_of("5 m 3").find("unexpected number '3'"), std::string::npos);
}

TEST(Units, RejectsMalformedAndNonFiniteNumbers) {
  EXPECT_NE(error_of("1.5.3 m").find("malformed number '1.5.3'"), std::string::npos);
  EXPECT_NE(error_of("5e m").find("malformed number"), std::string::npos);
  EXPECT_NE(error_of("inf m").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("1e999 m").find("out of range"), std::string::npos);
}

TEST(Units, ErrorIsARuntimeError) { EXPECT_THROW(parse_quantity("12 apples"), std::runtime_error); }

TEST(Units, DimensionEqualityUsesTolerance) {
  EXPECT_EQ((Dimension{1, -0.5 + 1e-12, -2}), dim::hertz_coefficient);
  EXPECT_NE((Dimension{1, -0.5 + 1e-6, -2}), dim::hertz_coefficient);
  EXPECT_NE(dim::stiffness, dim::damping);
}

TEST(Units, SiUnitOfNamedDimensions) {
  EXPECT_EQ(si_unit(dim::stiffness), "N/m");
  EXPECT_EQ(si_unit(dim::force), "N");
  EXPECT_EQ(si_unit(dim::velocity), "m/s");
  EXPECT_EQ(si_unit(dim::damping), "N s/m");
  EXPECT_EQ(si_unit(dim::mass), "kg");
  EXPECT_EQ(si_unit(dim::length), "m");
  EXPECT_EQ(si_unit(dim::time), "s");
  EXPECT_EQ(si_unit(dim::acceleration), "m/s^2");
  EXPECT_EQ(si_unit(dim::mass_per_length), "kg/m");
  EXPECT_EQ(si_unit(dim::bending_stiffness), "N m^2");
  EXPECT_EQ(si_unit(dim::rotary_inertia_per_length), "kg m");
  EXPECT_EQ(si_unit(dim::pressure), "Pa");
  EXPECT_EQ(si_unit(dim::frequency), "Hz");
  EXPECT_EQ(si_unit(dim::hertz_coefficient), "N/m^1.5");
  EXPECT_EQ(si_unit(dim::inertia), "kg m^2");
  EXPECT_EQ(si_unit(dim::curvature), "1/m");
  EXPECT_EQ(si_unit(dim::rotational_stiffness), "N m/rad");
  EXPECT_EQ(si_unit(dim::rotational_damping), "N m s/rad");
  EXPECT_EQ(si_unit(dim::dimensionless), "1");
}

TEST(Units, SiUnitFallsBackToBaseExponents) {
  EXPECT_EQ(si_unit(Dimension{1, 2, -3}), "kg m^2 s^-3");
  EXPECT_EQ(si_unit(Dimension{0, 1, -3}), "m s^-3");
  EXPECT_EQ(si_unit(Dimension{2, 0, 0}), "kg^2");
  EXPECT_EQ(si_unit(Dimension{0, 0.5, 0}), "m^0.5");
}

TEST(Units, DimensionNameOfKnownDimensions) {
  EXPECT_EQ(dimension_name(dim::stiffness), "stiffness");
  EXPECT_EQ(dimension_name(dim::damping), "damping");
  EXPECT_EQ(dimension_name(dim::length), "length");
  EXPECT_EQ(dimension_name(dim::mass), "mass");
  EXPECT_EQ(dimension_name(dim::velocity), "velocity");
  EXPECT_EQ(dimension_name(dim::force), "force");
  EXPECT_EQ(dimension_name(dim::mass_per_length), "mass per length");
  EXPECT_EQ(dimension_name(dim::bending_stiffness), "bending stiffness");
  EXPECT_EQ(dimension_name(dim::hertz_coefficient), "Hertz coefficient");
  EXPECT_EQ(dimension_name(dim::frequency), "frequency");
  EXPECT_EQ(dimension_name(dim::dimensionless), "dimensionless");
  EXPECT_EQ(dimension_name(parse_quantity("120 MN/m").dim), "stiffness");
  EXPECT_EQ(dimension_name(Dimension{1, 2, -3}), "");
}

}  // namespace
}  // namespace raildyn
