// Continuous wavelet transform (Morlet, Torrence & Compo 1998 normalisation).
//
// The strongest check is the cross-formulation one: the FFT implementation is
// compared with an independent O(N²) direct sum of T&C Eq. (2),
//     W_n(s) = Σ_{n'} x_{n'} √(δt/s) ψ0*((n' − n) δt/s),
// written out below. The other tests check closed forms (pure tone, impulse,
// white noise), the cone of influence and the input validation.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "raildyn/analysis/wavelet.hpp"

namespace raildyn::analysis {
namespace {

using Cplx = std::complex<double>;
constexpr double kPi = std::numbers::pi;

/// ψ0*(η) for the Morlet wavelet.
Cplx morlet_conj(double eta, double omega0) {
  return std::pow(kPi, -0.25) * std::exp(Cplx(-0.5 * eta * eta, -omega0 * eta));
}

/// Direct (time-domain) T&C Eq. (2) at scale s [s]: linear sum over the record
/// (x = 0 outside) or, with `period` > 0, circular with that period.
std::vector<Cplx> direct_row(const std::vector<double>& x, double fs, double s, double omega0, std::size_t period = 0) {
  const std::size_t n = x.size();
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  const double dt = 1.0 / fs;
  const double norm = std::sqrt(dt / s);
  // Kernel ψ0*(dδt/s) for every lag d = n' − n ∈ [−(N−1), N−1], periodised if asked.
  std::vector<Cplx> kernel(2 * n - 1);
  for (std::size_t i = 0; i < kernel.size(); ++i) {
    const double d = static_cast<double>(i) - static_cast<double>(n - 1);
    if (period == 0) {
      kernel[i] = morlet_conj(d * dt / s, omega0);
    } else {
      for (int r = -4; r <= 4; ++r) kernel[i] += morlet_conj((d + r * static_cast<double>(period)) * dt / s, omega0);
    }
  }
  std::vector<Cplx> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    Cplx sum = 0;
    for (std::size_t ip = 0; ip < n; ++ip) sum += (x[ip] - mean) * kernel[ip + n - 1 - i];
    w[i] = norm * sum;
  }
  return w;
}

/// A smooth multi-component test signal, Hann-tapered to zero at both ends so that
/// it has no content near zero frequency (see FftMatchesDirectSum…).
std::vector<double> tapered_signal(std::size_t n, double fs) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    const double w = std::pow(std::sin(kPi * static_cast<double>(i) / static_cast<double>(n - 1)), 2);
    const double burst = 1.5 * std::exp(-std::pow((t - 0.35) / 0.012, 2)) * std::cos(2 * kPi * 120.0 * t);
    x[i] = w * (std::sin(2 * kPi * 37.0 * t) + 0.6 * std::cos(2 * kPi * 91.3 * t + 0.4) +
                0.3 * std::sin(2 * kPi * 160.0 * t)) +
           burst;
  }
  return x;
}

/// Closed-form T&C power of A cos(2π f0 t) at scale s (away from the edges).
double tone_power(double amplitude, double f0, double fs, double s, double omega0) {
  const double a = 2 * kPi * f0 * s - omega0;
  return amplitude * amplitude / 4 * (2 * kPi * s * fs) / std::sqrt(kPi) * std::exp(-a * a);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const raildyn::InputError& e) {
    return e.what();
  } catch (...) {
    return "<other exception>";
  }
  return "<no exception>";
}

double max_abs(const std::vector<Cplx>& v) {
  double m = 0;
  for (const Cplx& c : v) m = std::max(m, std::abs(c));
  return m;
}

// ---------------------------------------------------------------------------
// Grids and conversions

TEST(Wavelet, FourierFactorMatchesTorrenceCompoTable1AndScaleFrequencyRoundTrips) {
  EXPECT_NEAR(morlet_fourier_factor(6.0), 4 * kPi / (6 + std::sqrt(38.0)), 1e-15);
  EXPECT_NEAR(morlet_fourier_factor(6.0), 1.033, 5e-4);  // T&C Table 1
  for (double omega0 : {5.0, 6.0, 2 * kPi, 10.0, 20.0}) {
    for (double f : {1e-3, 0.5, 45.0, 810.0, 1.3e5}) {
      const double s = morlet_scale(f, omega0);
      EXPECT_NEAR(s * f * morlet_fourier_factor(omega0), 1.0, 1e-15);
      EXPECT_NEAR(morlet_frequency(s, omega0) / f, 1.0, 1e-15);
    }
  }
  // Large ω0: λ → 2π s/ω0 (the wavelet becomes a long sinusoid of frequency ω0/2πs).
  EXPECT_NEAR(morlet_fourier_factor(1000.0) * 1000.0 / (2 * kPi), 1.0, 1e-6);
}

