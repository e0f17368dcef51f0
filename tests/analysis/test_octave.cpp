// Tests of octave.hpp: IEC 61260-1 band geometry, band levels of tones and
// white noise by the FFT-band method, and the PSD route against it.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "raildyn/analysis/octave.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;
using raildyn::testing::white_noise;

std::vector<double> tone(std::size_t n, double fs, double rms_value, double f) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = std::sqrt(2.0) * rms_value * std::sin(2 * std::numbers::pi * f * static_cast<double>(i) / fs);
  return x;
}

// ------------------------------------------------------------ geometry --

TEST(ThirdOctaveBands, CentresAndEdgesFollowIec61260Base10) {
  const ThirdOctaveBand b = third_octave_band(0);
  EXPECT_EQ(b.centre, 1000.0);
  EXPECT_NEAR(b.lower, 891.2509381337456, 1e-10);
  EXPECT_NEAR(b.upper, 1122.0184543019636, 1e-10);
  const ThirdOctaveBand c = third_octave_band(-17);
  EXPECT_NEAR(c.centre, 19.952623149688797, 1e-12);
  EXPECT_EQ(c.nominal, 20.0);
  const auto bands = third_octave_bands(20, 20000);
  ASSERT_EQ(bands.size(), 31u);
  EXPECT_EQ(bands.front().index, -17);
  EXPECT_EQ(bands.back().index, 13);
  for (std::size_t i = 0; i + 1 < bands.size(); ++i) {
    EXPECT_NEAR(bands[i].upper, bands[i + 1].lower, 1e-12 * bands[i].upper);  // contiguous
    EXPECT_NEAR(bands[i].upper / bands[i].lower, std::pow(10.0, 0.1), 1e-14);
    EXPECT_NEAR(bands[i + 1].centre / bands[i].centre, std::pow(10.0, 0.1), 1e-14);
  }
}

TEST(ThirdOctaveBands, NominalLabelsAreTheIso266Series) {
  const std::vector<std::string> expected{"0.8",  "1",    "1.25", "1.6",  "2",    "2.5",   "3.15",  "4",     "5",
                                          "6.3",  "8",    "10",   "12.5", "16",   "20",    "25",    "31.5",  "40",
                                          "50",   "63",   "80",   "100",  "125",  "160",   "200",   "250",   "315",
                                          "400",  "500",  "630",  "800",  "1000", "1250",  "1600",  "2000",  "2500",
                                          "3150", "4000", "5000", "6300", "8000", "10000", "12500", "16000", "20000"};
  const auto bands = third_octave_bands(0.8, 20000);
  ASSERT_EQ(bands.size(), expected.size());
  for (std::size_t i = 0; i < bands.size(); ++i) {
    EXPECT_EQ(nominal_label(bands[i]), expected[i]);
    EXPECT_NEAR(bands[i].nominal / bands[i].centre, 1.0, 0.013);  // labels are within 1.3 % of f_m
  }
  EXPECT_TRUE(third_octave_bands(1010, 1200).empty());
  EXPECT_EQ(third_octave_bands(1000, 1000).size(), 1u);
}

TEST(ThirdOctaveBands, RejectsBadRangesAndNames) {
  EXPECT_EQ(message_of([] { third_octave_bands(0, 100); }), "third_octave_bands: f_min = 0 Hz must be finite and > 0");
  EXPECT_EQ(message_of([] { third_octave_bands(100, 50); }),
            "third_octave_bands: f_max = 50 Hz must be finite and >= f_min = 100 Hz");
  EXPECT_THROW(third_octave_bands(1e-40, 1), raildyn::InputError);
  EXPECT_THROW(third_octave_band(301), raildyn::InputError);
  EXPECT_EQ(parse_bin_split("whole"), BinSplit::whole);
  EXPECT_EQ(to_string(BinSplit::proportional), "proportional");
  EXPECT_EQ(message_of([] { parse_bin_split("fractional"); }),
            "unknown bin split 'fractional' (valid: proportional, whole)");
}

// -------------------------------------------------------------- levels --

