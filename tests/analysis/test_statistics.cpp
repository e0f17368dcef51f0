// Tests of statistics.hpp: closed forms, numpy percentiles, windowed
// statistics against direct per-window evaluation.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "raildyn/analysis/statistics.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;

std::vector<double> uniform_noise(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = u(rng);
  return x;
}

TEST(SignalStatistics, RmsOfASinusoidOverWholePeriodsIsAmplitudeOverRootTwo) {
  const double A = 4.0;
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1.0 + A * std::sin(2 * std::numbers::pi * 7 * i / 1000.0);
  EXPECT_NEAR(mean(x), 1.0, 1e-14);
  EXPECT_NEAR(rms(x), std::sqrt(1.0 + A * A / 2), 1e-13);  // the mean is not removed
  const std::vector<double> c{-2.0, -2.0, -2.0};
  EXPECT_DOUBLE_EQ(rms(c), 2.0);
}

TEST(SignalStatistics, ExtremesReportValueIndexAndTime) {
  const std::vector<double> x{0.5, -3.0, 2.0, 2.5, -1.0, 2.5};
  const Extremes e = extremes(x, 100.0, 10.0);
  EXPECT_EQ(e.max.value, 2.5);
  EXPECT_EQ(e.max.index, 3u);  // first of the ties
  EXPECT_DOUBLE_EQ(e.max.time, 10.03);
  EXPECT_EQ(e.min.value, -3.0);
  EXPECT_EQ(e.min.index, 1u);
  EXPECT_DOUBLE_EQ(e.min.time, 10.01);
  EXPECT_EQ(e.abs_max.value, 3.0);
  EXPECT_EQ(e.abs_max.index, 1u);
  EXPECT_EQ(peak(x), 3.0);
}

TEST(SignalStatistics, PercentilesMatchNumpyLinearInterpolation) {
  // numpy 1.24.2: a = [3.5, -1.25, 7.0, 2.0, 0.5, 9.75, -4.0];
  // np.percentile(a, [0, 10, 25, 33.3, 50, 75, 90, 99, 100]).
  const std::vector<double> a{3.5, -1.25, 7.0, 2.0, 0.5, 9.75, -4.0};
  const std::vector<double> q{0, 10, 25, 33.3, 50, 75, 90, 99, 100};
  const std::vector<double> numpy{
      -4.0, -2.3499999999999996, -0.375, 0.4964999999999996, 2.0, 5.25, 8.100000000000001, 9.584999999999999, 9.75};
  const auto p = percentiles(a, q);
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_DOUBLE_EQ(p[i], numpy[i]) << "q = " << q[i];
    EXPECT_DOUBLE_EQ(percentile(a, q[i]), numpy[i]) << "q = " << q[i];
  }
  const std::vector<double> one{5.0};
  EXPECT_EQ(percentile(one, 37.0), 5.0);
}

TEST(SignalStatistics, RejectsEmptyInputNanAndBadPercentile) {
  const std::vector<double> none;
  EXPECT_EQ(message_of([&] { rms(none); }), "rms: signal is empty (need >= 1 sample)");
  EXPECT_THROW(mean(none), raildyn::InputError);
  EXPECT_THROW(peak(none), raildyn::InputError);
  EXPECT_THROW(extremes(none, 1.0), raildyn::InputError);
  const std::vector<double> x{1.0, 2.0, 3.0};
  EXPECT_EQ(message_of([&] { percentile(x, 101.0); }), "percentile: q = 101 must be in [0, 100]");
  EXPECT_THROW(percentile(x, -0.5), raildyn::InputError);
  const std::vector<double> qs{50.0, std::nan("")};
  EXPECT_THROW(percentiles(x, qs), raildyn::InputError);
  const std::vector<double> with_nan{1.0, std::nan(""), 3.0};
  EXPECT_EQ(message_of([&] { percentile(with_nan, 50.0); }), "percentile: x[1] is NaN");
  EXPECT_THROW(extremes(with_nan, 1.0), raildyn::InputError);
  EXPECT_TRUE(std::isnan(rms(with_nan)));
  EXPECT_EQ(message_of([&] { extremes(x, 0.0); }), "extremes: sample rate fs = 0 must be finite and > 0 [Hz]");
}