TEST(Wavelet, LogSpacedFrequenciesHaveConstantRatioAndExactEnds) {
  const auto f = log_spaced_frequencies(10.0, 2000.0, 51);
  ASSERT_EQ(f.size(), 51u);
  EXPECT_EQ(f.front(), 10.0);
  EXPECT_EQ(f.back(), 2000.0);
  const double ratio = std::pow(200.0, 1.0 / 50.0);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_NEAR(f[i] / f[i - 1], ratio, 1e-12);
}

TEST(Wavelet, DyadicScalesAreS0TimesTwoToTheJdjAndConvertToFrequencies) {
  const double dt = 1e-4, s0 = 2 * dt, dj = 0.25;
  const auto s = dyadic_scales(s0, dj, 33);  // 8 octaves
  ASSERT_EQ(s.size(), 33u);
  EXPECT_EQ(s[0], s0);
  EXPECT_NEAR(s[4], 2 * s0, 1e-18);
  EXPECT_NEAR(s[32], 256 * s0, 1e-15);
  for (std::size_t j = 0; j < s.size(); ++j) EXPECT_NEAR(s[j], s0 * std::exp2(j * dj), 1e-15 * s[j]);
  const auto f = frequencies_from_scales(s);
  for (std::size_t j = 0; j < s.size(); ++j) EXPECT_NEAR(morlet_scale(f[j]) / s[j], 1.0, 1e-14);
  EXPECT_NEAR(f[0], 1.0 / (s0 * 1.0330436477492537), 1e-9);  // 4840 Hz ≈ 0.48 fs
}

// ---------------------------------------------------------------------------
// Cross-formulation: FFT vs direct time-domain sum of T&C Eq. (2)

TEST(Wavelet, FftMatchesTheDirectTimeDomainSumOfTorrenceCompoEq2) {
  // N = 600 is not a fast size: the linear padding goes to fast_size(N + 8 s_max/δt).
  // The signal has no content near 0 Hz, so the Morlet's negative-frequency tail
  // (which H(ω) removes, ≤ e^{-ω0²/2}) does not matter and the two agree to round-off.
  const double fs = 1000.0;
  const auto x = tapered_signal(600, fs);
  for (double omega0 : {6.0, 10.0}) {
    const auto f = log_spaced_frequencies(20.0, fs / 5, 24);
    const CwtResult r = cwt(x, fs, f, {.omega0 = omega0});
    ASSERT_EQ(r.n_times(), x.size());
    ASSERT_EQ(r.coefficients.size(), f.size() * x.size());
    const double s_coi = (x.size() - 1) / fs / (2 * std::numbers::sqrt2);  // largest scale with a clean sample
    EXPECT_GE(r.padded_length, x.size() + static_cast<std::size_t>(8 * std::min(r.scales[0], s_coi) * fs));
    double peak = max_abs(r.coefficients), err = 0;
    for (std::size_t j = 0; j < f.size(); ++j) {
      const auto ref = direct_row(x, fs, r.scales[j], omega0);
      for (std::size_t i = 0; i < x.size(); ++i) {
        err = std::max(err, std::abs(r.coefficients[j * x.size() + i] - ref[i]));
        EXPECT_NEAR(r.power_at(j, i), std::norm(ref[i]), 1e-10 * peak * peak);
      }
    }
    EXPECT_GT(peak, 1.0);
    EXPECT_LT(err, 1e-10 * peak) << "omega0 = " << omega0;
  }
}

