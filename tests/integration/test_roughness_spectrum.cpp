// Random roughness from a one-third-octave spectrum (raildyn/excitation/roughness.hpp):
// band bookkeeping, the ISO 3095 limit, the seeded synthesis, the tabulation,
// and the one-third-octave analysis of a generated profile.

#include "raildyn/excitation/roughness.hpp"

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "raildyn/analysis/octave.hpp"

namespace raildyn {
namespace {

TEST(Roughness, BandIndicesOfNominalWavelengths) {
  EXPECT_EQ(roughness_band_index(0.1), -20);  // 10 cycles/m
  EXPECT_EQ(roughness_band_index(0.04), -16);
  EXPECT_EQ(roughness_band_index(0.0315), -15);
  EXPECT_EQ(roughness_band_index(0.063), -18);
  EXPECT_EQ(roughness_band_index(0.4), -26);
  EXPECT_EQ(roughness_band_index(0.00315), -5);
  EXPECT_FALSE(roughness_band_index(0.045));  // between bands
  EXPECT_FALSE(roughness_band_index(-0.1));
  EXPECT_NEAR(roughness_band_wavelength(-20), 0.1, 1e-15);
  // Nominal labels (R10 series) of every ISO 3095 band, and beyond.
  for (const RoughnessBand& b : iso3095_limit_spectrum())
    EXPECT_NEAR(roughness_band_nominal_wavelength(*roughness_band_index(b.wavelength)), b.wavelength, 1e-15);
  EXPECT_NEAR(roughness_band_nominal_wavelength(3), 0.5e-3, 1e-18);  // 10^{-0.3} mm
  EXPECT_NEAR(roughness_band_nominal_wavelength(-30), 1.0, 1e-15);
}

TEST(Roughness, Iso3095LimitSpectrum) {
  const auto& s = iso3095_limit_spectrum();
  ASSERT_EQ(s.size(), 22u);
  EXPECT_DOUBLE_EQ(s.front().wavelength, 0.4);
  EXPECT_DOUBLE_EQ(s.front().level, 17.1);
  EXPECT_DOUBLE_EQ(s.back().wavelength, 0.00315);
  EXPECT_DOUBLE_EQ(s.back().level, -11.0);
  // Contiguous one-third-octave bands, k = −26 … −5.
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_EQ(roughness_band_index(s[i].wavelength), -26 + static_cast<int>(i));
  const auto levels = roughness_band_levels(s, 0, 0.00315, 0.4);
  EXPECT_EQ(levels.size(), 22u);
}

TEST(Roughness, BandLevelsInterpolateAndSelect) {
  const std::vector<RoughnessBand> table{{0.1, 10.0}, {0.05, 4.0}, {0.025, -2.0}};
  const auto lv = roughness_band_levels(table, 1.5, 0.025, 0.1);
  ASSERT_EQ(lv.size(), 7u);  // k = −20 … −14
  EXPECT_EQ(lv.front().first, -20);
  EXPECT_DOUBLE_EQ(lv[0].second, 11.5);
  EXPECT_DOUBLE_EQ(lv[1].second, 9.5);   // 0.08 m, interpolated in k
  EXPECT_DOUBLE_EQ(lv[3].second, 5.5);   // 0.05 m
  EXPECT_DOUBLE_EQ(lv[6].second, -0.5);  // 0.025 m
  const auto sub = roughness_band_levels(table, 0, 0.04, 0.063);
  ASSERT_EQ(sub.size(), 3u);
  EXPECT_EQ(sub.front().first, -18);
  EXPECT_THROW(roughness_band_levels(table, 0, 0.01, 0.1), raildyn::InputError);            // beyond the table
  EXPECT_THROW(roughness_band_levels({{0.045, 1.0}}, 0, 0.04, 0.05), raildyn::InputError);  // not a centre
  EXPECT_THROW(roughness_band_levels({{0.1, 1.0}, {0.1, 2.0}}, 0, 0.1, 0.1), raildyn::InputError);
}

TEST(Roughness, PhasesFromTheRawEngineOutput) {
  EXPECT_EQ(roughness_phase(0), 0.0);
  EXPECT_LT(roughness_phase(~std::uint64_t{0}), 2 * std::numbers::pi);
  EXPECT_NEAR(roughness_phase(std::uint64_t{1} << 63), std::numbers::pi, 1e-15);
  // The engine's sequence is fixed by the C++ standard ([rand.predef]).
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ull);
  // The first component's phase is the first output of mt19937_64(seed).
  const auto c = roughness_components({{-20, 0.0}}, 3, 42);
  std::mt19937_64 h(42);
  EXPECT_EQ(c[0].phase, roughness_phase(h()));
  EXPECT_EQ(c[1].phase, roughness_phase(h()));
}

TEST(Roughness, BandMeanSquareIsExact) {
  const auto c = roughness_components({{-20, 4.9}, {-16, -3.2}}, 10, 7);
  ASSERT_EQ(c.size(), 20u);
  for (int band = 0; band < 2; ++band) {
    double ms = 0;
    for (int i = 0; i < 10; ++i) ms += 0.5 * c[band * 10 + i].amplitude * c[band * 10 + i].amplitude;
    const double level = band == 0 ? 4.9 : -3.2;
    EXPECT_NEAR(10 * std::log10(ms / 1e-12), level, 1e-12);
  }
  // Wavenumbers spread inside the band edges f_m 10^{∓1/20}.
  const double fm = 10.0;
  for (int i = 0; i < 10; ++i) {
    EXPECT_GT(c[i].wavenumber, fm * std::pow(10.0, -0.05));
    EXPECT_LT(c[i].wavenumber, fm * std::pow(10.0, 0.05));
  }
}

TEST(Roughness, SameSeedSameProfileOtherSeedOtherProfile) {
  const auto lv = roughness_band_levels(iso3095_limit_spectrum(), 0, 0.01, 0.2);
  const Roughness a(roughness_components(lv, 20, 123), 0, 20, 0, 20);
  const Roughness b(roughness_components(lv, 20, 123), 0, 20, 0, 20);
  const Roughness c(roughness_components(lv, 20, 124), 0, 20, 0, 20);
  // The profile does not depend on the stretch tabulated.
  const Roughness d(roughness_components(lv, 20, 123), 0, 20, 5, 7);
  double diff = 0, rms = 0, shift = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = 5.0 + 2.0 * i / 20000;
    EXPECT_EQ(a.depth(x), b.depth(x));
    diff = std::max(diff, std::abs(a.depth(x) - c.depth(x)));
    shift = std::max(shift, std::abs(a.depth(x) - d.depth(x)));
    rms += a.depth(x) * a.depth(x);
  }
  rms = std::sqrt(rms / 20000);
  EXPECT_GT(diff, rms);  // another seed: a different profile
  // Same function of x whatever the stretch tabulated: the components are
  // identical; the values differ only by the interpolation error on the other grid.
  ASSERT_EQ(a.components().size(), d.components().size());
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    EXPECT_EQ(a.components()[i].phase, d.components()[i].phase);
    EXPECT_EQ(a.components()[i].amplitude, d.components()[i].amplitude);
  }
  EXPECT_LT(shift, 1e-5 * rms);
}

