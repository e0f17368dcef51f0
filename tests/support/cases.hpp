#pragma once
// Ready-made model data for the tests: the seed-002 (Nielsen 2008, DIFF)
// track A and vehicle B, built in code so that each test states what it varies.

#include <cmath>

#include "diff_track.hpp"
#include "diff_vehicle.hpp"
#include "raildyn/simulation/case.hpp"

namespace raildyn::testing {

/// Track A, vehicle B at `speed` [m/s] from x = 20 m for `duration` [s].
inline CaseSpec diff_case(double speed, double duration, double dt = 2e-5) {
  CaseSpec c;
  c.track = diff_track_a();
  c.vehicle.speed = speed;
  c.vehicle.position = 20.0;
  c.vehicle.wheels = {diff_wheel_b()};
  c.contact.coefficient = 9.3e10;
  c.time.time_step = dt;
  c.duration = duration;
  return c;
}

/// The flagship dip: 0.1 mm × 40 mm centred on the mid-span at x = 29.9 m.
inline CosineDipSpec flagship_dip() { return CosineDipSpec{0.1e-3, 0.04, 29.88}; }

/// Keeps the recorded rows in memory (tests only).
class MemoryRecorder final : public Recorder {
 public:
  std::vector<std::string> channels;
  std::vector<std::vector<double>> rows;
  void begin(const std::vector<std::string>& c) override { channels = c; }
  void record(const std::vector<double>& r) override { rows.push_back(r); }
  void end() override {}
  std::vector<double> column(const std::string& name) const {
    std::size_t k = 0;
    while (k < channels.size() && channels[k] != name) ++k;
    std::vector<double> out;
    if (k == channels.size()) return out;
    for (const auto& r : rows) out.push_back(r[k]);
    return out;
  }
};

/// Amplitude of the Fourier component at frequency f [Hz] of a signal
/// sampled at dt [s] (mean removed; a whole number of periods is assumed).
inline double amplitude_at(const std::vector<double>& x, double dt, double f) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double re = 0, im = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double p = 2 * M_PI * f * static_cast<double>(i) * dt;
    re += (x[i] - mean) * std::cos(p);
    im += (x[i] - mean) * std::sin(p);
  }
  return 2 * std::hypot(re, im) / static_cast<double>(x.size());
}

/// Root-mean-square difference of two records of equal length.
inline double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace raildyn::testing
