// Butterworth SOS design and filtering (src/raildyn/analysis/filter.hpp):
// closed-form magnitude of the bilinear Butterworth, −3 dB at the edges, roll-off,
// zero-phase behaviour, SciPy 1.10.1 fixtures (tests/analysis/fixtures/make_filter_fixtures.py)
// and the seed-002 Fig. 13 "maximum of the low-pass-filtered force vs cut-off".

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "raildyn/analysis/filter.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::expect_throw_with;

constexpr double pi = std::numbers::pi;

double gain_dB(const Sos& sos, double f, double fs) {
  return 20 * std::log10(std::abs(frequency_response(sos, f, fs)));
}

/// Exact |H|² of a digital Butterworth designed by the pre-warped bilinear transform:
/// 1/(1 + r^{2N}) with r = the prototype frequency of f (tan mapping).
double butterworth_power(double r, int order) { return 1.0 / (1.0 + std::pow(r, 2 * order)); }
double warp(double f, double fs) { return std::tan(pi * f / fs); }

TEST(Butterworth, LowAndHighPassAreMinus3dBAtTheCutOffForOrders1To8) {
  const double fs = 10000;
  for (int n = 1; n <= 8; ++n)
    for (double fc : {100.0, 1234.5, 4000.0}) {  // exact at any fc: the cut-off is pre-warped
      EXPECT_NEAR(gain_dB(butterworth_lowpass(n, fc, fs), fc, fs), -3.0103, 5e-5) << "N = " << n << ", fc = " << fc;
      EXPECT_NEAR(gain_dB(butterworth_highpass(n, fc, fs), fc, fs), -10 * std::log10(2.0), 1e-9)
          << "N = " << n << ", fc = " << fc;
      EXPECT_NEAR(std::abs(frequency_response(butterworth_lowpass(n, fc, fs), fc, fs)), std::sqrt(0.5), 1e-12);
    }
}

TEST(Butterworth, MagnitudeIsTheClosedFormOfTheBilinearButterworth) {
  const double fs = 2000, fc = 150;
  for (int n = 1; n <= 8; ++n) {
    const Sos lp = butterworth_lowpass(n, fc, fs), hp = butterworth_highpass(n, fc, fs);
    EXPECT_EQ(lp.sections.size(), static_cast<std::size_t>((n + 1) / 2));
    for (double f : {0.0, 10.0, 75.0, 149.0, 151.0, 300.0, 700.0, 990.0}) {
      const double r = warp(f, fs) / warp(fc, fs);
      EXPECT_NEAR(std::norm(frequency_response(lp, f, fs)), butterworth_power(r, n), 1e-12) << n << " " << f;
      if (f > 0) {
        EXPECT_NEAR(std::norm(frequency_response(hp, f, fs)), butterworth_power(1 / r, n), 1e-12) << n << " " << f;
      }
    }
    EXPECT_NEAR(std::abs(frequency_response(lp, 0, fs)), 1.0, 1e-13);       // unit DC gain
    EXPECT_NEAR(std::abs(frequency_response(hp, fs / 2, fs)), 1.0, 1e-13);  // unit Nyquist gain
  }
}

TEST(Butterworth, RollOffIs20NdBPerDecadeFarFromTheCutOff) {
  // fc ≪ fs/2, so that the bilinear warping is negligible up to 100·fc:
  // tan(πf/fs)/tan(πfc/fs) = 100.03 at f = 100 fc, a 0.0026·N dB effect.
  const double fs = 100e3;
  for (int n = 1; n <= 8; ++n) {
    const double fc = 10;
    const Sos lp = butterworth_lowpass(n, fc, fs);
    const double g10 = gain_dB(lp, 10 * fc, fs), g100 = gain_dB(lp, 100 * fc, fs);
    // −10 log10(1 + 10^{2N}) = −20 N − 0.043 dB for N = 1 (not yet asymptotic), plus warping.
    EXPECT_NEAR(g10, -20.0 * n, 0.05) << n;
    EXPECT_NEAR(g100, -40.0 * n, 0.03 * n) << n;
    EXPECT_NEAR(g100 - g10, -20.0 * n, 0.05 + 0.03 * n) << n;
    const double fh = 1000;
    const Sos hp = butterworth_highpass(n, fh, fs);
    const double h10 = gain_dB(hp, fh / 10, fs), h100 = gain_dB(hp, fh / 100, fs);
    EXPECT_NEAR(h10, -20.0 * n, 0.05 + 0.03 * n) << n;
    EXPECT_NEAR(h100 - h10, -20.0 * n, 0.05 + 0.03 * n) << n;
  }
}

