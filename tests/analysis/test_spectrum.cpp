// Tests of spectrum.hpp: windows, amplitude spectrum, Welch PSD (closed forms,
// white-noise statistics, and scipy.signal.welch fixtures).
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "raildyn/analysis/spectrum.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;
using raildyn::testing::white_noise;

constexpr double kPi = std::numbers::pi;

std::vector<double> sinusoid(std::size_t n, double fs, double amplitude, double f, double phase) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = amplitude * std::cos(2 * kPi * f * static_cast<double>(i) / fs + phase);
  return x;
}

// ---------------------------------------------------------------- windows --

TEST(SpectralWindow, NamesRoundTripAndUnknownNameListsTheValidOnes) {
  for (Window w : {Window::rectangular, Window::hann, Window::hamming, Window::blackman})
    EXPECT_EQ(parse_window(to_string(w)), w);
  EXPECT_EQ(message_of([] { parse_window("hanning"); }),
            "unknown window 'hanning' (valid: rectangular, hann, hamming, blackman)");
  EXPECT_EQ(parse_detrend("constant"), Detrend::mean);
  EXPECT_EQ(parse_detrend("linear"), Detrend::linear);
  EXPECT_EQ(message_of([] { parse_detrend("quadratic"); }),
            "unknown detrend 'quadratic' (valid: none, mean, constant, linear)");
  EXPECT_EQ(parse_psd_scaling("spectrum"), PsdScaling::spectrum);
  EXPECT_THROW(parse_psd_scaling("Density"), raildyn::InputError);
}

TEST(SpectralWindow, PeriodicAndSymmetricValuesMatchTheClosedForms) {
  const auto hp = window_values(Window::hann, 4);  // 0.5 − 0.5 cos(2πn/4)
  const std::vector<double> hp_ref{0.0, 0.5, 1.0, 0.5};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(hp[i], hp_ref[i], 1e-15);
  const auto hs = window_values(Window::hann, 5, false);  // 0.5 − 0.5 cos(2πn/4), n = 0..4
  const std::vector<double> hs_ref{0.0, 0.5, 1.0, 0.5, 0.0};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(hs[i], hs_ref[i], 1e-15);
  const auto hm = window_values(Window::hamming, 8);
  EXPECT_NEAR(hm[0], 0.08, 1e-15);
  EXPECT_NEAR(hm[4], 1.0, 1e-15);
  EXPECT_NEAR(hm[2], 0.54, 1e-15);
  const auto bl = window_values(Window::blackman, 7, false);
  EXPECT_NEAR(bl[0], 0.0, 1e-15);
  EXPECT_NEAR(bl[3], 1.0, 1e-15);
  EXPECT_NEAR(bl[1], 0.42 - 0.5 * std::cos(2 * kPi / 6) + 0.08 * std::cos(4 * kPi / 6), 1e-15);
  for (double v : window_values(Window::rectangular, 3)) EXPECT_EQ(v, 1.0);
  EXPECT_EQ(window_values(Window::hann, 1, false), std::vector<double>{1.0});
  EXPECT_EQ(message_of([] { window_values(Window::hann, 0); }), "window_values: length 0 must be >= 1");
}

// ------------------------------------------------------ amplitude spectrum --

TEST(AmplitudeSpectrum, SinusoidOnABinShowsItsAmplitudeAndPhaseForEveryWindow) {
  const double fs = 512.0, A = 2.5, phi = 0.7;
  const std::size_t n = 1024, k = 100;  // f = 50 Hz, 100 periods
  const auto x = sinusoid(n, fs, A, k * fs / n, phi);
  for (Window w : {Window::rectangular, Window::hann, Window::hamming, Window::blackman}) {
    SCOPED_TRACE(std::string(to_string(w)));
    const AmplitudeSpectrum s = amplitude_spectrum(x, fs, w);
    ASSERT_EQ(s.frequency.size(), n / 2 + 1);
    EXPECT_DOUBLE_EQ(s.resolution, 0.5);
    EXPECT_DOUBLE_EQ(s.frequency[k], 50.0);
    EXPECT_NEAR(s.magnitude[k], A, 1e-12);
    EXPECT_NEAR(s.phase[k], phi, 1e-12);
    EXPECT_NEAR(s.magnitude[k + 5], 0.0, 1e-12);
  }
  // Rectangular: nothing in any other bin.
  const AmplitudeSpectrum r = amplitude_spectrum(x, fs);
  for (std::size_t i = 0; i < r.magnitude.size(); ++i)
    if (i != k) {
      EXPECT_LT(r.magnitude[i], 1e-12) << "bin " << i;
    }
}

