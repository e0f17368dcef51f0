#include "raildyn/solver/decay_rate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/core/parallel.hpp"
#include "raildyn/solver/frequency_response.hpp"

namespace raildyn {

namespace {

void check_distances(const std::vector<double>& d, const char* who) {
  if (d.size() < 2) throw InputError(fmt::format("{}: need at least 2 distances, got {}", who, d.size()));
  for (std::size_t n = 0; n < d.size(); ++n) {
    if (!std::isfinite(d[n])) throw InputError(fmt::format("{}: distance {} is not finite", who, n));
    if (n > 0 && !(d[n] > d[n - 1]))
      throw InputError(fmt::format("{}: distances must increase strictly ({} m after {} m)", who, d[n], d[n - 1]));
  }
}

void check_bands(const std::vector<FrequencyBand>& bands, int per_band, const char* who) {
  if (per_band < 1) throw InputError(fmt::format("{}: per_band = {} must be >= 1", who, per_band));
  for (const auto& [lo, hi] : bands)
    if (!(lo > 0 && hi > lo && std::isfinite(hi)))
      throw InputError(fmt::format("{}: bad band [{}, {}] Hz", who, lo, hi));
}

/// DR per band from |A|² at [frequency][position] (frequencies grouped per band).
DecayRate reduce(const std::vector<double>& distances, const std::vector<FrequencyBand>& bands, int per_band,
                 const std::vector<double>& f, const std::vector<std::vector<double>>& a2) {
  DecayRate out;
  out.bands = bands;
  out.distances = distances;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    std::vector<double> mean(distances.size(), 0.0);
    for (int j = 0; j < per_band; ++j) {
      const std::size_t k = b * per_band + j;
      for (std::size_t n = 0; n < distances.size(); ++n) mean[n] += f[k] * a2[k][n];  // df = f dln f
    }
    out.rate.push_back(decay_rate_from_squares(distances, mean));
  }
  return out;
}

/// Throws InputError if a band reaches above the hammer pulse's valid band.
void check_valid_band(const std::vector<FrequencyBand>& bands, double valid_band, double fraction, const char* who) {
  for (const auto& [lo, hi] : bands)
    if (hi > valid_band)
      throw InputError(
          fmt::format("{}: the band up to {:.4g} Hz lies above the valid band of the hammer pulse ({:.4g} Hz, "
                      "where |F| falls below {} of |F(0)|): use a shorter pulse",
                      who, hi, valid_band, fraction));
}

/// |U(f)/F(f)|² by direct DFT of the records at f (the Δt factors cancel);
/// the phasor is advanced by one rotation per sample.
double dft_ratio_squared(const std::vector<double>& F, const std::vector<double>& u, double f, double dt) {
  const std::complex<double> step = std::polar(1.0, -2 * std::numbers::pi * f * dt);
  std::complex<double> e = 1, sf = 0, su = 0;
  for (std::size_t i = 0; i < F.size(); ++i, e *= step) {
    sf += F[i] * e;
    su += u[i] * e;
  }
  return std::norm(su / sf);
}

std::vector<double> all_frequencies(const std::vector<FrequencyBand>& bands, int per_band) {
  std::vector<double> f;
  for (const auto& b : bands)
    for (double v : band_frequencies(b, per_band)) f.push_back(v);
  return f;
}

}  // namespace

std::vector<double> en15461_distances(double spacing) {
  if (!(spacing > 0 && std::isfinite(spacing)))
    throw InputError(fmt::format("en15461_distances: spacing = {} must be > 0", spacing));
  static const double k[] = {0, 0.25, 0.5, 0.75, 1,  1.25, 1.5, 1.75, 2,  3,  4,  5, 6,
                             8, 10,   12,  16,   20, 24,   30,  36,   42, 48, 54, 66};
  std::vector<double> d;
  for (double v : k) d.push_back(v * spacing);
  return d;
}

std::vector<double> decay_weights(const std::vector<double>& d) {
  check_distances(d, "decay_weights");
  const std::size_t n = d.size();
  std::vector<double> w(n);
  w[0] = 0.5 * (d[1] - d[0]);
  for (std::size_t i = 1; i + 1 < n; ++i) w[i] = 0.5 * (d[i + 1] - d[i - 1]);
  w[n - 1] = 0.5 * (d[n - 1] - d[n - 2]);
  return w;
}

double decay_rate_from_squares(const std::vector<double>& d, const std::vector<double>& a2) {
  if (a2.size() != d.size())
    throw InputError(fmt::format("decay_rate_from_squares: {} squares for {} distances", a2.size(), d.size()));
  const std::vector<double> w = decay_weights(d);
  if (!(a2[0] > 0 && std::isfinite(a2[0]))) throw InputError("decay_rate_from_squares: |A(x_0)|^2 must be > 0");
  double sum = 0;
  for (std::size_t n = 0; n < d.size(); ++n) sum += a2[n] / a2[0] * w[n];
  return 10 * std::log10(std::numbers::e) / sum;  // 10 log10(e) = 4.343 [dB]; Σ ≈ 1/(2β) for one wave
}

std::vector<double> band_frequencies(const FrequencyBand& band, int per_band) {
  check_bands({band}, per_band, "band_frequencies");
  const double r = std::log(band.second / band.first);
  std::vector<double> f(per_band);
  for (int j = 0; j < per_band; ++j) f[j] = band.first * std::exp(r * (j + 0.5) / per_band);
  return f;
}