// ------------------------------------------------------------- windowed --

TEST(WindowedStatistics, RmsOfAConstantIsThatConstantAtWindowCentres) {
  const double fs = 100.0;
  const std::vector<double> x(1050, -0.75);
  const WindowedSeries s = windowed_rms(x, fs, {.duration = 1.0, .hop = 0.25, .start_time = 2.0});
  EXPECT_EQ(s.window_samples, 100u);
  EXPECT_EQ(s.hop_samples, 25u);
  ASSERT_EQ(s.value.size(), 1u + (1050u - 100u) / 25u);  // 39 complete windows
  for (double v : s.value) EXPECT_NEAR(v, 0.75, 1e-15);
  EXPECT_DOUBLE_EQ(s.time.front(), 2.0 + 49.5 / fs);  // centre of samples 0..99
  EXPECT_DOUBLE_EQ(s.time[1] - s.time[0], 0.25);
  EXPECT_DOUBLE_EQ(s.time.back(), 2.0 + (38 * 25 + 49.5) / fs);
}

TEST(WindowedStatistics, AgreeWithDirectEvaluationForHopsShorterEqualAndLongerThanTheWindow) {
  const double fs = 1000.0;
  const auto x = uniform_noise(5003, 11);
  for (double hop : {0.001, 0.013, 0.05, 0.05001, 0.123}) {
    SCOPED_TRACE("hop " + std::to_string(hop));
    const RunningWindow w{.duration = 0.05, .hop = hop};
    const WindowedSeries r = windowed_rms(x, fs, w), p = windowed_peak(x, fs, w);
    const std::size_t L = r.window_samples, H = r.hop_samples;
    ASSERT_EQ(L, 50u);
    ASSERT_EQ(r.value.size(), 1 + (x.size() - L) / H);
    ASSERT_EQ(p.value.size(), r.value.size());
    for (std::size_t j = 0; j < r.value.size(); ++j) {
      double ss = 0, mx = 0;
      for (std::size_t i = j * H; i < j * H + L; ++i) {
        ss += x[i] * x[i];
        mx = std::max(mx, std::abs(x[i]));
      }
      EXPECT_NEAR(r.value[j], std::sqrt(ss / L), 1e-14) << "window " << j;
      EXPECT_EQ(p.value[j], mx) << "window " << j;
    }
  }
}

TEST(WindowedStatistics, QuietWindowsAfterALoudOneKeepFullRelativeAccuracy) {
  std::vector<double> x(400, 1e-3);
  for (std::size_t i = 0; i < 100; ++i) x[i] = 1e8;
  const WindowedSeries s = windowed_rms(x, 1.0, {.duration = 50.0, .hop = 1.0});
  ASSERT_EQ(s.value.size(), 351u);
  EXPECT_DOUBLE_EQ(s.value[0], 1e8);
  for (std::size_t j = 100; j < s.value.size(); ++j) EXPECT_NEAR(s.value[j], 1e-3, 1e-17) << "window " << j;
}

TEST(WindowedStatistics, RejectsWindowsThatDoNotFitOrRoundToZeroSamples) {
  const std::vector<double> x(100, 1.0);
  EXPECT_EQ(message_of([&] { windowed_rms(x, 10.0, {.duration = 11.0, .hop = 1.0}); }),
            "windowed_rms: window duration 11 s = 110 samples exceeds the signal length 100 samples");
  EXPECT_EQ(message_of([&] { windowed_rms(x, 10.0, {.duration = 0.04, .hop = 1.0}); }),
            "windowed_rms: window duration 0.04 s is 0 samples at fs = 10 Hz; must be >= 1 sample");
  EXPECT_EQ(message_of([&] { windowed_peak(x, 10.0, {.duration = 1.0, .hop = 0.0}); }),
            "windowed_peak: hop 0 s must be finite and > 0");
  EXPECT_THROW(windowed_rms(x, 10.0, {.duration = 1.0, .hop = 0.01}), raildyn::InputError);
  EXPECT_THROW(windowed_rms(x, -10.0, {}), raildyn::InputError);
  std::vector<double> y = x;
  y[50] = std::nan("");
  EXPECT_THROW(windowed_peak(y, 10.0, {}), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn::analysis