TEST(ThirdOctaveLevels, PureToneAt1kHzIsExactlyItsRmsLevelInThe1kHzBandOnly) {
  const double fs = 8192.0, a = 0.35, ref = level_reference::acceleration;  // [m/s²], dB re 1e-6 m/s²
  const auto x = tone(16384, fs, a, 1000.0);                                // Δf = 0.5 Hz, on a bin
  const auto bands = third_octave_bands(25, 3150);
  for (BinSplit split : {BinSplit::proportional, BinSplit::whole}) {
    SCOPED_TRACE(std::string(to_string(split)));
    const BandSpectrum s = third_octave_levels(x, fs, bands, ref, split);
    ASSERT_EQ(s.bands.size(), bands.size());
    const double expected = 20 * std::log10(a / ref);  // 110.88 dB
    for (const BandLevel& b : s.bands) {
      if (b.band.index == 0) {
        EXPECT_NEAR(b.level, expected, 1e-9);
        EXPECT_NEAR(b.mean_square, a * a, 1e-13);
      } else {
        EXPECT_LT(b.level, expected - 150.0) << "band " << nominal_label(b.band);
      }
    }
    EXPECT_NEAR(s.overall_level, expected, 1e-9);
    EXPECT_EQ(s.reference, ref);
  }
}

TEST(ThirdOctaveLevels, ABinStraddlingABandEdgeIsSharedProportionallyOrGivenWhole) {
  const double fs = 8192.0, a = 2.0;
  const auto x = tone(8192, fs, a, 1122.0);  // Δf = 1 Hz; bin 1122 spans [1121.5, 1122.5), edge at 1122.018
  const auto bands = third_octave_bands(1000, 1250);
  const double edge = bands[0].upper;
  const BandSpectrum p = third_octave_levels(x, fs, bands, 1.0);
  EXPECT_NEAR(p.bands[0].mean_square, a * a * (edge - 1121.5), 1e-12);
  EXPECT_NEAR(p.bands[1].mean_square, a * a * (1122.5 - edge), 1e-12);
  EXPECT_NEAR(p.overall_mean_square, a * a, 1e-12);
  const BandSpectrum w = third_octave_levels(x, fs, bands, 1.0, BinSplit::whole);
  EXPECT_NEAR(w.bands[0].mean_square, a * a, 1e-12);  // 1122 < 1122.018
  EXPECT_LT(w.bands[1].mean_square, 1e-20);
}

// Tolerances. N = 2^21 samples at fs = 10 kHz (T = 209.7 s); the 100 Hz band
// (bandwidth 23.2 Hz) holds M = 4857 periodogram bins, each an independent
// exponential variate, so its level has a standard deviation of
// 4.34/sqrt(M) = 0.062 dB; higher bands have more bins. Absolute levels are
// checked to 0.25 dB (4 σ of the worst band), each band-to-band step to
// 1 ± 0.35 dB (4 σ of a difference), and the least-squares slope over the
// 16 bands to 1 ± 0.03 dB/band (its σ is ≈ 0.005 dB/band).
TEST(ThirdOctaveLevels, WhiteNoiseRisesOneDecibelPerBandAtTheTheoreticalLevel) {
  const double fs = 10000.0, sigma = 0.5, ref = 1e-6;
  const auto x = white_noise(std::size_t{1} << 21, sigma, 2024);
  const auto bands = third_octave_bands(100, 3150);
  ASSERT_EQ(bands.size(), 16u);
  const BandSpectrum s = third_octave_levels(x, fs, bands, ref);
  const double psd = 2 * sigma * sigma / fs;  // one-sided [unit²/Hz]
  double sk = 0, sl = 0, skk = 0, skl = 0;
  for (std::size_t i = 0; i < s.bands.size(); ++i) {
    const BandLevel& b = s.bands[i];
    EXPECT_NEAR(b.level, level_dB(psd * (b.band.upper - b.band.lower), ref), 0.25) << nominal_label(b.band);
    if (i > 0) {
      EXPECT_NEAR(b.level - s.bands[i - 1].level, 1.0, 0.35) << nominal_label(b.band);
    }
    const double k = b.band.index;
    sk += k;
    sl += b.level;
    skk += k * k;
    skl += k * b.level;
  }
  const double m = static_cast<double>(s.bands.size());
  const double slope = (m * skl - sk * sl) / (m * skk - sk * sk);
  EXPECT_NEAR(slope, 1.0, 0.03);
  EXPECT_GT(s.bands.front().bins, 4800.0);
}

