// Impact indicators and dB comparison of spectra (src/raildyn/analysis/indicators.hpp),
// checked on a synthetic contact force whose indicators are known by construction.

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "raildyn/analysis/indicators.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::expect_throw_with;

constexpr double pi = std::numbers::pi;
constexpr double fs = 40e3;        // [Hz], dt = 25 µs
constexpr double dt = 1 / fs;      // [s]
constexpr double ps = 100e3;       // quasi-static level [N]
constexpr std::size_t i_on = 800;  // onset sample, t_on = 0.02 s
constexpr double t_on = i_on * dt;

/// Synthetic wheel–rail force, by sample j = i − i_on after the onset:
///   before the onset       P_s ± 200 N (alternating ripple, median exactly P_s)
///   j ∈ [0, 20)            P1 pulse: P_s + 150 kN·sin(πj/20)        (0.5 ms, peak 250 kN at j = 10)
///   j ∈ [20, 40]           unloading ramp P_s → 0                   (0.5 → 1.0 ms)
///   j ∈ (40, 60)           0: loss of contact                        (1.0 → 1.5 ms)
///   j ∈ [60, 80)           reloading ramp 0 → P_s                   (1.5 → 2.0 ms)
///   j ∈ [80, 480)          P2 lobe: P_s + 40 kN·sin(π(j − 80)/400)  (2 → 12 ms, 50 Hz half-sine, peak at 7 ms)
///   afterwards             P_s
/// (a jump between 20 ms and the end is avoided: everything is continuous).
std::vector<double> synthetic_force(std::size_t n = 2400) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i < i_on) {
      x[i] = ps + (i % 2 == 0 ? 200.0 : -200.0);
      continue;
    }
    const double j = static_cast<double>(i - i_on);
    if (j < 20)
      x[i] = ps + 150e3 * std::sin(pi * j / 20);
    else if (j <= 40)
      x[i] = ps * (40 - j) / 20;
    else if (j < 60)
      x[i] = 0.0;
    else if (j < 80)
      x[i] = ps * (j - 60) / 20;
    else if (j < 480)
      x[i] = ps + 40e3 * std::sin(pi * (j - 80) / 400);
    else
      x[i] = ps;
  }
  return x;
}

TEST(ImpactIndicators, SyntheticForceGivesTheConstructedValues) {
  const auto x = synthetic_force();
  const ImpactIndicators r = impact_indicators(x, fs);

  EXPECT_EQ(r.static_source, StaticLevelSource::pre_onset_median);
  EXPECT_DOUBLE_EQ(r.static_level, ps);
  EXPECT_DOUBLE_EQ(r.max_value, 250e3);
  EXPECT_NEAR(r.t_max, t_on + 10 * dt, 1e-12);
  EXPECT_DOUBLE_EQ(r.min_value, 0.0);
  EXPECT_NEAR(r.t_min, t_on + 40 * dt, 1e-12);  // first zero sample
  EXPECT_DOUBLE_EQ(r.impact_factor, 2.5);
  EXPECT_DOUBLE_EQ(r.max_loading_pct, 150.0);
  EXPECT_DOUBLE_EQ(r.max_unloading_pct, 100.0);

  // Onset: first crossing of P_s(1 + 5 %) on the rising pulse, sin(πτ/0.5 ms) = 1/30 → τ = 5.3 µs
  // (linear interpolation between the samples at τ = 0 and 25 µs gives 5.33 µs).
  ASSERT_TRUE(r.impact_detected);
  EXPECT_NEAR(r.t_onset, t_on + 0.5e-3 * std::asin(1.0 / 30) / pi, 0.1e-6);

  EXPECT_DOUBLE_EQ(r.p1, 250e3);
  EXPECT_NEAR(r.t_p1, t_on + 0.25e-3, 1e-12);
  // P2: the 50 Hz lobe, peak P_s + 40 kN at 7 ms after the onset. The 200 Hz zero-phase low-pass
  // keeps its height within 1 %; the ringing of the filter's impulse response excited by the
  // contact-loss dip (−100 N·s at 1.25 ms) moves the filtered peak by < 1 ms.
  EXPECT_NEAR(r.p2, 140e3, 0.01 * 140e3);
  EXPECT_NEAR(r.t_p2, t_on + 7e-3, 1e-3);

  // Contact loss: exactly 1.0 … 1.5 ms (piecewise linear, the ramps reach 0 on samples).
  EXPECT_NEAR(r.contact_loss_duration, 0.5e-3, 1e-12);
  EXPECT_EQ(r.contact_loss_episodes, 1u);
  EXPECT_NEAR(r.t_contact_loss_start, t_on + 1e-3, 1e-12);

  // End of forced vibration: the P1 pulse comes back within ±5 % of P_s at sin(πτ/0.5 ms) = 1/30
  // on its falling side, τ = 0.5 ms·(1 − asin(1/30)/π) = 0.4947 ms (interpolation error ~ 20 ns).
  EXPECT_NEAR(r.t_forced_end, t_on + 0.5e-3 * (1 - std::asin(1.0 / 30) / pi), 0.05e-6);
  // End of free vibration: the P2 lobe enters ±5 % for good at sin(π(τ − 2 ms)/10 ms) = 1/8, falling side.
  EXPECT_NEAR(r.t_free_end, t_on + 2e-3 + 10e-3 * (1 - std::asin(1.0 / 8) / pi), 0.05e-6);
}