TEST(Wavelet, FftMatchesTheDirectSumForNoiseUpToTheMorletNegativeFrequencyTail) {
  // Broadband noise (with its abrupt ends) has content down to 0 Hz, where the
  // direct sum sees ψ̂0(sω ≤ 0) ≤ e^{-18} = 1.5e-8 and the FFT form sees 0 (H(ω)).
  const double fs = 1000.0;
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(500);
  for (double& v : x) v = 3.0 + noise(gen);
  const auto f = log_spaced_frequencies(15.0, fs / 5, 12);
  // ω0 = 6: agreement to ~e^{-18}; ω0 = 10: the tail is e^{-50} and only round-off remains.
  for (auto [omega0, tol] : {std::pair{6.0, 2e-8}, std::pair{10.0, 1e-12}}) {
    const CwtResult r = cwt(x, fs, f, {.omega0 = omega0});
    double worst = 0;
    for (std::size_t j = 0; j < f.size(); ++j) {
      const auto ref = direct_row(x, fs, r.scales[j], omega0);
      double err = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        err = std::max(err, std::abs(r.coefficients[j * x.size() + i] - ref[i]));
      worst = std::max(worst, err / max_abs(ref));
    }
    EXPECT_LT(worst, tol) << "omega0 = " << omega0;
    if (omega0 == 6.0) {
      EXPECT_GT(worst, 1e-11);  // the tail is really there
    }
  }
}

TEST(Wavelet, FastPaddingOfAFastLengthIsTheCircularSum) {
  const double fs = 1000.0;
  const auto x = tapered_signal(512, fs);  // 512 is a fast size: no padding at all
  const auto f = log_spaced_frequencies(8.0, fs / 5, 10);
  const CwtResult r = cwt(x, fs, f, {.padding = CwtPadding::fast});
  EXPECT_EQ(r.padded_length, 512u);
  const CwtResult lin = cwt(x, fs, f);
  EXPECT_GT(lin.padded_length, 512u);
  const double peak = max_abs(r.coefficients);
  double edge_diff = 0;
  for (std::size_t j = 0; j < f.size(); ++j) {
    const auto ref = direct_row(x, fs, r.scales[j], 6.0, 512);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_LT(std::abs(r.coefficients[j * 512 + i] - ref[i]), 1e-10 * peak);
      edge_diff = std::max(edge_diff, std::abs(r.coefficients[j * 512 + i] - lin.coefficients[j * 512 + i]));
    }
  }
  // Wrap-around differs from zero padding at the largest scale near the edges.
  EXPECT_GT(edge_diff, 1e-3 * peak);
}