TEST(Butterworth, BandPassIsMinus3dBAtBothEdgesAndHasNPolesPerEdge) {
  const double fs = 10000;
  for (int n = 1; n <= 6; ++n)
    for (auto [f1, f2] : {std::pair{200.0, 800.0}, std::pair{20.0, 3000.0}, std::pair{950.0, 1050.0}}) {
      const Sos bp = butterworth_bandpass(n, f1, f2, fs);
      EXPECT_EQ(bp.sections.size(), static_cast<std::size_t>(n));  // 2N poles
      EXPECT_NEAR(gain_dB(bp, f1, fs), -10 * std::log10(2.0), 1e-9) << n << " " << f1;
      EXPECT_NEAR(gain_dB(bp, f2, fs), -10 * std::log10(2.0), 1e-9) << n << " " << f2;
      // Closed form: prototype frequency r = (Ω² − Ω1Ω2) / (Ω (Ω2 − Ω1)), Ω = tan(π f / fs).
      const double w1 = warp(f1, fs), w2 = warp(f2, fs);
      for (double f : {5.0, f1 / 2, std::sqrt(f1 * f2), (f1 + f2) / 2, f2 * 1.5, 4900.0}) {
        const double w = warp(f, fs), r = (w * w - w1 * w2) / (w * (w2 - w1));
        EXPECT_NEAR(std::norm(frequency_response(bp, f, fs)), butterworth_power(r, n), 1e-12) << n << " " << f;
      }
      const double f0 = fs / pi * std::atan(std::sqrt(w1 * w2));  // the (warped) geometric centre
      EXPECT_NEAR(std::abs(frequency_response(bp, f0, fs)), 1.0, 1e-12);
    }
  // Skirts at 20·N dB/decade far below f1 and far above f2 (r ∝ 1/f and ∝ f there).
  // fs = 1e8 Hz keeps the warping below 0.01 dB at 1 MHz.
  const Sos bp = butterworth_bandpass(3, 1000, 2000, 1e8);
  EXPECT_NEAR(gain_dB(bp, 1, 1e8) - gain_dB(bp, 10, 1e8), -60.0, 0.01);
  EXPECT_NEAR(gain_dB(bp, 1e6, 1e8) - gain_dB(bp, 1e5, 1e8), -60.0, 0.02);
}

TEST(Butterworth, InvalidArgumentsAreRejectedWithTheValidRange) {
  expect_throw_with([] { butterworth_lowpass(4, 6000, 10000); },
                    "butterworth_lowpass: cut-off 6000 Hz must be in (0, fs/2 = 5000 Hz)");
  expect_throw_with([] { butterworth_highpass(4, 0, 10000); },
                    "butterworth_highpass: cut-off 0 Hz must be in (0, fs/2");
  expect_throw_with([] { butterworth_lowpass(0, 100, 10000); }, "butterworth_lowpass: order 0 must be >= 1");
  expect_throw_with([] { butterworth_lowpass(2, 100, -1); }, "sampling rate fs = -1 Hz must be finite and > 0");
  expect_throw_with([] { butterworth_bandpass(2, 800, 200, 10000); },
                    "butterworth_bandpass: lower edge f1 = 800 Hz must be < upper edge f2 = 200 Hz");
  expect_throw_with([] { butterworth_bandpass(2, 200, 5000, 10000); },
                    "butterworth_bandpass: upper edge f2 = 5000 Hz must be in (0, fs/2 = 5000 Hz)");
  Sos bad = butterworth_lowpass(2, 100, 1000);
  bad.sections[0][3] = 2.0;
  expect_throw_with([&] { sosfilt(bad, std::vector<double>{1.0}); }, "sosfilt: section 0 has a0 = 2, expected 1");
  expect_throw_with([] { sosfilt(Sos{}, std::vector<double>{1.0}); }, "sosfilt: sos has no section");
  const Sos lp4 = butterworth_lowpass(4, 100, 1000);
  expect_throw_with([&] { sosfiltfilt(lp4, std::vector<double>(15, 1.0)); },
                    "sosfiltfilt: signal length 15 must be > padlen = 15");
  const std::vector<std::array<double, 2>> zi(1);
  expect_throw_with([&] { sosfilt(lp4, std::vector<double>{1.0}, zi); },
                    "sosfilt: initial state zi has 1 sections, expected 2");
}