TEST(ImpactIndicators, GivenStaticLevelOnsetAndExcitationDurationAreUsed) {
  const auto x = synthetic_force();
  ImpactOptions o;
  o.static_level = 125e3;
  o.onset_time = t_on;
  o.excitation_duration = 2e-3;
  o.contact_loss_threshold = 10e3;
  const ImpactIndicators r = impact_indicators(x, fs, o);
  EXPECT_EQ(r.static_source, StaticLevelSource::given);
  EXPECT_DOUBLE_EQ(r.static_level, 125e3);
  EXPECT_DOUBLE_EQ(r.impact_factor, 2.0);
  EXPECT_DOUBLE_EQ(r.max_loading_pct, 100.0);
  EXPECT_DOUBLE_EQ(r.max_unloading_pct, 100.0);
  EXPECT_DOUBLE_EQ(r.t_onset, t_on);
  EXPECT_NEAR(r.t_forced_end, t_on + 2e-3, 1e-12);
  // P ≤ 10 kN from the ramp-down sample j = 38 to the ramp-up sample j = 62: 24 samples.
  EXPECT_NEAR(r.contact_loss_duration, 24 * dt, 1e-12);
  EXPECT_NEAR(r.t_contact_loss_start, t_on + 38 * dt, 1e-12);
  // Against 125 kN ± 5 % the record never settles (it ends at 100 kN): no end of free vibration.
  EXPECT_TRUE(std::isnan(r.t_free_end));
}

TEST(ImpactIndicators, StaticLevelFromAWindowIsItsMedian) {
  auto x = synthetic_force();
  for (std::size_t i = 0; i < 100; ++i) x[i] = 90e3 + i;  // 0 … 2.475 ms: median of 90000 … 90099 = 90049.5
  ImpactOptions o;
  o.static_window_begin = 0.0;
  o.static_window_end = 99 * dt;
  o.t0 = 0.0;
  const ImpactIndicators r = impact_indicators(x, fs, o);
  EXPECT_EQ(r.static_source, StaticLevelSource::window_median);
  EXPECT_DOUBLE_EQ(r.static_level, 90049.5);
  EXPECT_DOUBLE_EQ(r.impact_factor, 250e3 / 90049.5);
}

TEST(ImpactIndicators, TimesFollowTheTimeOfTheFirstSample) {
  const auto x = synthetic_force();
  ImpactOptions o;
  o.t0 = 3.0;  // seed 001: the wheel reaches the defect at 3 s
  const ImpactIndicators r = impact_indicators(x, fs, o);
  EXPECT_NEAR(r.t_p1, 3.0 + t_on + 0.25e-3, 1e-9);
  EXPECT_NEAR(r.t_contact_loss_start, 3.0 + t_on + 1e-3, 1e-9);
}

