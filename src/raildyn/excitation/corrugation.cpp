#include "raildyn/excitation/corrugation.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace raildyn {

namespace {

constexpr double kPi = std::numbers::pi;

/// ∫_{u0}^{u1} sin(m u + c) du, stable for m → 0:
/// = (u1 − u0) · sin(m ū + c) · sinc(m (u1 − u0)/2), ū the midpoint.
double int_sin(double m, double c, double u0, double u1) {
  const double len = u1 - u0, mid = 0.5 * (u0 + u1);
  const double z = 0.5 * m * len;
  const double sinc = std::abs(z) < 1e-8 ? 1.0 - z * z / 6.0 : std::sin(z) / z;
  return len * std::sin(m * mid + c) * sinc;
}

}  // namespace

Corrugation::Corrugation(double wavelength, double amplitude, double start, double end, double taper)
    : wavelength_(wavelength), amplitude_(amplitude), start_(start), end_(end), taper_(taper) {
  if (!(std::isfinite(wavelength) && wavelength > 0))
    throw InputError(fmt::format("corrugation: wavelength {} m must be finite and > 0", wavelength));
  if (!(std::isfinite(amplitude) && amplitude > 0))
    throw InputError(fmt::format("corrugation: amplitude {} m must be finite and > 0", amplitude));
  if (!(std::isfinite(start) && std::isfinite(end) && start < end))
    throw InputError(fmt::format("corrugation: start {} m must be before end {} m", start, end));
  if (!(std::isfinite(taper) && taper >= 0 && 2 * taper <= end - start))
    throw InputError(fmt::format("corrugation: taper {} m must be >= 0 and at most half the corrugated length {} m",
                                 taper, end - start));
}

double Corrugation::depth(double x) const {
  if (x < start_ || x > end_) return 0.0;
  const double u = x - start_;
  double w = 1.0;
  if (taper_ > 0) {
    if (u < taper_)
      w = 0.5 * (1 - std::cos(kPi * u / taper_));
    else if (end_ - x < taper_)
      w = 0.5 * (1 - std::cos(kPi * (end_ - x) / taper_));
  }
  return amplitude_ * w * std::sin(2 * kPi * u / wavelength_);
}

double Corrugation::integral(double a, double b) const {
  // Split [a, b] ∩ [x_s, x_e] at the ends of the tapers; u = x − x_s.
  const double lo = std::max(a, start_), hi = std::min(b, end_);
  if (!(lo < hi)) return 0.0;
  const double k = 2 * kPi / wavelength_, L = end_ - start_;
  const double u0 = lo - start_, u1 = hi - start_;
  double sum = 0.0;
  auto piece = [&](double p0, double p1, int kind) {  // kind 0: w = 1, 1: ramp up, 2: ramp down
    p0 = std::max(p0, u0);
    p1 = std::min(p1, u1);
    if (!(p0 < p1)) return;
    if (kind == 0) {
      sum += int_sin(k, 0, p0, p1);
      return;
    }
    const double q = kPi / taper_;
    // ramp up:   w sin(ku) = ½ sin(ku) − ¼ sin((k+q)u) − ¼ sin((k−q)u)
    // ramp down: w sin(ku) = ½ sin(ku) − ¼ sin((k−q)u + qL) − ¼ sin((k+q)u − qL)
    const double c = kind == 1 ? 0.0 : q * L;
    sum += 0.5 * int_sin(k, 0, p0, p1) - 0.25 * int_sin(k + q, -c, p0, p1) - 0.25 * int_sin(k - q, c, p0, p1);
  };
  if (taper_ > 0) {
    piece(0, taper_, 1);
    piece(taper_, L - taper_, 0);
    piece(L - taper_, L, 2);
  } else {
    piece(0, L, 0);
  }
  return amplitude_ * sum;
}

std::string Corrugation::describe() const {
  return fmt::format("corrugation: wavelength {} m, peak amplitude {} m (peak-to-peak {} m), x = {} … {} m, taper {} m",
                     wavelength_, amplitude_, 2 * amplitude_, start_, end_, taper_);
}

}  // namespace raildyn
