#include "raildyn/analysis/rolling_noise.hpp"
#include "raildyn/analysis/weighting.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace raildyn::analysis {

namespace {

template <class T>
void check_size(const char* name, const std::vector<T>& v, std::size_t n, bool optional = false) {
  if (optional && v.empty()) return;
  if (v.size() != n)
    throw InputError(fmt::format("rolling_noise: {} has {} values, expected {} (one per band)", name, v.size(), n));
}

void check_positive(const char* name, double x) {
  if (!(std::isfinite(x) && x > 0))
    throw InputError(fmt::format("rolling_noise: {} = {} must be finite and > 0", name, x));
}

/// L_r at λ, linear in log λ between the table's bands.
double roughness_level_at(const std::vector<double>& lam, const std::vector<double>& lev, double lambda, double f) {
  std::vector<std::pair<double, double>> t;
  for (std::size_t i = 0; i < lam.size(); ++i) t.emplace_back(std::log(lam[i]), lev[i]);
  std::sort(t.begin(), t.end());
  const double x = std::log(lambda);
  constexpr double slack = 0.0231;  // 2.3 %: a nominal band centre matches its exact centre
  if (x < t.front().first - slack || x > t.back().first + slack)
    throw InputError(
        fmt::format("rolling_noise: the {} Hz band needs the roughness at wavelength {} m (V/f), outside "
                    "the roughness spectrum [{}, {}] m",
                    f, lambda, std::exp(t.front().first), std::exp(t.back().first)));
  if (x <= t.front().first) return t.front().second;
  if (x >= t.back().first) return t.back().second;
  const auto it = std::upper_bound(t.begin(), t.end(), std::make_pair(x, -std::numeric_limits<double>::infinity()));
  const auto& b = *it;
  const auto& a = *(it - 1);
  return a.second + (b.second - a.second) * (x - a.first) / (b.first - a.first);
}

}  // namespace

double sound_power_level(double w) {
  if (!(w >= 0)) throw InputError(fmt::format("sound_power_level: power {} must be >= 0 [W]", w));
  return w == 0 ? -std::numeric_limits<double>::infinity() : 10 * std::log10(w / 1e-12);
}

RollingNoise rolling_noise(const RollingNoiseInput& in) {
  const std::size_t n = in.frequency.size();
  if (n == 0) throw InputError("rolling_noise: no frequency bands given (need >= 1)");
  check_positive("speed [m/s]", in.speed);
  check_positive("rail_perimeter [m]", in.rail_perimeter);
  if (in.roughness_wavelength.size() < 2 || in.roughness_wavelength.size() != in.roughness_level.size())
    throw InputError(
        fmt::format("rolling_noise: roughness spectrum has {} wavelengths and {} levels (need >= 2, equal)",
                    in.roughness_wavelength.size(), in.roughness_level.size()));
  for (double l : in.roughness_wavelength) check_positive("roughness wavelength [m]", l);
  check_size("wheel_receptance", in.wheel_receptance, n);
  check_size("contact_receptance", in.contact_receptance, n);
  check_size("rail_receptance", in.rail_receptance, n);
  check_size("decay_rate", in.decay_rate, n);
  check_size("rail_efficiency", in.rail_efficiency, n);
  check_size("wheel_efficiency", in.wheel_efficiency, n, true);
  check_size("sleeper_transfer", in.sleeper_transfer, n, true);
  const bool wheel = !in.wheel_efficiency.empty(), sleeper = !in.sleeper_transfer.empty();
  if (wheel) check_positive("wheel_area [m²]", in.wheel_area);
  if (sleeper) {
    check_size("sleeper_efficiency", in.sleeper_efficiency, n);
    check_positive("sleeper_area [m²]", in.sleeper_area);
    check_positive("sleeper_spacing [m]", in.sleeper_spacing);
  }
  const double rc = in.air.density * in.air.speed_of_sound;
  const double db_per_neper = 20 * std::log10(std::numbers::e);

  RollingNoise out;
  RollingNoiseBands& b = out.bands;
  double wr = 0, ws = 0, ww = 0, wra = 0, wsa = 0, wwa = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = in.frequency[i];
    check_positive("frequency [Hz]", f);
    check_positive("decay_rate [dB/m]", in.decay_rate[i]);
    const double omega = 2 * std::numbers::pi * f;
    const double r2 =
        1e-12 * std::pow(10.0, roughness_level_at(in.roughness_wavelength, in.roughness_level, in.speed / f, f) / 10);
    const std::complex<double> sum = in.wheel_receptance[i] + in.contact_receptance[i] + in.rail_receptance[i];
    if (!(std::norm(sum) > 0))
      throw InputError(fmt::format("rolling_noise: wheel + contact + rail receptance is 0 at {} Hz", f));
    const double f2 = r2 / std::norm(sum);
    const double vr2 = omega * omega * std::norm(in.rail_receptance[i]) * f2;
    const double vw2 = omega * omega * std::norm(in.wheel_receptance[i]) * f2;
    const double beta = in.decay_rate[i] / db_per_neper;
    const double p_rail = rc * in.rail_efficiency[i] * in.rail_perimeter * vr2 / beta;
    const double p_sl = sleeper ? rc * in.sleeper_efficiency[i] * in.sleeper_area * std::norm(in.sleeper_transfer[i]) *
                                      vr2 / (beta * in.sleeper_spacing)
                                : 0.0;
    const double p_wh = wheel ? rc * in.wheel_efficiency[i] * in.wheel_area * vw2 : 0.0;
    b.roughness_ms.push_back(r2);
    b.force_ms.push_back(f2);
    b.rail_velocity_ms.push_back(vr2);
    b.wheel_velocity_ms.push_back(vw2);
    b.rail_power.push_back(p_rail);
    b.sleeper_power.push_back(p_sl);
    b.wheel_power.push_back(p_wh);
    const double a = std::pow(10.0, a_weighting_dB(f) / 10);
    wr += p_rail, ws += p_sl, ww += p_wh, wra += a * p_rail, wsa += a * p_sl, wwa += a * p_wh;
  }
  RollingNoiseTotals& t = out.totals;
  t.rail_level = sound_power_level(wr);
  t.sleeper_level = sound_power_level(ws);
  t.wheel_level = sound_power_level(ww);
  t.total_level = sound_power_level(wr + ws + ww);
  t.rail_level_A = sound_power_level(wra);
  t.sleeper_level_A = sound_power_level(wsa);
  t.wheel_level_A = sound_power_level(wwa);
  t.total_level_A = sound_power_level(wra + wsa + wwa);
  return out;
}

}  // namespace raildyn::analysis