TEST(ImpactIndicators, NoImpactOnAQuietSignal) {
  std::vector<double> x(1600);  // two periods of 50 Hz: the median is the mean level
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 66.2e3 * (1 + 0.01 * std::sin(2 * pi * 50 * i / fs));
  const ImpactIndicators r = impact_indicators(x, fs);
  EXPECT_FALSE(r.impact_detected);
  EXPECT_NEAR(r.static_level, 66.2e3, 0.001 * 66.2e3);
  EXPECT_NEAR(r.max_loading_pct, 1.0, 0.05);
  EXPECT_TRUE(std::isnan(r.t_onset));
  EXPECT_TRUE(std::isnan(r.p1));
  EXPECT_TRUE(std::isnan(r.p2));
  EXPECT_TRUE(std::isnan(r.t_free_end));
  EXPECT_EQ(r.contact_loss_duration, 0.0);
  EXPECT_EQ(r.contact_loss_episodes, 0u);
}

TEST(ImpactIndicators, InvalidInputIsRejectedWithTheValidRange) {
  const auto x = synthetic_force();
  ImpactOptions o;
  o.onset_threshold = 0;
  expect_throw_with([&] { impact_indicators(x, fs, o); }, "impact_indicators: onset_threshold = 0 must be in (0, 1)");
  o = {};
  o.static_level = -5;
  expect_throw_with([&] { impact_indicators(x, fs, o); }, "impact_indicators: static_level = -5 must be > 0");
  o = {};
  o.onset_time = 0.0;
  expect_throw_with([&] { impact_indicators(x, fs, o); }, "no sample before the onset at t = 0 s");
  o = {};
  o.onset_time = 1.0;
  expect_throw_with([&] { impact_indicators(x, fs, o); }, "onset_time = 1 s must be within the record [0, 0.059975] s");
  o = {};
  o.static_window_begin = 0.0;
  expect_throw_with([&] { impact_indicators(x, fs, o); }, "give both or neither");
  o = {};
  o.p2_cutoff_Hz = 30e3;
  expect_throw_with([&] { impact_indicators(x, fs, o); },
                    "impact_indicators: p2_cutoff_Hz = 30000 Hz must be in (0, fs/2 = 20000 Hz)");
  o = {};
  o.p2_window = 1e-3;
  expect_throw_with([&] { impact_indicators(x, fs, o); }, "p2_window = 0.001 s must be > p1_window = 0.002 s");
  expect_throw_with([&] { impact_indicators(std::vector<double>{}, fs); }, "impact_indicators: empty signal");
  expect_throw_with([&] { impact_indicators(x, 0.0); }, "sampling rate fs = 0 Hz must be finite and > 0");
}

TEST(DurationAtOrBelow, InterpolatesTheCrossings) {
  // Linear 1 → −1 → 1 over 4 intervals of 1 s: at or below 0 for the middle 2 s.
  const std::vector<double> x{1, 0, -1, 0, 1};
  EXPECT_NEAR(duration_at_or_below(x, 1.0, 0.0), 2.0, 1e-15);
  EXPECT_NEAR(duration_at_or_below(x, 1.0, 0.5), 3.0, 1e-15);
  EXPECT_NEAR(duration_at_or_below(x, 2.0, -2.0), 0.0, 1e-15);
  EXPECT_NEAR(duration_at_or_below(x, 2.0, 5.0), 2.0, 1e-15);  // whole record at fs = 2 Hz
}

// --- dB comparison ---------------------------------------------------------------------------