TEST(AmplitudeSpectrum, DcAndNyquistBinsAreNotDoubled) {
  const std::size_t n = 64;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 1.5 + 0.25 * (i % 2 == 0 ? 1.0 : -1.0);  // mean + Nyquist
  const AmplitudeSpectrum s = amplitude_spectrum(x, 100.0);
  EXPECT_NEAR(s.amplitude[0].real(), 1.5, 1e-14);
  EXPECT_NEAR(s.magnitude[n / 2], 0.25, 1e-14);
  EXPECT_DOUBLE_EQ(s.frequency[n / 2], 50.0);
}

TEST(AmplitudeSpectrum, ParsevalHoldsForTheRectangularWindowEvenAndOddLengths) {
  for (std::size_t n : {1000u, 999u}) {
    const auto x = white_noise(n, 1.3, 7 + n);
    double ms = 0;
    for (double v : x) ms += v * v / static_cast<double>(n);
    const AmplitudeSpectrum s = amplitude_spectrum(x, 1.0);
    double sum = 0;
    for (std::size_t k = 0; k < s.magnitude.size(); ++k) {
      const bool single = k == 0 || (n % 2 == 0 && k == n / 2);
      sum += single ? s.magnitude[k] * s.magnitude[k] : 0.5 * s.magnitude[k] * s.magnitude[k];
    }
    EXPECT_NEAR(sum, ms, 1e-12 * ms) << "n = " << n;
    const auto p = power_spectrum(x);  // same sum, per bin
    double sp = 0;
    for (double v : p) sp += v;
    EXPECT_NEAR(sp, ms, 1e-12 * ms);
  }
}

TEST(AmplitudeSpectrum, RejectsEmptySignalAndBadRate) {
  EXPECT_EQ(message_of([] { amplitude_spectrum({}, 1.0); }), "amplitude_spectrum: signal is empty (need >= 1 sample)");
  const std::vector<double> x{1, 2, 3};
  EXPECT_EQ(message_of([&] { amplitude_spectrum(x, 0.0); }),
            "amplitude_spectrum: sample rate fs = 0 must be finite and > 0 [Hz]");
  EXPECT_THROW(amplitude_spectrum(x, std::nan("")), raildyn::InputError);
  EXPECT_THROW(power_spectrum({}), raildyn::InputError);
}

// ------------------------------------------------------------- Welch PSD --

TEST(WelchPsd, SinusoidPeaksAtItsFrequencyAndIntegratesToItsMeanSquare) {
  const double fs = 1000.0, A = 3.0, f0 = 125.0;  // f0 on a bin of the 256-point segments (Δf = 3.90625 Hz)
  const auto x = sinusoid(20000, fs, A, f0, 0.3);
  WelchOptions opt;
  opt.segment_length = 256;
  const Psd p = welch_psd(x, fs, opt);
  ASSERT_EQ(p.value.size(), 129u);
  EXPECT_EQ(p.overlap, 128u);
  EXPECT_EQ(p.segments, (20000u - 128u) / 128u);
  EXPECT_DOUBLE_EQ(p.resolution, fs / 256);
  const auto imax = static_cast<std::size_t>(std::max_element(p.value.begin(), p.value.end()) - p.value.begin());
  EXPECT_DOUBLE_EQ(p.frequency[imax], f0);
  const double integral = integrate_psd(p.frequency, p.value, 0.0, fs / 2);
  EXPECT_NEAR(integral, A * A / 2, 0.01 * A * A / 2);
  double sum = 0;
  for (double v : p.value) sum += v * p.resolution;
  EXPECT_NEAR(sum, A * A / 2, 1e-9 * A * A / 2);  // on a bin, every segment holds exactly A²/2
  EXPECT_NEAR(p.enbw, 1.5 * fs / 256, 1e-12);     // hann: ENBW = 1.5 bins

  opt.scaling = PsdScaling::spectrum;  // power spectrum: the peak bin holds A²/2
  const Psd s = welch_psd(x, fs, opt);
  EXPECT_EQ(s.scaling, PsdScaling::spectrum);
  EXPECT_NEAR(s.value[imax], A * A / 2, 1e-9);
}

// Flatness tolerance: each Welch bin is an average of K = 2047 hann segments
// overlapping by 50 %; its normalised standard deviation is
// sqrt((1 + 2 ρ²)/K) with ρ = 0.167 the hann overlap correlation at 50 %
// (Welch 1967; Harris 1978), i.e. 2.27 %. Every bin k = 2 … 510 must be within
// 12 % (5.3 σ; for 509 Gaussian bins the largest excursion is ≈ 3.3 σ) and
// their mean within 1 % (its σ ≈ 0.15 %, allowing for the correlation of
// adjacent hann bins). Bins 0 and 1 are biased by the per-segment mean
// removal: the windowed mean takes W_k²/(L Σw²) of their expectation, i.e.
// P_0 = (1/6)·2σ²/fs and P_1 = (5/6)·2σ²/fs for hann (W_0 = L/2, W_1 = −L/4,
// Σw² = 3L/8; P_0 is not doubled).

