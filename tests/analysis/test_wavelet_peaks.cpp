// Peaks of a power spectrum and characteristic frequencies of the local wavelet
// power spectrum (analysis/wavelet_peaks.hpp, docs/analysis.md §2).
//
// Closed forms: a level that is a parabola in (ln f, dB) is refined exactly; a
// pure tone's T&C power peaks at its frequency with (A²/2)(fs/f0)·C(6); the cone
// of influence flags the peaks below f_coi near the ends of a record.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/analysis/wavelet.hpp"
#include "raildyn/analysis/wavelet_peaks.hpp"

namespace raildyn::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

/// Power whose level 10 log10 P is a sum of parabolas in ln f (one per bump,
/// each cut off where it falls below the background −60 dB).
std::vector<double> bumps(const std::vector<double>& f, const std::vector<std::array<double, 3>>& b) {
  std::vector<double> p(f.size());
  for (std::size_t j = 0; j < f.size(); ++j) {
    double level = -60;
    for (const auto& [f0, top, curvature] : b) {
      const double u = std::log(f[j] / f0);
      level = std::max(level, top - curvature * u * u);
    }
    p[j] = std::pow(10.0, level / 10);
  }
  return p;
}

TEST(SpectrumPeaks, ParabolaInLogFrequencyIsRefinedExactly) {
  const std::vector<double> f = log_spaced_frequencies(10, 2000, 157);
  // Two bumps far enough apart that each one's three samples lie on its own parabola.
  const std::vector<double> p = bumps(f, {{47.3, 0.0, 400.0}, {812.0, 6.0, 300.0}});
  const auto peaks = spectrum_peaks(f, p);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].frequency, 47.3, 1e-9 * 47.3);
  EXPECT_NEAR(10 * std::log10(peaks[0].power), 0.0, 1e-9);
  EXPECT_NEAR(peaks[1].frequency, 812.0, 1e-9 * 812);
  EXPECT_NEAR(10 * std::log10(peaks[1].power), 6.0, 1e-9);
  // The sampled maximum is the grid point nearest (in ln f) to the true one.
  EXPECT_LT(std::abs(std::log(f[peaks[0].index] / 47.3)), 0.5 * std::log(f[1] / f[0]) + 1e-12);
  // Prominence: down to the −60 dB background on both sides.
  EXPECT_NEAR(peaks[0].prominence_dB, 10 * std::log10(p[peaks[0].index]) + 60, 1e-9);
  EXPECT_FALSE(peaks[0].in_coi);
}

TEST(SpectrumPeaks, ProminenceThresholdAndFrequencyRangeSelectPeaks) {
  const std::vector<double> f = log_spaced_frequencies(10, 2000, 301);
  // A shoulder at 100 Hz on the flank of a big bump at 130 Hz (it rises 1.8 dB
  // above the flank, so its prominence is < 1.8 dB), and a third bump at 1 kHz.
  std::vector<double> p = bumps(f, {{130.0, 20.0, 30.0}, {1000.0, 0.0, 200.0}});
  const double flank = 20.0 - 30.0 * std::pow(std::log(100.0 / 130), 2);
  const std::vector<double> shoulder = bumps(f, {{100.0, flank + 1.8, 2000.0}});
  for (std::size_t j = 0; j < f.size(); ++j) p[j] = std::max(p[j], shoulder[j]);
  const auto all = spectrum_peaks(f, p, {0.0});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_NEAR(all[0].frequency, 100.0, 0.01 * 100);
  EXPECT_GT(all[0].prominence_dB, 0.0);
  EXPECT_LT(all[0].prominence_dB, 1.8);
  const auto prominent = spectrum_peaks(f, p, {2.0});
  ASSERT_EQ(prominent.size(), 2u);
  EXPECT_NEAR(prominent[0].frequency, 130.0, 1e-6 * 130);
  EXPECT_NEAR(prominent[1].frequency, 1000.0, 1e-6 * 1000);
  const auto high = spectrum_peaks(f, p, {0.0, 500.0, 2000.0});
  ASSERT_EQ(high.size(), 1u);
  EXPECT_NEAR(high[0].frequency, 1000.0, 1e-6 * 1000);
}

