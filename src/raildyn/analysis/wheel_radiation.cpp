#include "raildyn/analysis/wheel_radiation.hpp"

#include <fmt/format.h>

#include <math.h>  // j1 (POSIX)

#include <array>
#include <cmath>
#include <numbers>

#include "raildyn/core/error.hpp"

namespace raildyn::analysis {

namespace {

constexpr double kPi = std::numbers::pi;

void check_positive(const char* fn, const char* what, double x) {
  if (!(std::isfinite(x) && x > 0)) throw InputError(fmt::format("{}: {} = {} must be finite and > 0", fn, what, x));
}

void check_disc_order(const char* fn, int n) {
  if (n != 0 && n != 1)
    throw InputError(fmt::format("{}: n = {} nodal diameters: only 0 (piston) and 1 (rocking) are modelled", fn, n));
}

/// J_{n+1}(z)/z, z > 0.
double bessel_ratio(int n, double z) {
  const double j = n == 0 ? ::j1(z) : std::cyl_bessel_j(static_cast<double>(n + 1), z);
  return j / z;
}

/// q_n: the ratio of the baffled to the unbaffled low-frequency limit, times (ka)².
double unbaffled_q(int n) { return n == 0 ? 27 * kPi * kPi / 16 : 30375 * kPi * kPi / 3072; }

}  // namespace

double baffled_disc_mode_radiation_efficiency(int n, double ka) {
  const char* fn = "baffled_disc_mode_radiation_efficiency";
  if (n < 0) throw InputError(fmt::format("{}: n = {} nodal diameters must be >= 0", fn, n));
  check_positive(fn, "ka", ka);
  // Composite Gauss–Legendre (8 points per panel) over α in [0, π/2]; the
  // integrand oscillates about ka/π times there.
  static constexpr std::array<double, 4> x{0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                           0.9602898564975363};
  static constexpr std::array<double, 4> w{0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                           0.1012285362903763};
  const int panels = 8 + static_cast<int>(ka);
  const double h = (kPi / 2) / panels;
  const auto f = [&](double alpha) {
    const double s = std::sin(alpha), r = bessel_ratio(n, ka * s);
    return r * r * s;
  };
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * h;
    for (std::size_t i = 0; i < x.size(); ++i) sum += w[i] * (f(mid - 0.5 * h * x[i]) + f(mid + 0.5 * h * x[i]));
  }
  return (2.0 * n + 2) * ka * ka * sum * 0.5 * h;
}

double unbaffled_disc_radiation_efficiency(int n, double ka) {
  const char* fn = "unbaffled_disc_radiation_efficiency";
  check_disc_order(fn, n);
  check_positive(fn, "ka", ka);
  const double x2 = ka * ka;
  return baffled_disc_mode_radiation_efficiency(n, ka) * x2 / (x2 + unbaffled_q(n));
}

double unbaffled_disc_low_frequency_efficiency(int n, double ka) {
  const char* fn = "unbaffled_disc_low_frequency_efficiency";
  check_disc_order(fn, n);
  check_positive(fn, "ka", ka);
  const double x2 = ka * ka;
  return n == 0 ? 8 * x2 * x2 / (27 * kPi * kPi) : 128 * x2 * x2 * x2 / (30375 * kPi * kPi);
}

double wheel_translation_radiation_efficiency(double a, double b, double volume, double k) {
  const char* fn = "wheel_translation_radiation_efficiency";
  check_positive(fn, "a [m]", a);
  check_positive(fn, "b [m]", b);
  check_positive(fn, "volume [m³]", volume);
  check_positive(fn, "k [rad/m]", k);
  const double k2 = k * k, s = k2 * k2 * volume * volume / (12 * kPi * kPi * a * b);
  return s / (1 + s);
}

double wheel_radial_radiation_efficiency(int n, double a, double b, double volume, double k) {
  const char* fn = "wheel_radial_radiation_efficiency";
  check_disc_order(fn, n);
  if (n == 1) return wheel_translation_radiation_efficiency(a, b, volume, k);
  check_positive(fn, "a [m]", a);
  check_positive(fn, "b [m]", b);
  check_positive(fn, "volume [m³]", volume);
  check_positive(fn, "k [rad/m]", k);
  const double s = k * k * a * b / 2;
  return s / (1 + s);
}

}  // namespace raildyn::analysis