TEST(WelchPsd, WhiteNoiseIsFlatAtTwoSigmaSquaredOverFs) {
  const double fs = 2048.0, sigma = 0.8;
  const auto x = white_noise(std::size_t{1} << 20, sigma, 42);
  WelchOptions opt;
  opt.segment_length = 1024;
  const Psd p = welch_psd(x, fs, opt);
  ASSERT_EQ(p.segments, 2047u);
  const double expected = 2 * sigma * sigma / fs;
  double mean = 0, worst = 0;
  for (std::size_t k = 2; k + 1 < p.value.size(); ++k) {
    mean += p.value[k];
    worst = std::max(worst, std::abs(p.value[k] / expected - 1));
  }
  mean /= static_cast<double>(p.value.size() - 3);
  EXPECT_LT(worst, 0.12);
  EXPECT_NEAR(mean / expected, 1.0, 0.01);
  EXPECT_NEAR(p.value[1] / expected, 5.0 / 6.0, 0.1);
  EXPECT_NEAR(p.value[0] / expected, 1.0 / 6.0, 0.03);  // a χ²-like average of K terms: σ ≈ 0.004
  // ∫ PSD df = σ² (the trapezoid halves the DC and Nyquist bins: a 1/512 effect).
  EXPECT_NEAR(integrate_psd(p.frequency, p.value, 0, fs / 2), sigma * sigma, 0.01 * sigma * sigma);
}

TEST(WelchPsd, OverlapMayBeGivenInSamplesOrAsAFraction) {
  const auto x = white_noise(5000, 1.0, 3);
  WelchOptions a;
  a.segment_length = 200;
  a.overlap_fraction = 0.75;
  WelchOptions b = a;
  b.overlap_samples = 150;
  b.overlap_fraction = 0.1;  // ignored
  const Psd pa = welch_psd(x, 10.0, a), pb = welch_psd(x, 10.0, b);
  EXPECT_EQ(pa.overlap, 150u);
  EXPECT_EQ(pa.segments, (5000u - 150u) / 50u);
  EXPECT_EQ(pa.value, pb.value);
  WelchOptions c = a;
  c.overlap_fraction = 0.29;  // 0.29·100 = 28.999999999999996 in binary
  c.segment_length = 100;
  EXPECT_EQ(welch_psd(x, 10.0, c).overlap, 29u);
}

TEST(WelchPsd, RejectsBadArgumentsWithMessagesNamingThem) {
  const auto x = white_noise(1000, 1.0, 1);
  auto with = [&](auto change) {
    WelchOptions o;
    change(o);
    return message_of([&] { welch_psd(x, 100.0, o); });
  };
  EXPECT_EQ(with([](WelchOptions& o) { o.segment_length = 0; }), "welch_psd: segment length 0 must be >= 2");
  EXPECT_EQ(with([](WelchOptions& o) { o.segment_length = 1001; }),
            "welch_psd: segment length 1001 must be <= the signal length 1000");
  EXPECT_EQ(with([](WelchOptions& o) { o.overlap_samples = 256; }),
            "welch_psd: overlap 256 samples must be < the segment length 256");
  EXPECT_EQ(with([](WelchOptions& o) { o.overlap_fraction = 1.0; }), "welch_psd: overlap fraction 1 must be in [0, 1)");
  EXPECT_EQ(with([](WelchOptions& o) { o.overlap_fraction = -0.1; }),
            "welch_psd: overlap fraction -0.1 must be in [0, 1)");
  EXPECT_EQ(with([](WelchOptions& o) { o.fft_length = 128; }),
            "welch_psd: FFT length 128 must be >= the segment length 256");
  EXPECT_EQ(message_of([&] { welch_psd(x, -1.0); }), "welch_psd: sample rate fs = -1 must be finite and > 0 [Hz]");
}

// ---------------------------------------------------------- scipy fixtures --

std::string fixture(const std::string& name) { return RAILDYN_SOURCE_DIR "/tests/analysis/fixtures/" + name; }

/// "# key=value key=value ..." → map.
std::map<std::string, std::string> header_fields(const std::string& line) {
  std::map<std::string, std::string> m;
  std::istringstream in(line.substr(1));
  std::string token;
  while (in >> token)
    if (const auto eq = token.find('='); eq != std::string::npos) m[token.substr(0, eq)] = token.substr(eq + 1);
  return m;
}

struct Signal {
  double fs = 0;
  std::vector<double> x;
};

