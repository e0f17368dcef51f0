// The rail acceleration at a probe under a moving wheel: no spurious lines at
// the node-passing frequency v/ℓₑ and its harmonics with the wheel load spread
// over one element (track.wheel_load = "element", docs/theory.md §1.13;
// issue 18 §3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "../support/cases.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn {
namespace {

using testing::diff_case;
using testing::MemoryRecorder;

constexpr double kSpeed = 100 / 3.6;  // [m/s]
constexpr double kBay = 0.65;         // [m]
constexpr double kDt = 2e-5;          // [s]

/// Amplitude of the Hann-windowed record at f (a line of amplitude A gives A).
double hann_amplitude(const std::vector<double>& x, double f) {
  const std::size_t n = x.size();
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  std::complex<double> s = 0;
  double wsum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1));
    wsum += w;
    s += w * (x[i] - mean) * std::polar(1.0, -2 * std::numbers::pi * f * static_cast<double>(i) * kDt);
  }
  return 2 * std::abs(s) / wsum;
}

struct Record {
  std::vector<double> x;             // wheel position [m]
  std::vector<double> acceleration;  // rail, mid-span probe at x = 29.9 m [m/s²]
  std::vector<double> force;         // contact force [N]
};

/// The smooth DIFF track A with vehicle B at 100 km/h: the wheel runs 27.3 →
/// 32.5 m (8 bays) past the mid-span probe at x = 29.9 m, `n` elements per bay.
Record passage(int n, WheelLoad load) {
  CaseSpec c = diff_case(kSpeed, 8 * kBay / kSpeed, kDt);
  c.vehicle.position = 27.3;
  c.track.elements_per_bay = n;
  c.track.wheel_load = load;
  c.output.probes = {{"mid", ProbeTarget::rail, 29.9, {ProbeQuantity::acceleration}}};
  MemoryRecorder rec;
  run(c, &rec);
  return {rec.column(rec.channels[1]), rec.column("mid_a_m_per_s2"), rec.column(rec.channels[2])};
}

/// The node-passing lines where the rail's own response has none: the
/// largest Hann amplitude within ±2/T of each harmonic k v/ℓₑ (up to `band`)
/// of the far-field record after the passage (wheel 1.0–2.6 m beyond the
/// probe, T = 58 ms), as a fraction of the sleeper-passing amplitude A(v/L)
/// of the whole record. (Not at k v/ℓₑ exactly: the box of width ℓₑ has a
/// zero of its own there, sinc(π f ℓₑ/v), which would hide what is near it.)
double worst_line(const Record& a, int n, double band, int* worst_k = nullptr) {
  const double fs = kSpeed / kBay, fe = n * fs, sleeper = hann_amplitude(a.acceleration, fs);
  std::vector<double> far;
  for (std::size_t i = 0; i < a.x.size(); ++i)
    if (a.x[i] >= 30.9) far.push_back(a.acceleration[i]);
  const double t = static_cast<double>(far.size()) * kDt;
  double worst = 0;
  for (int k = 1; k * fe <= band; ++k)
    for (int j = -4; j <= 4; ++j) {
      const double d = hann_amplitude(far, k * fe + j / (2 * t)) / sleeper;
      if (d > worst) {
        worst = d;
        if (worst_k) *worst_k = k;
      }
    }
  return worst;
}

// Band: where the 6-element mesh still has 6 elements per bending wavelength
// (2.6 kHz, §8.4); the 12-element mesh is tested to the same band.
constexpr double kBand = 2600;  // [Hz]

TEST(RailAcceleration, NodePassingLinesAreRemovedByTheElementLoad) {
  // Measured on this record: 1.9 % (6 per bay), 2.2 % (12); with the point
  // load 124 % and 120 % (docs/theory.md §1.13). The 1 % is not
  // reached in this measure.
  for (int n : {6, 12}) {
    const Record a = passage(n, WheelLoad::element);
    EXPECT_GT(hann_amplitude(a.acceleration, kSpeed / kBay), 0.1) << "the sleeper-passing content is there";
    int k = 0;
    EXPECT_LT(worst_line(a, n, kBand, &k), 0.025) << n << " elements per bay: harmonic " << k;
  }
}

TEST(RailAcceleration, PointLoadHasTheLinesTheElementLoadRemoves) {
  // The defect the element load removes (so the test above can fail): with
  // the point load the far-field lines exceed the sleeper-passing amplitude.
  // The contact force hardly changes.
  const Record point = passage(6, WheelLoad::point), spread = passage(6, WheelLoad::element);
  EXPECT_GT(worst_line(point, 6, kBand), 0.5);
  double dmax = 0, pmax = 0;
  for (std::size_t i = 0; i < point.force.size(); ++i) {
    dmax = std::max(dmax, std::abs(point.force[i] - spread.force[i]));
    pmax = std::max(pmax, point.force[i]);
  }
  EXPECT_LT(dmax, 0.01 * pmax);
}

TEST(RailAcceleration, ElementLoadOnlyWithTheNewmarkSchemeAndLinearSupports) {
  CaseSpec c = diff_case(kSpeed, 1e-3);
  c.track.wheel_load = WheelLoad::element;
  const CoupledModel model = assemble(c);
  for (Scheme s : {Scheme::generalized_alpha, Scheme::modal}) {
    IntegratorSettings set{c.time, c.scheme, {}};
    set.scheme.kind = s;
    set.scheme.modal_count = 10;
    EXPECT_THROW(make_integrator(model, set), InputError) << scheme_name(s);
  }
  c.track.supports[40].ballast_gap = 1e-3;  // a voided sleeper: a nonlinear support
  const CoupledModel voided = assemble(c);
  EXPECT_THROW(make_integrator(voided, IntegratorSettings{c.time, c.scheme, {}}), InputError);
}

}  // namespace
}  // namespace raildyn