namespace {

/// The decay rates of `rails`, each with the force and responses on it: one
/// track_point_receptances call (one LU per frequency) for all of them.
std::vector<DecayRate> decay_rates_on(const Track& track, double x_excitation, const std::vector<double>& distances,
                                      const std::vector<FrequencyBand>& bands, int per_band, int threads,
                                      const std::vector<int>& rails) {
  check_distances(distances, "track_decay_rate");
  check_bands(bands, per_band, "track_decay_rate");
  std::vector<TrackPoint> xe, xr;
  for (int rail : rails) {
    if (rail < 0 || rail >= track.rails())
      throw std::out_of_range(fmt::format("track_decay_rate: rail {} of a track with {} rail(s)", rail, track.rails()));
    xe.push_back(TrackPoint{x_excitation, rail});
    for (double d : distances) xr.push_back(TrackPoint{x_excitation + d, rail});
  }
  const std::vector<double> f = all_frequencies(bands, per_band);
  const std::vector<Eigen::MatrixXcd> alpha = track_point_receptances(track, xe, xr, f, threads);
  const std::size_t nd = distances.size();
  std::vector<DecayRate> out;
  for (std::size_t r = 0; r < rails.size(); ++r) {
    std::vector<std::vector<double>> a2(f.size(), std::vector<double>(nd));
    for (std::size_t k = 0; k < f.size(); ++k)
      for (std::size_t n = 0; n < nd; ++n)
        a2[k][n] = std::norm(alpha[k](static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(r * nd + n)));
    out.push_back(reduce(distances, bands, per_band, f, a2));
  }
  return out;
}

}  // namespace

DecayRate track_decay_rate(const Track& track, double x_excitation, const std::vector<double>& distances,
                           const std::vector<FrequencyBand>& bands, int per_band, int threads, int rail) {
  return decay_rates_on(track, x_excitation, distances, bands, per_band, threads, {rail}).front();
}

std::vector<DecayRate> track_decay_rate_per_rail(const Track& track, double x_excitation,
                                                 const std::vector<double>& distances,
                                                 const std::vector<FrequencyBand>& bands, int per_band, int threads) {
  std::vector<int> rails;
  for (int r = 0; r < track.rails(); ++r) rails.push_back(r);
  return decay_rates_on(track, x_excitation, distances, bands, per_band, threads, rails);
}

DecayRate infinite_track_decay_rate(const PeriodicTrack& track, double x_excitation,
                                    const std::vector<double>& distances, const std::vector<FrequencyBand>& bands,
                                    int per_band) {
  check_distances(distances, "infinite_track_decay_rate");
  check_bands(bands, per_band, "infinite_track_decay_rate");
  std::vector<double> xr;
  for (double d : distances) xr.push_back(x_excitation + d);
  const std::vector<double> f = all_frequencies(bands, per_band);
  const Eigen::MatrixXcd alpha = track.receptances(x_excitation, xr, f);
  std::vector<std::vector<double>> a2(f.size(), std::vector<double>(xr.size()));
  for (std::size_t k = 0; k < f.size(); ++k)
    for (std::size_t n = 0; n < xr.size(); ++n)
      a2[k][n] = std::norm(alpha(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(n)));
  return reduce(distances, bands, per_band, f, a2);
}

DecayRate roving_decay_rate(const Track& track, double x_sensor, const std::vector<double>& distances,
                            const std::vector<FrequencyBand>& bands, int per_band, const HammerOptions& hammer,
                            int threads) {
  check_distances(distances, "roving_decay_rate");
  check_bands(bands, per_band, "roving_decay_rate");
  const std::vector<double> f = all_frequencies(bands, per_band);
  std::vector<std::vector<double>> a2(f.size(), std::vector<double>(distances.size()));
  // Every hit position in one Newmark loop (one column each, split into `threads` blocks).
  std::vector<HammerPointHits> points;
  for (double d : distances) points.push_back({x_sensor + d, hammer.force_histories});
  const std::vector<HammerTestResult> r = simulated_hammer_tests(track, points, {x_sensor}, hammer, threads);
  for (std::size_t n = 0; n < distances.size(); ++n) {
    check_valid_band(bands, r[n].valid_band, hammer.valid_fraction, "roving_decay_rate");
    for (std::size_t k = 0; k < f.size(); ++k)
      a2[k][n] = dft_ratio_squared(r[n].force, r[n].displacement[0], f[k], r[n].time_step);
  }
  return reduce(distances, bands, per_band, f, a2);
}

DecayRate roving_sensor_decay_rate(const Track& track, double x_hammer, const std::vector<double>& distances,
                                   const std::vector<FrequencyBand>& bands, int per_band, const HammerOptions& hammer) {
  check_distances(distances, "roving_sensor_decay_rate");
  check_bands(bands, per_band, "roving_sensor_decay_rate");
  const std::vector<double> f = all_frequencies(bands, per_band);
  std::vector<double> sensors;
  for (double d : distances) sensors.push_back(x_hammer + d);
  const HammerTestResult r = simulated_hammer_test(track, x_hammer, sensors, hammer);
  check_valid_band(bands, r.valid_band, hammer.valid_fraction, "roving_sensor_decay_rate");
  std::vector<std::vector<double>> a2(f.size(), std::vector<double>(distances.size()));
  for (std::size_t n = 0; n < distances.size(); ++n)
    for (std::size_t k = 0; k < f.size(); ++k)
      a2[k][n] = dft_ratio_squared(r.force, r.displacement[n], f[k], r.time_step);
  return reduce(distances, bands, per_band, f, a2);
}

}  // namespace raildyn