// The Welch PSD (hann, 8192-sample segments, Δf = 1.22 Hz, 511 segments) and
// the full-record periodogram estimate the band power of the same record;
// their difference is far smaller than either's sampling error (observed:
// ≤ 0.02 dB from 50 Hz, where a band holds ≥ 9 Welch bins). Asserted: 0.1 dB
// in every band from 50 Hz to 3.15 kHz (tighter than the required 0.2 dB).
TEST(ThirdOctaveLevels, PsdRouteAgreesWithTimeSignalRouteForWhiteNoise) {
  const double fs = 10000.0, sigma = 0.5, ref = 1e-6;
  const auto x = white_noise(std::size_t{1} << 21, sigma, 99);
  const auto bands = third_octave_bands(50, 3150);
  WelchOptions opt;
  opt.segment_length = 8192;
  const Psd psd = welch_psd(x, fs, opt);
  const BandSpectrum from_psd = third_octave_levels_from_psd(psd, bands, ref);
  const BandSpectrum from_time = third_octave_levels(x, fs, bands, ref);
  ASSERT_EQ(from_psd.bands.size(), from_time.bands.size());
  for (std::size_t i = 0; i < bands.size(); ++i)
    EXPECT_NEAR(from_psd.bands[i].level, from_time.bands[i].level, 0.1) << nominal_label(bands[i]);
  EXPECT_NEAR(from_psd.overall_level, from_time.overall_level, 0.02);
}

TEST(ThirdOctaveLevels, PsdRouteIntegratesFlatAndSlopedDensitiesExactly) {
  std::vector<double> f, flat, sloped;
  for (int i = 0; i <= 5000; ++i) {
    f.push_back(i);
    flat.push_back(3e-4);
    sloped.push_back(2e-7 * i);
  }
  const auto bands = third_octave_bands(50, 4000);
  const BandSpectrum a = third_octave_levels_from_psd(f, flat, bands, 1e-3);
  const BandSpectrum b = third_octave_levels_from_psd(f, sloped, bands, 1e-3);
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const double lo = bands[i].lower, hi = bands[i].upper;
    EXPECT_NEAR(a.bands[i].mean_square, 3e-4 * (hi - lo), 1e-12 * 3e-4 * hi);
    EXPECT_NEAR(b.bands[i].mean_square, 1e-7 * (hi * hi - lo * lo), 1e-12 * 1e-7 * hi * hi);
    EXPECT_NEAR(a.bands[i].level, 10 * std::log10(3e-4 * (hi - lo) / 1e-6), 1e-9);
    EXPECT_NEAR(a.bands[i].bins, hi - lo, 1e-9);
  }
  double total = 0;
  for (const BandLevel& l : a.bands) total += l.mean_square;
  EXPECT_NEAR(a.overall_mean_square, total, 1e-15);
  EXPECT_NEAR(a.overall_mean_square, 3e-4 * (bands.back().upper - bands.front().lower), 1e-10);
}

TEST(ThirdOctaveLevels, RejectsBandsOutsideTheSpectrumAndBadReferences) {
  const auto x = white_noise(1000, 1.0, 5);
  const auto bands = third_octave_bands(100, 500);
  EXPECT_EQ(message_of([&] { third_octave_levels(x, 1000.0, bands, 1.0); }),
            "third_octave_levels: band 500 Hz (upper edge 562.341 Hz) exceeds the Nyquist frequency fs/2 = 500 Hz");
  EXPECT_EQ(message_of([&] { third_octave_levels(x, 2000.0, bands, 0.0); }),
            "third_octave_levels: reference 0 must be finite and > 0 (in the signal's SI unit)");
  EXPECT_THROW(third_octave_levels(x, 2000.0, {}, 1.0), raildyn::InputError);
  EXPECT_THROW(third_octave_levels(std::vector<double>{1.0}, 2000.0, bands, 1.0), raildyn::InputError);
  WelchOptions opt;
  opt.scaling = PsdScaling::spectrum;
  const Psd spectrum = welch_psd(x, 2000.0, opt);
  EXPECT_EQ(message_of([&] { third_octave_levels_from_psd(spectrum, bands, 1.0); }),
            "third_octave_levels_from_psd: PSD scaling 'spectrum' must be 'density' [unit²/Hz]");
  const Psd density = welch_psd(x, 800.0, {});  // fs/2 = 400 Hz < upper edge of the 500 Hz band
  EXPECT_THROW(third_octave_levels_from_psd(density, bands, 1.0), raildyn::InputError);
  EXPECT_EQ(level_dB(0.0, 1.0), -std::numeric_limits<double>::infinity());
  EXPECT_NEAR(level_dB(1e-8, 1e-6), 40.0, 1e-12);
  EXPECT_THROW(level_dB(-1.0, 1.0), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn::analysis