TEST(SpectrumPeaks, EndsAndFlatSpectraAreNotPeaks) {
  const std::vector<double> f = log_spaced_frequencies(10, 1000, 50);
  std::vector<double> rising(f.size()), zero(f.size(), 0.0);
  for (std::size_t j = 0; j < f.size(); ++j) rising[j] = f[j];
  EXPECT_TRUE(spectrum_peaks(f, rising).empty());
  EXPECT_TRUE(spectrum_peaks(f, zero).empty());
}

TEST(SpectrumPeaks, RejectsInvalidInput) {
  const std::vector<double> f{10, 20, 30}, p{1, 2, 1};
  EXPECT_THROW(spectrum_peaks(f, std::vector<double>{1, 2}), raildyn::InputError);
  EXPECT_THROW(spectrum_peaks(std::vector<double>{10, 30, 20}, p), raildyn::InputError);
  EXPECT_THROW(spectrum_peaks(std::vector<double>{0, 20, 30}, p), raildyn::InputError);
  EXPECT_THROW(spectrum_peaks(f, std::vector<double>{1, -2, 1}), raildyn::InputError);
  EXPECT_THROW(spectrum_peaks(f, std::vector<double>{1, std::nan(""), 1}), raildyn::InputError);
  EXPECT_THROW(spectrum_peaks(f, p, {-1.0}), raildyn::InputError);
  EXPECT_THROW(spectrum_peaks(f, p, {1.0, 100.0, 50.0}), raildyn::InputError);
  try {
    spectrum_peaks(f, std::vector<double>{1, -2, 1});
  } catch (const raildyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("power[1] = -2"), std::string::npos) << e.what();
  }
}

TEST(CharacteristicFrequencies, TwoTonesGiveTwoPeaksAtTheirFrequenciesWithTheClosedFormPower) {
  // x = A1 cos(2π·50 t) + A2 cos(2π·400 t), 1 s at 10 kHz. At mid-record the T&C
  // power of each tone peaks at its frequency with (A²/2)(fs/f0)·C(6),
  // C(6) = 1.70420 (wavelet.hpp); the tones are 3 octaves apart, so neither
  // disturbs the other's peak (ψ̂ of one at the other's scale < e^{-70}).
  const double fs = 10000, a1 = 1.0, a2 = 4.0;
  std::vector<double> x(10000);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double t = static_cast<double>(n) / fs;
    x[n] = a1 * std::cos(2 * kPi * 50 * t) + a2 * std::cos(2 * kPi * 400 * t);
  }
  const std::vector<double> f = log_spaced_frequencies(20, 2000, 241);  // 1.93 % steps
  const CwtResult c = cwt(x, fs, f);
  const CharacteristicFrequencies cf = characteristic_frequencies(c, 0.5);
  EXPECT_DOUBLE_EQ(cf.time, 0.5);
  ASSERT_EQ(cf.peaks.size(), 2u);
  EXPECT_NEAR(cf.peaks[0].frequency, 50.0, 0.001 * 50);  // parabola refinement of the sampled peak
  EXPECT_NEAR(cf.peaks[1].frequency, 400.0, 0.001 * 400);
  const double c6 = 1.70420;
  EXPECT_NEAR(cf.peaks[0].power, a1 * a1 / 2 * fs / 50 * c6, 0.002 * a1 * a1 / 2 * fs / 50 * c6);
  EXPECT_NEAR(cf.peaks[1].power, a2 * a2 / 2 * fs / 400 * c6, 0.002 * a2 * a2 / 2 * fs / 400 * c6);
  EXPECT_EQ(cf.dominant, 1u);  // 16·(50/400) = 2 times the power of the 50 Hz tone
  EXPECT_FALSE(cf.peaks[0].in_coi);
  EXPECT_FALSE(cf.peaks[1].in_coi);
  EXPECT_EQ(cf.frequencies, f);
  ASSERT_EQ(cf.power.size(), f.size());
  EXPECT_EQ(cf.power, local_spectrum(c, 0.5));
}