TEST(Wavelet, DecimationKeepsEveryMthSampleExactly) {
  const double fs = 1000.0;
  const auto x = tapered_signal(1000, fs);
  const auto f = log_spaced_frequencies(20.0, 300.0, 15);
  const CwtResult full = cwt(x, fs, f);
  for (std::size_t m : {2u, 3u, 7u, 1000u}) {
    const CwtResult d = cwt(x, fs, f, {.decimation = m});
    const std::size_t nt = (x.size() + m - 1) / m;
    ASSERT_EQ(d.n_times(), nt);
    EXPECT_EQ(d.padded_length % m, 0u);
    EXPECT_GE(d.padded_length, x.size() + static_cast<std::size_t>(8 * full.scales[0] * fs));
    const double peak = max_abs(full.coefficients);
    for (std::size_t c = 0; c < nt; ++c) {
      EXPECT_DOUBLE_EQ(d.time[c], full.time[c * m]);
      EXPECT_DOUBLE_EQ(d.coi_time[c], full.coi_time[c * m]);
      for (std::size_t j = 0; j < f.size(); ++j) {
        EXPECT_LT(std::abs(d.coefficients[j * nt + c] - full.coefficients[j * x.size() + c * m]), 1e-12 * peak);
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Closed forms

TEST(Wavelet, PeriodicToneHasTheClosedFormPowerAtEveryScaleAndTime) {
  // A cos(2π f0 t) on an exact DFT bin of a fast length, circular padding: the record
  // is one period of an endless tone, so |W_n(s)|² is the closed form at every n.
  const double fs = 1024.0, f0 = 64.0, A = 2.0;
  std::vector<double> x(1024);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = A * std::cos(2 * kPi * f0 * i / fs + 0.3);
  const auto f = log_spaced_frequencies(16.0, 256.0, 41);
  const CwtResult r = cwt(x, fs, f, {.padding = CwtPadding::fast});
  ASSERT_EQ(r.padded_length, 1024u);
  EXPECT_NEAR(r.variance, A * A / 2 * 1024.0 / 1023.0, 1e-12);  // sample variance, 1/(N − 1)
  const double sigma2 = A * A / 2;                              // of the endless tone
  const double peak = tone_power(A, f0, fs, morlet_scale(f0), 6.0);
  for (std::size_t j = 0; j < f.size(); ++j) {
    const double expected = tone_power(A, f0, fs, r.scales[j], 6.0);
    for (std::size_t i = 0; i < x.size(); i += 17) EXPECT_NEAR(r.power_at(j, i), expected, 1e-12 * peak);
  }
  // f0 is on the grid (16·2^{k/10}, k = 20): the global spectrum peaks there, and
  // mean |W|²/σ² = (fs/f0) C(ω0), C(6) = u e^{−(u−6)²}/(2√π) = 1.70420…, u = (6 + √38)/2.
  const auto g = global_spectrum(r);
  const auto jmax = static_cast<std::size_t>(std::max_element(g.begin(), g.end()) - g.begin());
  EXPECT_NEAR(f[jmax], f0, 1e-9);
  const double u = (6 + std::sqrt(38.0)) / 2;
  const double c6 = u * std::exp(-(u - 6) * (u - 6)) / (2 * std::sqrt(kPi));
  EXPECT_NEAR(c6, 1.7042029, 1e-7);
  EXPECT_NEAR(g[jmax] / sigma2, fs / f0 * c6, 1e-10 * fs / f0);
  const CwtResult rn = cwt(x, fs, f, {.padding = CwtPadding::fast, .normalisation = PowerNormalisation::variance});
  EXPECT_NEAR(global_spectrum(rn)[jmax], fs / f0 * c6 * 1023.0 / 1024.0, 1e-10 * fs / f0);
}

TEST(Wavelet, ToneClosedFormAgreesWithTheDirectSumAsANumericIntegral) {
  // The closed form comes from the continuous Fourier transform of the Morlet; the
  // direct sum of Eq. (2) at the centre of a long record is an independent
  // (Riemann-sum) evaluation of the same integral.
  const double fs = 500.0, f0 = 31.7, A = 1.3;
  std::vector<double> x(2001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = A * std::cos(2 * kPi * f0 * (i - 1000.0) / fs);
  for (double fj : {18.0, 25.0, 31.7, 40.0, 60.0}) {
    const double s = morlet_scale(fj);
    Cplx w = 0;
    for (std::size_t ip = 0; ip < x.size(); ++ip)
      w += x[ip] * morlet_conj((ip - 1000.0) / fs / s, 6.0);  // mean of x ≈ 0 is not removed here
    w *= std::sqrt(1.0 / (fs * s));
    EXPECT_NEAR(std::norm(w), tone_power(A, f0, fs, s, 6.0), 1e-9 * tone_power(A, f0, fs, morlet_scale(f0), 6.0))
        << "f = " << fj;
  }
}

TEST(Wavelet, TonePowerAwayFromTheEdgesIsTheClosedFormAndPeaksAtTheToneFrequency) {
  const double fs = 2000.0, f0 = 123.4, A = 0.7;  // f0 is not on a DFT bin nor on the grid
  std::vector<double> x(8000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 5.0 + A * std::sin(2 * kPi * f0 * i / fs);
  const auto f = log_spaced_frequencies(50.0, 400.0, 121);
  const CwtResult r = cwt(x, fs, f, {.output = CwtOutput::power_only});
  EXPECT_TRUE(r.coefficients.empty());
  const auto mid = time_averaged_spectrum(r, 1.0, 3.0);  // far outside the COI
  const double peak = tone_power(A, f0, fs, morlet_scale(f0), 6.0);
  for (std::size_t j = 0; j < f.size(); ++j)
    EXPECT_NEAR(mid[j], tone_power(A, f0, fs, r.scales[j], 6.0), 1e-6 * peak) << "f = " << f[j];
  // The nearest grid frequency to f0 carries the maximum, globally and locally.
  std::size_t nearest = 0;
  for (std::size_t j = 0; j < f.size(); ++j)
    if (std::abs(std::log(f[j] / f0)) < std::abs(std::log(f[nearest] / f0))) nearest = j;
  const auto g = global_spectrum(r, /*exclude_coi=*/true);
  const auto loc = local_spectrum(r, 2.0);
  EXPECT_EQ(std::max_element(g.begin(), g.end()) - g.begin(), static_cast<std::ptrdiff_t>(nearest));
  EXPECT_EQ(std::max_element(loc.begin(), loc.end()) - loc.begin(), static_cast<std::ptrdiff_t>(nearest));
  // Mean power at f0 ↔ A²/2: (A²/2)(fs/f0) C(6), within the grid offset (< 1 % here).
  EXPECT_NEAR(g[nearest] / (A * A / 2) / (fs / f0 * 1.7042029), 1.0, 0.01);
}

TEST(Wavelet, WhiteNoiseVarianceNormalisedPowerIsOneAtEveryScale) {
  // T&C §3f: with the unit-energy normalisation E|W|² = σ² for white noise.
  const double fs = 1000.0;
  std::mt19937 gen(2024);
  std::normal_distribution<double> noise(1.0, 3.0);
  std::vector<double> x(1 << 18);
  for (double& v : x) v = noise(gen);
  const auto f = log_spaced_frequencies(fs / 40, fs / 5, 8);
  const CwtResult r = cwt(x, fs, f, {.normalisation = PowerNormalisation::variance});
  EXPECT_NEAR(r.variance, 9.0, 0.1);
  // Statistical: ~N/(2 s fs) ≥ 3000 independent values per row, so σ ≤ 2 %.
  for (double g : global_spectrum(r, true)) EXPECT_NEAR(g, 1.0, 0.08);
}

TEST(Wavelet, ChirpRidgeFollowsTheInstantaneousFrequency) {
  const double fs = 2000.0, fa = 40.0, k = 50.0;  // f(t) = fa + k t: 40 → 240 Hz over 4 s
  std::vector<double> x(8000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = i / fs;
    x[i] = std::cos(2 * kPi * (fa * t + 0.5 * k * t * t));
  }
  const auto f = log_spaced_frequencies(20.0, 400.0, 160);  // 1.9 % steps
  const CwtResult r = cwt(x, fs, f, {.decimation = 25, .output = CwtOutput::power_only});
  int checked = 0;
  double worst = 0;
  for (std::size_t c = 0; c < r.n_times(); ++c) {
    const double t = r.time[c];
    if (t < 0.25 || t > 3.75) continue;
    std::size_t jmax = 0;
    for (std::size_t j = 0; j < f.size(); ++j)
      if (r.power_at(j, c) > r.power_at(jmax, c)) jmax = j;
    ASSERT_FALSE(r.in_coi(jmax, c)) << "t = " << t;
    worst = std::max(worst, std::abs(f[jmax] / (fa + k * t) - 1));
    ++checked;
  }
  EXPECT_GT(checked, 250);
  EXPECT_LT(worst, 0.02);
}

TEST(Wavelet, ImpulsePowerIsAGaussianInTimeThatSpreadsWithScaleAsTheCoiPredicts) {
  // x = δ_{n0}: W_n(s) = √(δt/s) ψ0*((n0 − n)δt/s), |W|² = (δt/s) π^{-1/2} e^{−((n − n0)δt/s)²}:
  // the power falls by e^{−2} at |t − t0| = √2 s, the e-folding time that defines the COI.
  const double fs = 1000.0;
  const std::size_t n = 4000, n0 = 2000;
  std::vector<double> x(n, 0.0);
  x[n0] = 1.0;
  const auto f = log_spaced_frequencies(10.0, 200.0, 9);
  const CwtResult r = cwt(x, fs, f);
  std::size_t prev_above = n;
  for (std::size_t j = 0; j < f.size(); ++j) {
    const double s = r.scales[j];
    const double p0 = 1.0 / (fs * s * std::sqrt(kPi));
    double energy = 0;
    std::size_t above = 0, cmax = n0 - 1500;
    // Columns within 1500 samples of the impulse; the removed mean (−1/N) adds a
    // step of 1/N at both record ends, whose power ~1e-7 stays near the ends.
    for (std::size_t c = n0 - 1500; c <= n0 + 1500; ++c) {
      const double tau = (static_cast<double>(c) - n0) / fs;
      // 2e-8: the impulse is broadband, so the Morlet's negative-frequency tail
      // (≤ e^{−18}, dropped by H(ω)) shows at ~1e-9 of the peak.
      EXPECT_NEAR(r.power_at(j, c), p0 * std::exp(-tau * tau / (s * s)), 2e-8 * p0);
      energy += r.power_at(j, c);
      if (r.power_at(j, c) >= std::exp(-2.0) * p0) ++above;
      if (r.power_at(j, c) > r.power_at(j, cmax)) cmax = c;
    }
    EXPECT_EQ(cmax, n0);
    EXPECT_NEAR(energy, 1.0, 1e-6);  // unit-energy wavelet: Σ_n |W_n|² = Σ x² = 1 − 1/N
    // Columns with power ≥ e^{−2} peak: |n − n0| ≤ √2 s fs — the COI half-width.
    const double half = std::numbers::sqrt2 * s * fs;
    EXPECT_NEAR(static_cast<double>(above), 2 * std::floor(half) + 1, 2.0) << "f = " << f[j];
    EXPECT_LT(above, prev_above);  // spreads with scale (rows go to smaller scales)
    prev_above = above;
  }
}

// ---------------------------------------------------------------------------
// Cone of influence

TEST(Wavelet, ConeOfInfluenceIsZeroAtTheEdgesAndHalfTheRecordInTheMiddle) {
  const double fs = 100.0;
  const std::size_t n = 1001;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(0.37 * i) + 0.01 * i;
  const auto f = log_spaced_frequencies(0.1, 50.0, 30);
  const CwtResult r = cwt(x, fs, f, {.output = CwtOutput::power_only});
  const double factor = morlet_fourier_factor(6.0);
  EXPECT_EQ(r.coi_time.front(), 0.0);
  EXPECT_EQ(r.coi_time.back(), 0.0);
  EXPECT_EQ(r.coi_period.front(), 0.0);
  EXPECT_TRUE(std::isinf(r.coi_frequency.front()) && std::isinf(r.coi_frequency.back()));
  EXPECT_DOUBLE_EQ(r.coi_time[500], 5.0);  // (N−1)/2 δt
  EXPECT_NEAR(r.coi_time[500], n / 2.0 / fs, 1.0 / fs);
  EXPECT_DOUBLE_EQ(r.coi_time[123], 1.23);
  EXPECT_DOUBLE_EQ(r.coi_time[n - 1 - 123], 1.23);
  for (std::size_t c = 0; c < n; ++c) {
    EXPECT_NEAR(r.coi_period[c], factor / std::numbers::sqrt2 * r.coi_time[c], 1e-14);
    if (c > 0 && c < n - 1) {
      EXPECT_NEAR(r.coi_frequency[c] * r.coi_period[c], 1.0, 1e-14);
    }
  }
  const auto mask = coi_mask(r);
  ASSERT_EQ(mask.size(), f.size() * n);
  for (std::size_t j = 0; j < f.size(); ++j) {
    // Outside the COI: min(n, N−1−n) ≥ √2 s fs, i.e. n ∈ [K, N−1−K], K = ⌈√2 s fs⌉.
    const auto K = static_cast<std::size_t>(std::ceil(std::numbers::sqrt2 * r.scales[j] * fs));
    const std::size_t outside = 2 * K < n ? n - 2 * K : 0;
    std::size_t count = 0;
    for (std::size_t c = 0; c < n; ++c) {
      EXPECT_EQ(mask[j * n + c] == 1, r.in_coi(j, c));
      if (!r.in_coi(j, c)) ++count;
      const double gap = std::abs(f[j] * r.coi_period[c] - 1.0);
      if (c > 0 && c < n - 1 && gap > 1e-9) {
        EXPECT_EQ(r.in_coi(j, c), f[j] < r.coi_frequency[c]);
      }
    }
    EXPECT_EQ(count, outside) << "f = " << f[j];
  }
  EXPECT_EQ(mask[0], 1);                         // an edge is always inside the COI
  EXPECT_EQ(mask[(f.size() - 1) * n + 500], 0);  // 50 Hz in the middle is clean
  EXPECT_EQ(mask[0 * n + 500], 1);               // 0.1 Hz (λ ≈ 10 s > record) is never clean
}

TEST(Wavelet, ConeOfInfluenceOfADecimatedResultUsesInputSampleIndices) {
  const double fs = 50.0;
  std::vector<double> x(103, 0.0);
  x[7] = 1.0;
  const CwtResult r = cwt(x, fs, std::vector<double>{5.0}, {.decimation = 10});
  ASSERT_EQ(r.n_times(), 11u);
  EXPECT_DOUBLE_EQ(r.time[10], 2.0);
  EXPECT_DOUBLE_EQ(r.coi_time[10], 2.0 / fs);  // sample 100: 2 samples from the end
  EXPECT_DOUBLE_EQ(r.coi_time[5], 50.0 / fs);
}

// ---------------------------------------------------------------------------
// Spectra helpers, output variants

TEST(Wavelet, LocalSpectrumPicksTheNearestStoredSampleAndAveragesAreConsistent) {
  const double fs = 1000.0;
  const auto x = tapered_signal(900, fs);
  const auto f = log_spaced_frequencies(20.0, 250.0, 12);
  const CwtResult r = cwt(x, fs, f, {.decimation = 5});
  const auto loc = local_spectrum(r, 0.3512);  // sample 351.2 → column 70 (sample 350)
  for (std::size_t j = 0; j < f.size(); ++j) EXPECT_EQ(loc[j], r.power_at(j, 70));
  const auto loc_end = local_spectrum(r, 0.899);  // last column (sample 895)
  EXPECT_EQ(loc_end[3], r.power_at(3, r.n_times() - 1));
  const auto g = global_spectrum(r);
  const auto all = time_averaged_spectrum(r, 0.0, 1.0);
  const auto one = time_averaged_spectrum(r, 0.35, 0.35);
  for (std::size_t j = 0; j < f.size(); ++j) {
    double sum = 0;
    for (std::size_t c = 0; c < r.n_times(); ++c) sum += r.power_at(j, c);
    EXPECT_NEAR(g[j], sum / r.n_times(), 1e-12 * g[j]);
    EXPECT_NEAR(all[j], g[j], 1e-12 * g[j]);
    EXPECT_EQ(one[j], r.power_at(j, 70));
  }
  const auto g_clean = global_spectrum(cwt(x, fs, std::vector<double>{1.0}), true);
  EXPECT_TRUE(std::isnan(g_clean[0]));  // 1 Hz in a 0.9 s record: all inside the COI
}

TEST(Wavelet, PowerOnlyVisitorAndVarianceNormalisationAgreeWithTheFullResult) {
  const double fs = 1000.0;
  const auto x = tapered_signal(700, fs);
  const auto f = log_spaced_frequencies(20.0, 250.0, 10);
  const CwtResult full = cwt(x, fs, f);
  const CwtResult p = cwt(x, fs, f, {.output = CwtOutput::power_only});
  const CwtResult v = cwt(x, fs, f, {.normalisation = PowerNormalisation::variance});
  EXPECT_TRUE(p.coefficients.empty());
  EXPECT_EQ(p.power, full.power);
  EXPECT_EQ(v.coefficients, full.coefficients);
  for (std::size_t i = 0; i < full.power.size(); ++i) {
    EXPECT_DOUBLE_EQ(full.power[i], std::norm(full.coefficients[i]));
    EXPECT_NEAR(v.power[i], full.power[i] / full.variance, 1e-15 * full.power[i] / full.variance + 1e-300);
  }
  std::size_t rows = 0;
  cwt_visit(x, fs, f, {}, [&](std::size_t j, std::span<const std::complex<double>> w) {
    ASSERT_EQ(w.size(), x.size());
    EXPECT_EQ(j, rows++);
    for (std::size_t c = 0; c < w.size(); ++c) EXPECT_EQ(w[c], full.coefficients[j * x.size() + c]);
  });
  EXPECT_EQ(rows, f.size());
}

TEST(Wavelet, RemovesTheMeanAndAcceptsASingleSample) {
  const double fs = 100.0;
  const auto x = tapered_signal(300, 1000.0);
  std::vector<double> shifted(x);
  for (double& v : shifted) v += 1e3;
  const auto f = log_spaced_frequencies(2.0, 40.0, 6);
  const CwtResult a = cwt(x, fs, f), b = cwt(shifted, fs, f);
  EXPECT_NEAR(b.mean - a.mean, 1e3, 1e-9);
  EXPECT_NEAR(b.variance, a.variance, 1e-9);
  const double peak = max_abs(a.coefficients);
  for (std::size_t i = 0; i < a.coefficients.size(); ++i)
    EXPECT_LT(std::abs(a.coefficients[i] - b.coefficients[i]), 1e-10 * peak);
  const CwtResult one = cwt(std::vector<double>{4.0}, fs, std::vector<double>{10.0});
  ASSERT_EQ(one.n_times(), 1u);
  EXPECT_EQ(one.power[0], 0.0);
  EXPECT_EQ(one.coi_time[0], 0.0);
}

// ---------------------------------------------------------------------------
// Input validation

TEST(Wavelet, InvalidInputThrowsNamingTheArgumentAndTheValidRange) {
  const std::vector<double> x(64, 1.0), f{10.0};
  const std::vector<double> empty;
  auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  EXPECT_TRUE(has(message_of([&] { cwt(empty, 100.0, f); }), "signal x is empty"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, 0.0, f); }), "sample rate fs = 0 Hz: must be finite and > 0"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, -5.0, f); }), "fs = -5"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, std::nan(""), f); }), "fs = nan"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, 100.0, empty); }), "frequencies is empty"));
  EXPECT_TRUE(has(message_of([&] {
                    cwt(x, 100.0, std::vector<double>{10.0, 0.0});
                  }),
                  "frequencies[1] = 0 Hz: must lie in (0, fs/2] = (0, 50] Hz"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, 100.0, std::vector<double>{-3.0}); }), "frequencies[0] = -3 Hz"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, 100.0, std::vector<double>{50.5}); }), "(0, 50] Hz"));
  EXPECT_NO_THROW(cwt(x, 100.0, std::vector<double>{50.0}));  // Nyquist itself is allowed
  EXPECT_TRUE(has(message_of([&] { cwt(x, 100.0, f, {.omega0 = 4.0}); }), "omega0 = 4: must lie in [5, 1000]"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, 100.0, f, {.decimation = 0}); }), "decimation = 0: must be >= 1"));
  std::vector<double> bad(x);
  bad[17] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(has(message_of([&] { cwt(bad, 100.0, f); }), "x[17] = inf: must be finite"));
  EXPECT_TRUE(has(message_of([&] { cwt(x, 100.0, f, {.normalisation = PowerNormalisation::variance}); }),
                  "variance of x is 0"));
  EXPECT_TRUE(has(message_of([&] { cwt_visit(empty, 100.0, f, {}, [](auto, auto) {}); }), "signal x is empty"));

  EXPECT_TRUE(has(message_of([] { morlet_scale(0.0); }), "frequency = 0 Hz: must be finite and > 0"));
  EXPECT_TRUE(has(message_of([] { morlet_frequency(-1.0); }), "scale = -1 s"));
  EXPECT_TRUE(has(message_of([] { morlet_fourier_factor(1.0); }), "omega0 = 1"));
  EXPECT_TRUE(has(message_of([] { log_spaced_frequencies(0.0, 10.0, 5); }), "f_min = 0 Hz"));
  EXPECT_TRUE(has(message_of([] { log_spaced_frequencies(10.0, 5.0, 5); }), "f_max = 5 Hz: must be > f_min = 10 Hz"));
  EXPECT_TRUE(has(message_of([] { log_spaced_frequencies(1.0, 5.0, 1); }), "count = 1: must be >= 2"));
  EXPECT_TRUE(has(message_of([] { dyadic_scales(0.0, 0.25, 5); }), "s0 = 0 s"));
  EXPECT_TRUE(has(message_of([] { dyadic_scales(1.0, -0.25, 5); }), "dj = -0.25"));
  EXPECT_TRUE(has(message_of([] { dyadic_scales(1.0, 0.25, 0); }), "count = 0"));

  const CwtResult r = cwt(x, 100.0, f);
  EXPECT_TRUE(has(message_of([&] { local_spectrum(r, 0.64); }), "time t = 0.64 s: must lie in [0, 0.63] s"));
  EXPECT_TRUE(has(message_of([&] { local_spectrum(r, -0.01); }), "t = -0.01 s"));
  EXPECT_TRUE(has(message_of([&] { time_averaged_spectrum(r, 0.3, 0.2); }), "t_begin <= t_end"));
  EXPECT_TRUE(has(message_of([&] { time_averaged_spectrum(r, 0.101, 0.109); }), "contains no stored sample"));
}

}  // namespace
}  // namespace raildyn::analysis