TEST(Sosfilt, PadLengthIsSciPysDefault) {
  // 3·(2·sections + 1 − min(#b2 = 0, #a2 = 0)): order 4 → 15, order 5 (one first-order factor) → 18.
  EXPECT_EQ(sosfiltfilt_padlen(butterworth_lowpass(4, 100, 1000)), 15u);
  EXPECT_EQ(sosfiltfilt_padlen(butterworth_lowpass(5, 100, 1000)), 18u);
  EXPECT_EQ(sosfiltfilt_padlen(butterworth_lowpass(1, 100, 1000)), 6u);
  EXPECT_EQ(sosfiltfilt_padlen(butterworth_bandpass(3, 100, 200, 1000)), 21u);
}

TEST(Sosfilt, SteadyStateInitialConditionGivesNoTransient) {
  const double fs = 1000;
  for (const Sos& sos : {butterworth_lowpass(5, 50, fs), butterworth_lowpass(4, 300, fs)}) {
    auto zi = sosfilt_zi(sos);
    for (auto& s : zi) s = {s[0] * 7.5, s[1] * 7.5};
    const auto y = sosfilt(sos, std::vector<double>(200, 7.5), zi);
    for (double v : y) EXPECT_NEAR(v, 7.5, 1e-12);
  }
  // High-pass: constant input is removed entirely.
  const auto y = sosfiltfilt(butterworth_highpass(3, 20, fs), std::vector<double>(100, 3.0));
  for (double v : y) EXPECT_NEAR(v, 0.0, 1e-12);
}

// --- zero phase ------------------------------------------------------------------------------

TEST(Sosfiltfilt, IntroducesNoDelayForASmoothPulse) {
  const double fs = 1000;
  const std::size_t n = 1000;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::exp(-0.5 * std::pow((i / fs - 0.4) / 0.01, 2));
  const Sos sos = butterworth_lowpass(4, 30, fs);
  auto xcorr_peak_lag = [&](const std::vector<double>& y) {
    int best = 0;
    double best_v = -1e300;
    for (int lag = -50; lag <= 50; ++lag) {
      double s = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const long j = static_cast<long>(i) + lag;
        if (j >= 0 && j < static_cast<long>(n)) s += x[i] * y[static_cast<std::size_t>(j)];
      }
      if (s > best_v) best_v = s, best = lag;
    }
    return best;
  };
  const auto y0 = sosfiltfilt(sos, x);
  EXPECT_EQ(xcorr_peak_lag(y0), 0);
  EXPECT_EQ(std::max_element(y0.begin(), y0.end()) - y0.begin(), 400);
  // The causal filter delays the pulse by about its group delay (several samples at 30 Hz).
  const auto y1 = sosfilt(sos, x);
  EXPECT_GE(xcorr_peak_lag(y1), 10);
  // Symmetric input, zero phase: symmetric output about the pulse centre.
  for (int k = 1; k < 100; ++k) EXPECT_NEAR(y0[400 + k], y0[400 - k], 1e-12);
}

TEST(Sosfiltfilt, LowFrequencySinePassesUnchangedInTheInterior) {
  const double fs = 1000, f = 2;
  const std::size_t n = 2000;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 3.0 * std::sin(2 * pi * f * i / fs + 0.4);
  // |H(2 Hz)|² = 1/(1 + (2/100)^8) = 1 − 2.6e-14 and zero phase.
  const auto y = sosfiltfilt(butterworth_lowpass(4, 100, fs), x);
  for (std::size_t i = 200; i < n - 200; ++i) ASSERT_NEAR(y[i], x[i], 1e-9) << i;
  // High-pass far above its cut-off as well.
  // (The start-up transient decays with the slowest pole, τ = 1/(2π·20 Hz·sin 15°) = 31 ms.)
  std::vector<double> xh(2 * n);
  for (std::size_t i = 0; i < xh.size(); ++i) xh[i] = std::sin(2 * pi * 200 * i / fs);
  const auto yh = sosfiltfilt(butterworth_highpass(6, 20, fs), xh);
  for (std::size_t i = 1000; i < xh.size() - 1000; ++i) ASSERT_NEAR(yh[i], xh[i], 1e-9) << i;
}

// --- SciPy fixtures --------------------------------------------------------------------------

