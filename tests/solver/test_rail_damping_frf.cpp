// Frequency response with the rail's loss factor and Rayleigh damping
// against the modal closed form of a pinned–pinned beam, the infinite track
// carrying them, and the FRFs of welded and free joints (docs/theory.md
// §1.8, §1.10, §7).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::diff_track_a;
constexpr double kPi = std::numbers::pi;

/// Pinned–pinned Euler rail of span L with a negligible support (Track needs
/// one: 5e-7 N/m), nodes at the excitation and response points.
TrackSpec pinned_rail(double eta, RayleighDamping rayleigh) {
  TrackSpec t;
  t.rail_model = RailModel::euler_bernoulli;
  t.section = {6.4e6, 60.0, 0.0, 0.0};
  t.length = 2.0;
  t.left_end = t.right_end = RailEnd::pinned;
  SupportSpec s;
  s.pad = {1e-6, 0};
  s.sleeper_mass = 1;
  s.ballast = {1e-6, 0};
  s.position = 1.37;
  t.supports = {s};
  t.elements_per_bay = 60;
  t.extra_nodes = {0.6, 1.0};
  t.rail_loss_factor = eta;
  t.rayleigh = rayleigh;
  return t;
}

/// Modal receptance of the pinned–pinned Euler beam with a complex stiffness
/// EI(1 + iη) and Rayleigh damping αM + βK:
///   α(x_r, x_f, ω) = Σ_n (2/(mL)) sin(nπx_r/L) sin(nπx_f/L) / (ω_n²(1 + iη) + iω(α + βω_n²) − ω²),
///   ω_n = (nπ/L)² √(EI/m).
Complex modal_receptance(double xr, double xf, double omega, double eta, RayleighDamping r) {
  const double ei = 6.4e6, m = 60.0, L = 2.0;
  Complex sum = 0;
  for (int n = 1; n <= 20000; ++n) {
    const double k = n * kPi / L, wn2 = k * k * k * k * ei / m;
    sum += 2 / (m * L) * std::sin(k * xr) * std::sin(k * xf) /
           Complex(wn2 - omega * omega, eta * wn2 + omega * (r.mass + r.stiffness * wn2));
  }
  return sum;
}

TEST(RailDampingFrf, LossFactorAndRayleighMatchThePinnedPinnedModalSum) {
  const double f1 = std::pow(kPi / 2.0, 2) * std::sqrt(6.4e6 / 60.0) / (2 * kPi);  // 128.2 Hz
  const std::vector<double> f = {0.5 * f1, f1, 2.5 * f1, 4 * f1, 7 * f1};
  struct Case {
    double eta;
    RayleighDamping rayleigh;
  };
  for (const Case c : {Case{0.02, {}}, Case{0, {20.0, 1e-5}}, Case{0.05, {8.0, 3e-6}}}) {
    const Track t(pinned_rail(c.eta, c.rayleigh));
    const std::vector<Eigen::MatrixXcd> a = track_receptances(t, {0.6}, {1.0, 0.6}, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double w = 2 * kPi * f[i];
      for (int j = 0; j < 2; ++j) {
        const Complex exact = modal_receptance(j == 0 ? 1.0 : 0.6, 0.6, w, c.eta, c.rayleigh);
        EXPECT_LT(std::abs(a[i](0, j) - exact), 1e-4 * std::abs(exact))
            << "eta " << c.eta << " Rayleigh " << c.rayleigh.mass << ", " << c.rayleigh.stiffness << " f " << f[i]
            << ": " << a[i](0, j) << " vs " << exact;
      }
    }
    // At the first resonance the mid-span receptance is set by the damping alone.
    if (c.rayleigh.mass == 0) {
      const double w1 = 2 * kPi * f1;
      const Complex peak = 2 / (60.0 * 2.0) * std::sin(kPi * 0.6 / 2) / Complex(0, c.eta * w1 * w1);
      const auto r = track_receptance(t, 0.6, 1.0, {f1});
      EXPECT_NEAR(std::abs(r[0]), std::abs(peak), 0.01 * std::abs(peak));  // other modes: < 1 %
    }
  }
}

TEST(RailDampingFrf, TheInfiniteTrackCarriesTheLossFactorAndRayleigh) {
  // The periodic continuation of a long finite track with the same damping:
  // the two differ by the far ends' reflection only, and the damping changes
  // the infinite track's receptance (it is not dropped).
  TrackSpec spec = diff_track_a(200, 6);
  spec.rail_loss_factor = 0.05;
  spec.rayleigh = {2.0, 1e-6};
  const double mid = 100 * 0.65, above = mid + 0.325;
  const std::vector<double> f = {100, 950, 2000};
  const Track finite(spec);
  TrackSpec undamped = spec;
  undamped.rail_loss_factor = 0;
  undamped.rayleigh = {};
  // The reflection from the far ends, ≈ e^{−N Re μ₁} (theory §7.1: < 5 e^{−N Re μ₁}).
  const PropagationConstants mu = PeriodicTrack(periodic_cell(spec)).propagation_constants(f);
  for (double x : {mid, above}) {
    const auto inf = infinite_track_receptance(spec, x, x, f);
    const auto fin = track_receptance(finite, x, x, f);
    const auto plain = infinite_track_receptance(undamped, x, x, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double bound = std::max(5 * std::exp(-200 * mu.mu[i][0].real()), 1e-10);
      EXPECT_LT(std::abs(inf[i] - fin[i]), bound * std::abs(inf[i])) << x << " m, " << f[i] << " Hz";
      if (f[i] > 500) {
        EXPECT_GT(std::abs(inf[i] - plain[i]), 0.01 * std::abs(plain[i])) << f[i];
      }
    }
  }
  // With a ballast mass and the shear coupling between cells (β also on it).
  TrackSpec zhai = diff_track_a(200, 6);
  for (auto& s : zhai.supports) {
    s.ballast_mass = 300;
    s.subgrade = {80e6, 90e3};
    s.ballast_shear = {70e6, 80e3};
  }
  zhai.rail_loss_factor = 0.05;
  zhai.rayleigh = {2.0, 1e-6};
  const PropagationConstants mz = PeriodicTrack(periodic_cell(zhai)).propagation_constants(f);
  const auto inf = infinite_track_receptance(zhai, mid, mid, f);
  const auto fin = track_receptance(Track(zhai), mid, mid, f);
  for (std::size_t i = 0; i < f.size(); ++i)
    EXPECT_LT(std::abs(inf[i] - fin[i]), std::max(5 * std::exp(-200 * mz.mu[i][0].real()), 1e-10) * std::abs(inf[i]))
        << f[i];
}

