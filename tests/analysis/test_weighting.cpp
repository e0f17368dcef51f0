// Tests of weighting.hpp: the A weighting against the values of IEC 61672-1:2013 Table 3.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/weighting.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;

// IEC 61672-1:2013 Table 3: A weighting [dB] at the nominal one-third-octave
// frequencies 10 Hz … 20 kHz (evaluated at the exact base-10 mid-band
// frequencies, rounded to 0.1 dB).
constexpr std::array<std::pair<int, double>, 34> kIecTable{{
    {-20, -70.4}, {-19, -63.4}, {-18, -56.7}, {-17, -50.5}, {-16, -44.7}, {-15, -39.4}, {-14, -34.6},
    {-13, -30.2}, {-12, -26.2}, {-11, -22.5}, {-10, -19.1}, {-9, -16.1},  {-8, -13.4},  {-7, -10.9},
    {-6, -8.6},   {-5, -6.6},   {-4, -4.8},   {-3, -3.2},   {-2, -1.9},   {-1, -0.8},   {0, 0.0},
    {1, 0.6},     {2, 1.0},     {3, 1.2},     {4, 1.3},     {5, 1.2},     {6, 1.0},     {7, 0.5},
    {8, -0.1},    {9, -1.1},    {10, -2.5},   {11, -4.3},   {12, -6.6},   {13, -9.3},
}};

TEST(AWeighting, MatchesIec61672Table3WithinRounding) {
  for (const auto& [k, expected] : kIecTable) {
    const ThirdOctaveBand b = third_octave_band(k);
    EXPECT_NEAR(a_weighting_dB(b.centre), expected, 0.05) << nominal_label(b) << " Hz";
  }
}

TEST(AWeighting, IsZeroAt1kHzAndFollowsItsAsymptotes) {
  EXPECT_NEAR(a_weighting_dB(1000.0), 0.0, 1e-12);
  // Far below f1 the weighting rises by 80 dB per decade (f⁴), far above f4 it falls by 40 dB per decade.
  EXPECT_NEAR(a_weighting_dB(0.2) - a_weighting_dB(0.02), 80.0, 0.05);
  EXPECT_NEAR(a_weighting_dB(2e6) - a_weighting_dB(2e5), -40.0, 0.05);
}

TEST(Weighting, ZIsFlatAndNamesParse) {
  EXPECT_EQ(weighting_dB(Weighting::Z, 63.0), 0.0);
  EXPECT_EQ(weighting_dB(Weighting::A, 63.0), a_weighting_dB(63.0));
  EXPECT_EQ(parse_weighting("A"), Weighting::A);
  EXPECT_EQ(parse_weighting("Z"), Weighting::Z);
  EXPECT_EQ(to_string(Weighting::A), "A");
  EXPECT_NE(message_of([] { parse_weighting("C"); }).find("valid: A, Z"), std::string::npos);
  EXPECT_NE(message_of([] { a_weighting_dB(0.0); }).find("must be finite and > 0"), std::string::npos);
}

}  // namespace
}  // namespace raildyn::analysis