TEST(Roughness, OriginMovesTheProfileAlongTheRail) {
  // shift_roughness(origin): the moved sum at x is the original sum at x − origin,
  // for shifts much longer than the wavelengths (the reduction in cycles).
  const auto lv = roughness_band_levels(iso3095_limit_spectrum(), 0, 0.00315, 0.4);
  const auto base = roughness_components(lv, 20, 7);
  double rms = 0;
  for (int i = 0; i < 4000; ++i) rms += std::pow(roughness_sum(base, 1e-3 * i), 2);
  rms = std::sqrt(rms / 4000);
  for (const double origin : {0.65, -13.0, 1234.567}) {
    auto moved = base;
    shift_roughness(moved, origin);
    double err = 0;
    for (int i = 0; i < 4000; ++i) {
      const double x = 2.0 + 1e-3 * i;
      err = std::max(err, std::abs(roughness_sum(moved, x) - roughness_sum(base, x - origin)));
    }
    EXPECT_LT(err, 1e-10 * rms) << "origin " << origin;
    for (const RoughnessComponent& c : moved) {
      EXPECT_GE(c.phase, 0.0);
      EXPECT_LT(c.phase, 2 * std::numbers::pi);
    }
  }
  auto same = base;
  shift_roughness(same, 0.0);  // no origin: bit for bit
  for (std::size_t i = 0; i < base.size(); ++i) EXPECT_EQ(same[i].phase, base[i].phase);
  EXPECT_THROW(shift_roughness(same, std::numeric_limits<double>::infinity()), InputError);
}