Signal read_signal() {
  std::ifstream in(fixture("spectrum_signal.csv"));
  EXPECT_TRUE(in) << "missing fixture spectrum_signal.csv";
  std::string line;
  std::getline(in, line);
  const auto h = header_fields(line);
  Signal s;
  s.fs = std::stod(h.at("fs"));
  while (std::getline(in, line))
    if (!line.empty()) s.x.push_back(std::stod(line));
  EXPECT_EQ(s.x.size(), std::stoul(h.at("n")));
  return s;
}

class WelchMatchesScipy : public ::testing::TestWithParam<std::string> {};

TEST_P(WelchMatchesScipy, ToTenDigits) {
  static const Signal sig = read_signal();
  std::ifstream in(fixture("spectrum_welch_" + GetParam() + ".csv"));
  ASSERT_TRUE(in) << "missing fixture for " << GetParam();
  std::string line;
  std::getline(in, line);
  const auto h = header_fields(line);
  std::getline(in, line);  // column names
  std::vector<double> f_ref, p_ref;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    f_ref.push_back(std::stod(line.substr(0, comma)));
    p_ref.push_back(std::stod(line.substr(comma + 1)));
  }
  WelchOptions opt;
  opt.window = parse_window(h.at("window"));
  opt.segment_length = std::stoul(h.at("nperseg"));
  opt.overlap_samples = std::stoul(h.at("noverlap"));
  opt.fft_length = std::stoul(h.at("nfft"));
  opt.detrend = parse_detrend(h.at("detrend"));
  opt.scaling = parse_psd_scaling(h.at("scaling"));
  const Psd p = welch_psd(sig.x, sig.fs, opt);
  ASSERT_EQ(p.value.size(), p_ref.size());
  // Relative error per bin; bins that are rounding noise in scipy too (below
  // 1e-12 of the peak: the DC bin of a mean-removed rectangular segment) are
  // compared absolutely against 1e-12 of the peak.
  const double floor = 1e-12 * *std::max_element(p_ref.begin(), p_ref.end());
  double worst = 0;
  for (std::size_t k = 0; k < p_ref.size(); ++k) {
    EXPECT_NEAR(p.frequency[k], f_ref[k], 1e-12 * sig.fs);
    if (std::abs(p_ref[k]) < floor)
      EXPECT_LT(std::abs(p.value[k]), floor) << "bin " << k;
    else
      worst = std::max(worst, std::abs(p.value[k] - p_ref[k]) / std::abs(p_ref[k]));
  }
  EXPECT_LT(worst, 1e-10) << "largest relative deviation from scipy";
  RecordProperty("max_relative_deviation", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Fixtures, WelchMatchesScipy,
                         ::testing::Values("hann_none", "hann_constant", "hann_linear", "hamming_none",
                                           "hamming_constant", "hamming_linear", "hann_spectrum", "hann_overlap75",
                                           "hann_nfft512", "blackman_odd", "rectangular"),
                         [](const auto& info) { return info.param; });

// ----------------------------------------------------------- integrate_psd --

TEST(IntegratePsd, IsExactForPiecewiseLinearDensitiesWithInterpolatedEdges) {
  std::vector<double> f, s;
  for (int i = 0; i <= 100; ++i) {
    f.push_back(0.5 * i);
    s.push_back(2.0 + 0.3 * f.back());  // S = 2 + 0.3 f
  }
  auto exact = [](double a, double b) { return 2.0 * (b - a) + 0.15 * (b * b - a * a); };
  EXPECT_NEAR(integrate_psd(f, s, 3.2, 41.7), exact(3.2, 41.7), 1e-12);
  EXPECT_NEAR(integrate_psd(f, s, 3.2, 3.4), exact(3.2, 3.4), 1e-12);  // inside one interval
  EXPECT_NEAR(integrate_psd(f, s, 0.0, 50.0), exact(0.0, 50.0), 1e-11);
  EXPECT_EQ(integrate_psd(f, s, 7.0, 7.0), 0.0);
  EXPECT_EQ(message_of([&] { integrate_psd(f, s, -1.0, 10.0); }),
            "integrate_psd: band [-1, 10] Hz must satisfy f_lo <= f_hi and lie inside the spectrum [0, 50] Hz");
  EXPECT_THROW(integrate_psd(f, s, 10.0, 60.0), raildyn::InputError);
  EXPECT_THROW(integrate_psd(f, s, 10.0, 5.0), raildyn::InputError);
  std::vector<double> shorter(s.begin(), s.end() - 1);
  EXPECT_THROW(integrate_psd(f, shorter, 1.0, 2.0), raildyn::InputError);
  f[10] = f[9];
  EXPECT_THROW(integrate_psd(f, s, 1.0, 2.0), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn::analysis