TEST(JointFrf, WeldedJointIsTheContinuousRailAndAFreeJointTwoSeparateRails) {
  const double inf = std::numeric_limits<double>::infinity(), xj = 6.3;
  const std::vector<double> f = {0, 80, 450, 944, 2000};
  TrackSpec continuous = diff_track_a(20, 6), welded = continuous, free = continuous;
  continuous.extra_nodes = {xj};
  JointSpec j;
  j.position = xj;
  j.rotational_stiffness = j.shear_stiffness = inf;
  welded.joints = {j};
  j.rotational_stiffness = j.shear_stiffness = 0;
  free.joints = {j};
  const std::vector<double> x = {xj - 0.05, xj, xj + 0.02, 3.0, 9.0};
  const auto a = track_receptances(Track(continuous), x, x, f), b = track_receptances(Track(welded), x, x, f);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_LT((a[i] - b[i]).norm(), 1e-9 * a[i].norm()) << f[i] << " Hz";

  TrackSpec left = diff_track_a(20, 6);
  left.length = xj;
  left.right_end = RailEnd::free;
  left.supports.resize(10);  // sleepers up to 6.175 m
  const std::vector<double> xl = {1.0, 5.9, xj - 0.05, xj - 1e-9};
  const auto c = track_receptances(Track(free), xl, xl, f), d = track_receptances(Track(left), xl, xl, f);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_LT((c[i] - d[i]).norm(), 1e-9 * d[i].norm()) << f[i] << " Hz";
  // Nothing crosses a free joint.
  const auto e = track_receptances(Track(free), {xj - 0.05}, {xj, 8.0}, f);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(e[i].norm(), 0.0) << f[i] << " Hz";
}

TEST(JointFrf, InsulatedJointsRailEndIsTheMostFlexiblePoint) {
  // The track of examples/welded_and_insulated_joint.toml through the
  // library (its reader, [[track.joint]], comes with the input side): the
  // rail end at a fishplated 5 mm gap vs a plain mid-span, a sleeper and the
  // welded joint (= the same track without the welded joint, to 1e-9).
  TrackSpec t = diff_track_a(60, 6);
  JointSpec welded;
  welded.position = 13.0;
  welded.rotational_stiffness = welded.shear_stiffness = std::numeric_limits<double>::infinity();
  JointSpec insulated;
  insulated.position = 26.0;
  insulated.type = JointType::fishplate;
  insulated.gap = 0.005;
  insulated.rotational_stiffness = insulated.shear_stiffness = 0;
  insulated.bending_stiffness = 1.7e6;
  insulated.mass_per_length = 32;
  insulated.length = 0.6;
  insulated.bolt_stiffness = 500e6;
  insulated.bolts_per_side = 2;
  t.joints = {welded, insulated};
  const std::vector<double> x = {25.9975, 19.5, 19.175, 13.0};  // rail end, mid-span, sleeper, welded
  t.extra_nodes = x;
  const std::vector<double> f = {10, 100, 500, 1000};
  const auto a = track_receptances(Track(t), x, x, f);
  TrackSpec plain = t;  // without the welded joint (the insulated one reflects waves to 13 m at 500 Hz and above)
  plain.joints = {insulated};
  const auto b = track_receptances(Track(plain), {13.0}, {13.0}, f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_LT(std::abs(a[i](3, 3) - b[i](0, 0)), 1e-9 * std::abs(b[i](0, 0))) << f[i] << " Hz";
    RecordProperty("rail_end_over_midspan_" + std::to_string(static_cast<int>(f[i])) + "Hz",
                   std::to_string(std::abs(a[i](0, 0)) / std::abs(a[i](1, 1))));
  }
  // Static range: the rail end, held by the bar alone, is far more flexible
  // than a mid-span (measured: 2.01 times at 10 Hz, 2.10 at 100 Hz, 1.93 at 500 Hz).
  EXPECT_GT(std::abs(a[0](0, 0)), 1.5 * std::abs(a[0](1, 1)));
  EXPECT_GT(std::abs(a[1](0, 0)), 1.5 * std::abs(a[1](1, 1)));
  EXPECT_GT(std::abs(a[0](1, 1)), std::abs(a[0](2, 2)));
}

}  // namespace
}  // namespace raildyn