TEST(SpectrumComparison, DifferencesInDecibels) {
  const std::vector<double> a{2.0, 10.0, 1.0}, b{1.0, 1.0, 1.0};
  const auto p = spectrum_difference_dB(a, b, SpectrumQuantity::power);
  EXPECT_NEAR(p[0], 3.0103, 1e-4);
  EXPECT_NEAR(p[1], 10.0, 1e-12);
  EXPECT_NEAR(p[2], 0.0, 1e-15);
  const auto q = spectrum_difference_dB(a, b, SpectrumQuantity::amplitude);
  EXPECT_NEAR(q[0], 6.0206, 1e-4);
  EXPECT_NEAR(q[1], 20.0, 1e-12);
  const auto l = spectrum_difference_dB(std::vector<double>{80.0, 70.5}, std::vector<double>{77.0, 71.0});
  EXPECT_DOUBLE_EQ(l[0], 3.0);
  EXPECT_DOUBLE_EQ(l[1], -0.5);
  expect_throw_with(
      [&] {
        spectrum_difference_dB(std::vector<double>{1.0, 0.0}, std::vector<double>{1.0, 1.0}, SpectrumQuantity::power);
      },
      "spectrum_difference_dB: band 1: values 0 and 1 must be finite and > 0 for a power quantity");
  expect_throw_with([&] { spectrum_difference_dB(a, std::vector<double>{1.0}); }, "spectra have 3 and 1 bands");
}

TEST(SpectrumComparison, ToleranceCheckListsTheFailingBands) {
  BandValues a{{63, 125, 250, 500, 1000}, {80, 80, 80, 80, 80}};
  BandValues b{{63, 125, 250, 500, 1000}, {80, 77.5, 83.5, 77, 75}};  // a − b = 0, 2.5, −3.5, 3, 5
  const auto c = compare_spectra(a, b, 3.0);
  ASSERT_EQ(c.difference_dB.size(), 5u);
  EXPECT_DOUBLE_EQ(c.difference_dB[2], -3.5);
  EXPECT_EQ(c.failing, (std::vector<std::size_t>{2, 4}));  // exactly 3 dB passes
  EXPECT_DOUBLE_EQ(c.max_abs_difference_dB, 5.0);
  EXPECT_FALSE(c.pass);
  EXPECT_TRUE(compare_spectra(a, b, 5.0).pass);
  EXPECT_EQ(compare_spectra(a, b, 1.0).failing, (std::vector<std::size_t>{1, 2, 3, 4}));
  // Linear amplitudes: a factor √2 in amplitude is 3.01 dB.
  BandValues ua{{100, 200}, {std::sqrt(2.0), 1.0}}, ub{{100, 200}, {1.0, 1.0}};
  const auto cu = compare_spectra(ua, ub, 3.0, SpectrumQuantity::amplitude);
  EXPECT_EQ(cu.failing, (std::vector<std::size_t>{0}));
  EXPECT_NEAR(cu.difference_dB[0], 3.0103, 1e-4);

  BandValues shifted{{63, 125, 250, 500, 1250}, {80, 80, 80, 80, 80}};
  expect_throw_with([&] { compare_spectra(a, shifted); },
                    "compare_spectra: band 4: centre 1000 Hz of a differs from centre 1250 Hz of b");
  expect_throw_with([&] { compare_spectra(a, b, -1.0); }, "compare_spectra: tolerance -1 dB must be finite and >= 0");
}

TEST(SpectrumComparison, ThirdOctaveResultsAreComparedByLevel) {
  BandSpectrum a, b;
  a.reference = b.reference = 1e-6;
  for (int k : {-3, 0, 3}) {
    BandLevel la;
    la.band = third_octave_band(k);
    la.level = 60.0 + k;
    a.bands.push_back(la);
    BandLevel lb = la;
    lb.level = 60.0 + k + (k == 3 ? 4.0 : 1.0);
    b.bands.push_back(lb);
  }
  const auto c = compare_spectra(a, b, 3.0);
  EXPECT_EQ(c.failing, (std::vector<std::size_t>{2}));
  EXPECT_NEAR(c.difference_dB[0], -1.0, 1e-12);
  EXPECT_NEAR(c.centre_Hz[1], 1000.0, 1e-9);
  b.reference = 1e-9;
  expect_throw_with([&] { compare_spectra(a, b); }, "expected the same reference");
}

}  // namespace
}  // namespace raildyn::analysis

namespace raildyn::analysis {
namespace {

TEST(Indicators, RejectsAZeroMeanSignalWithoutAStaticLevel) {
  std::vector<double> a(2000);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::sin(0.05 * static_cast<double>(i));  // an acceleration
  try {
    impact_indicators(a, 1e4);
    FAIL() << "expected raildyn::InputError";
  } catch (const raildyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no positive quasi-static level"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace raildyn::analysis