std::vector<std::vector<std::string>> read_csv(const std::string& name) {
  const std::string path = std::string(RAILDYN_SOURCE_DIR) + "/tests/analysis/fixtures/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

struct FixtureCase {
  std::string btype;
  int order;
  double f1, f2, fs;
};

std::vector<FixtureCase> fixture_cases() {
  std::vector<FixtureCase> cases;
  for (const auto& r : read_csv("filter_cases.csv"))
    cases.push_back({r[1], std::stoi(r[2]), std::stod(r[3]), std::stod(r[4]), std::stod(r[5])});
  return cases;
}

Sos design(const FixtureCase& c) {
  if (c.btype == "lowpass") return butterworth_lowpass(c.order, c.f1, c.fs);
  if (c.btype == "highpass") return butterworth_highpass(c.order, c.f1, c.fs);
  return butterworth_bandpass(c.order, c.f1, c.f2, c.fs);
}

TEST(ScipyFixtures, SectionsEqualScipyButter) {
  const auto cases = fixture_cases();
  ASSERT_EQ(cases.size(), 10u);
  std::map<int, std::vector<std::array<double, 6>>> ref;
  for (const auto& r : read_csv("filter_sos.csv")) {
    std::array<double, 6> s{};
    for (int k = 0; k < 6; ++k) s[k] = std::stod(r[2 + k]);
    ref[std::stoi(r[0])].push_back(s);
  }
  for (std::size_t id = 0; id < cases.size(); ++id) {
    const Sos sos = design(cases[id]);
    const auto& want = ref[static_cast<int>(id)];
    ASSERT_EQ(sos.sections.size(), want.size()) << "case " << id;
    for (std::size_t s = 0; s < want.size(); ++s)
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(sos.sections[s][k], want[s][k], 1e-12 * std::max(1.0, std::abs(want[s][k])))
            << "case " << id << " section " << s << " coefficient " << k;
  }
}

TEST(ScipyFixtures, SosfiltAndSosfiltfiltEqualScipy) {
  const auto cases = fixture_cases();
  const auto rows = read_csv("filter_signal.csv");
  ASSERT_EQ(rows.size(), 160u);
  const std::size_t nc = cases.size();
  std::vector<double> x;
  std::vector<std::vector<double>> fwd(nc), zph(nc);
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 2 + 2 * nc);
    x.push_back(std::stod(r[1]));
    for (std::size_t c = 0; c < nc; ++c) {
      fwd[c].push_back(std::stod(r[2 + c]));
      zph[c].push_back(std::stod(r[2 + nc + c]));
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const Sos sos = design(cases[c]);
    const auto y1 = sosfilt(sos, x), y2 = sosfiltfilt(sos, x);
    ASSERT_EQ(y1.size(), x.size());
    ASSERT_EQ(y2.size(), x.size());
    double scale1 = 0, scale2 = 0, e1 = 0, e2 = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      scale1 = std::max(scale1, std::abs(fwd[c][i]));
      scale2 = std::max(scale2, std::abs(zph[c][i]));
      e1 = std::max(e1, std::abs(y1[i] - fwd[c][i]));
      e2 = std::max(e2, std::abs(y2[i] - zph[c][i]));
    }
    // Relative to the largest output value (pointwise relative errors are meaningless at zero crossings).
    EXPECT_LT(e1, 1e-9 * scale1) << "sosfilt, case " << c;
    EXPECT_LT(e2, 1e-9 * scale2) << "sosfiltfilt, case " << c;
  }
}

TEST(ScipyFixtures, FrequencyResponseEqualsScipySosfreqz) {
  const auto cases = fixture_cases();
  const auto rows = read_csv("filter_freqz.csv");
  ASSERT_EQ(rows.size(), 5 * cases.size());
  for (const auto& r : rows) {
    const auto& c = cases[static_cast<std::size_t>(std::stoi(r[0]))];
    const std::complex<double> want(std::stod(r[2]), std::stod(r[3]));
    const auto h = frequency_response(design(c), std::stod(r[1]), c.fs);
    EXPECT_LT(std::abs(h - want), 1e-12 * std::max(1.0, std::abs(want))) << "case " << r[0] << " f = " << r[1];
  }
}

// --- seed 002 Fig. 13 ------------------------------------------------------------------------

/// Broadband impact with a non-negative spectrum: 100 kN + three Gaussian pulses centred at t_imp
/// (σ = 0.05, 0.3, 3 ms: content up to several kHz). For such a pulse and a zero-phase low-pass
/// the filtered maximum is y(t_imp) = ∫ X(f)|H(f)|² df, and |H(f)|² of the bilinear Butterworth grows
/// with fc at every f, so the maximum decreases strictly as fc decreases — the shape of seed 002 Fig. 13.
std::vector<double> gaussian_impact(double fs, std::size_t n, double t_imp) {
  std::vector<double> x(n, 100e3);
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = i / fs - t_imp;
    x[i] += 60e3 * std::exp(-0.5 * std::pow(tau / 0.05e-3, 2)) + 30e3 * std::exp(-0.5 * std::pow(tau / 0.3e-3, 2)) +
            20e3 * std::exp(-0.5 * std::pow(tau / 3e-3, 2));
  }
  return x;
}