TEST(CharacteristicFrequencies, PeaksBelowTheConeOfInfluenceFrequencyAreFlagged) {
  // 10 ms from the start, f_coi = √2/((λ/s)·0.01 s) = 136.9 Hz: the 50 Hz tone's
  // peak is edge-affected, the 400 Hz tone's is not.
  const double fs = 10000;
  std::vector<double> x(4000);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double t = static_cast<double>(n) / fs;
    x[n] = std::cos(2 * kPi * 50 * t) + std::cos(2 * kPi * 400 * t);
  }
  const CwtResult c = cwt(x, fs, log_spaced_frequencies(20, 2000, 121));
  const CharacteristicFrequencies cf = characteristic_frequencies(c, 0.01, {0.5});
  EXPECT_NEAR(cf.coi_frequency, std::numbers::sqrt2 / (morlet_fourier_factor() * 0.01), 1e-9);
  for (const SpectrumPeak& p : cf.peaks) EXPECT_EQ(p.in_coi, p.frequency < cf.coi_frequency) << p.frequency;
  bool has400 = false;
  for (const SpectrumPeak& p : cf.peaks)
    if (std::abs(p.frequency - 400) < 10) has400 = !p.in_coi;
  EXPECT_TRUE(has400);
  EXPECT_THROW(characteristic_frequencies(c, 0.5), raildyn::InputError);
  const std::vector<double> descending{400, 100, 50};
  EXPECT_THROW(characteristic_frequencies(cwt(x, fs, descending), 0.2), raildyn::InputError);
}

TEST(CharacteristicFrequencies, StreamingFormEqualsTheStoredTransform) {
  // A decaying 700 Hz burst on a 40 Hz ripple (like an impact on a sleeper-passing
  // ripple), three times: the streamed local spectra equal the stored ones.
  const double fs = 10000;
  std::vector<double> x(2500);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double t = static_cast<double>(n) / fs, u = t - 0.12;
    x[n] = 0.3 * std::cos(2 * kPi * 40 * t) + (u > 0 ? std::exp(-u / 0.002) * std::sin(2 * kPi * 700 * u) : 0.0);
  }
  const std::vector<double> f = log_spaced_frequencies(20, 2000, 200), times{0.0, 0.121, 0.2};
  const CwtResult c = cwt(x, fs, f);
  const auto streamed = characteristic_frequencies(x, fs, f, times);
  ASSERT_EQ(streamed.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const CharacteristicFrequencies stored = characteristic_frequencies(c, times[k]);
    EXPECT_DOUBLE_EQ(streamed[k].time, stored.time);
    EXPECT_DOUBLE_EQ(streamed[k].coi_frequency, stored.coi_frequency);
    for (std::size_t j = 0; j < f.size(); ++j)
      EXPECT_NEAR(streamed[k].power[j], stored.power[j], 1e-12 * stored.power[j] + 1e-300) << k << " " << j;
    ASSERT_EQ(streamed[k].peaks.size(), stored.peaks.size()) << k;
    for (std::size_t i = 0; i < stored.peaks.size(); ++i)
      EXPECT_NEAR(streamed[k].peaks[i].frequency, stored.peaks[i].frequency, 1e-9 * stored.peaks[i].frequency);
    EXPECT_EQ(streamed[k].dominant, stored.dominant);
  }
  // At 0.121 s both the 40 Hz ripple and the burst near 700 Hz are peaks.
  const CharacteristicFrequencies& mid = streamed[1];
  ASSERT_GE(mid.peaks.size(), 2u);
  EXPECT_NEAR(mid.peaks.front().frequency, 40, 0.03 * 40);
  bool burst = false;
  for (const SpectrumPeak& p : mid.peaks) burst = burst || std::abs(p.frequency - 700) < 0.1 * 700;
  EXPECT_TRUE(burst);
  EXPECT_THROW(characteristic_frequencies(x, fs, f, std::vector<double>{0.3}), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn::analysis