TEST(Roughness, TabulationErrorIsWithinTheHermiteBound) {
  const auto lv = roughness_band_levels(iso3095_limit_spectrum(), 0, 0.00315, 0.4);
  const auto comps = roughness_components(lv, 20, 5);
  const Roughness r(comps, 0, 3, 0, 3);
  double f_max = 0, amp_sum = 0;
  for (const auto& c : comps) {
    f_max = std::max(f_max, c.wavenumber);
    amp_sum += c.amplitude;
  }
  const double h = r.grid_spacing();
  EXPECT_NEAR(h, std::min(1e-3, 1 / (16 * f_max)), 1e-18);
  EXPECT_LT(h, 0.2e-3);  // shortest band 3.15 mm
  const double bound = std::pow(2 * std::numbers::pi * f_max * h, 4) / 384 * amp_sum;
  double err = 0;
  for (int i = 0; i < 3000; ++i) {
    const double x = 0.5 + 2.0 * (i + 0.37) / 3000;
    err = std::max(err, std::abs(r.depth(x) - roughness_sum(comps, x)));
  }
  EXPECT_LT(err, bound);
  EXPECT_LT(bound, 1e-4 * amp_sum);
  EXPECT_EQ(r.depth(-0.1), 0.0);
  EXPECT_EQ(r.depth(3.1), 0.0);
}

TEST(Roughness, OneThirdOctaveAnalysisReproducesTheBandLevels) {
  // 40 m of ISO 3095 roughness, 0.2 m … 5 mm, sampled every 1 mm and analysed
  // by the FFT-band method of analysis/octave.hpp (spatial frequency in cycles/m).
  const auto lv = roughness_band_levels(iso3095_limit_spectrum(), 0, 0.005, 0.2);
  const Roughness r(roughness_components(lv, 20, 2024), 0, 40, 0, 40);
  const double dx = 1e-3;
  const int n = 40000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = r.depth((i + 0.5) * dx);
  double mean = 0;
  for (double v : x) mean += v / n;
  for (double& v : x) v -= mean;
  std::vector<analysis::ThirdOctaveBand> bands;
  for (const auto& [k, level] : lv) bands.push_back(analysis::third_octave_band(k));
  const auto spec = analysis::third_octave_levels(x, 1 / dx, bands, analysis::level_reference::roughness);
  ASSERT_EQ(spec.bands.size(), lv.size());
  double worst = 0;
  for (std::size_t i = 1; i + 1 < lv.size(); ++i) {  // away from the range edges
    const double d = spec.bands[i].level - lv[i].second;
    EXPECT_NEAR(spec.bands[i].level, lv[i].second, 0.5) << "band " << spec.bands[i].band.nominal << " cycles/m";
    worst = std::max(worst, std::abs(d));
  }
  std::cout << "[ roughness ] worst interior band deviation " << worst << " dB over " << lv.size() - 2 << " bands\n";
  // The edge bands lose part of their power to the neighbours outside the range: within 1.5 dB.
  EXPECT_NEAR(spec.bands.front().level, lv.front().second, 1.5);
  EXPECT_NEAR(spec.bands.back().level, lv.back().second, 1.5);
}

}  // namespace
}  // namespace raildyn