TEST(LowpassExtrema, MaximaDecreaseWithTheCutOffAndReachTheRawMaximumNearNyquist) {
  const double fs = 50e3;
  const auto x = gaussian_impact(fs, 20000, 0.2);  // 0.4 s: edges far from the pulse even at 20 Hz
  const double raw_max = *std::max_element(x.begin(), x.end());
  EXPECT_DOUBLE_EQ(raw_max, 210e3);
  const std::vector<double> cutoffs{24.9e3, 20e3, 10e3, 5000, 2000, 1000, 500, 200, 100, 50, 20};
  const auto r = lowpass_extrema(x, fs, cutoffs);
  ASSERT_EQ(r.size(), cutoffs.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].cutoff_Hz, cutoffs[k]);
    EXPECT_NEAR(r[k].t_max, 0.2, 0.5 / fs) << "zero phase: the peak is not delayed, fc = " << cutoffs[k];
    EXPECT_LE(r[k].max, raw_max * (1 + 1e-12));
  }
  for (std::size_t k = 1; k < r.size(); ++k)
    EXPECT_LT(r[k].max, r[k - 1].max) << "fc = " << cutoffs[k] << " vs " << cutoffs[k - 1];
  EXPECT_NEAR(r[0].max, raw_max, 1e-9 * raw_max);  // fc → Nyquist: the raw maximum
  EXPECT_LT(r.back().max, 110e3);                  // 20 Hz keeps little of the impact
}

/// A more realistic impact (half-sine P1, 900 Hz ring, 60 Hz lobe): the causal and zero-phase
/// options, and convergence to the raw maximum (not monotone in general: filter ringing).
std::vector<double> ringing_impact(double fs, std::size_t n, double t_imp) {
  std::vector<double> x(n, 100e3);
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = i / fs - t_imp;
    if (tau >= 0 && tau < 0.3e-3) x[i] += 80e3 * std::sin(pi * tau / 0.3e-3);
    if (tau >= 0) x[i] += 20e3 * std::exp(-tau / 3e-3) * std::sin(2 * pi * 900 * tau);
    if (tau >= 0 && tau < 1 / 120.0) x[i] += 15e3 * std::sin(2 * pi * 60 * tau);
  }
  return x;
}

TEST(LowpassExtrema, CausalOptionDelaysTheMaximum) {
  const double fs = 50e3;
  const auto x = ringing_impact(fs, 5000, 0.04);
  const double raw_max = *std::max_element(x.begin(), x.end());
  const auto r = lowpass_extrema(x, fs, std::vector<double>{24.5e3, 500.0});
  EXPECT_NEAR(r[0].max, raw_max, 1e-3 * raw_max);
  LowpassExtremaOptions causal;
  causal.zero_phase = false;
  const auto rc = lowpass_extrema(x, fs, std::vector<double>{500.0}, causal);
  EXPECT_GT(rc[0].t_max, r[1].t_max + 0.2e-3);  // group delay of the 4th-order 500 Hz filter ≈ 0.8 ms
  EXPECT_LT(rc[0].max, raw_max);
  EXPECT_NE(rc[0].max, r[1].max);
}

TEST(LowpassExtrema, ConstantSignalStaysConstantInBothModes) {
  const std::vector<double> x(300, 66.2e3);
  for (bool zp : {true, false}) {
    LowpassExtremaOptions o;
    o.zero_phase = zp;
    o.order = 6;
    o.t0 = 2.0;
    const auto r = lowpass_extrema(x, 10e3, std::vector<double>{100.0, 2000.0}, o);
    for (const auto& e : r) {
      EXPECT_NEAR(e.max, 66.2e3, 1e-9 * 66.2e3);
      EXPECT_NEAR(e.min, 66.2e3, 1e-9 * 66.2e3);
      EXPECT_GE(e.t_max, 2.0);
    }
  }
  expect_throw_with([&] { lowpass_extrema(x, 10e3, std::vector<double>{6000.0}); },
                    "lowpass_extrema: cut-off 6000 Hz must be in (0, fs/2 = 5000 Hz)");
  expect_throw_with(
      [&] {
        lowpass_extrema(std::vector<double>{1.0, NAN}, 10e3, std::vector<double>{100.0});
      },
      "lowpass_extrema: sample 1 = nan is not finite");
}

}  // namespace
}  // namespace raildyn::analysis
