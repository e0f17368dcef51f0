// Assembled track: statics against the Winkler beam, FRFs against the
// pinned–pinned closed forms, Euler vs Timoshenko.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;

/// Static rail deflection at x_r under a point force P at x_f.
double static_deflection(const Track& t, double x_f, double x_r, double p) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  const RailInterpolation f = t.rail_at(x_f), r = t.rail_at(x_r);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(t.dofs());
  for (int i = 0; i < 4; ++i)
    if (f.dofs[i] >= 0) load[f.dofs[i]] += p * f.w[i];
  const Eigen::VectorXd u = k.solve(load);
  return t.rail_value(u, r) + t.bubble(r, f) * p;
}

TEST(Track, StaticDeflectionMatchesWinklerBeamForCloseSupports) {
  // Euler rail on supports every 0.1 m: k_s = 20 MN/m per support in series,
  // foundation modulus k_f = k_s/s = 200 MN/m². Winkler: w(x) = Pβ/(2k_f)
  // e^{-βx}(cos βx + sin βx), β = (k_f/4EI)^{1/4}.
  TrackSpec t;
  t.rail_model = RailModel::euler_bernoulli;
  t.section = {6.4e6, 60.0, 0.0, 0.0};
  SupportSpec s;
  s.pad = {40e6, 0};
  s.sleeper_mass = 10;
  s.ballast = {40e6, 0};
  t.supports = uniform_supports(400, 0.1, s);
  t.length = 40.0;
  t.elements_per_bay = 2;
  const Track track(t);
  const double kf = 20e6 / 0.1, beta = std::pow(kf / (4 * 6.4e6), 0.25), p = 100e3;
  auto winkler = [&](double x) {
    return p * beta / (2 * kf) * std::exp(-beta * x) * (std::cos(beta * x) + std::sin(beta * x));
  };
  for (double x0 : {20.05, 20.0}) {  // above a support, at mid-span
    EXPECT_NEAR(static_deflection(track, x0, x0, p), winkler(0), 0.005 * winkler(0)) << "load at " << x0;
    EXPECT_NEAR(static_deflection(track, x0, x0 + 1.0, p), winkler(1.0), 0.01 * winkler(0)) << "load at " << x0;
  }
}

TEST(Track, StaticDeflectionIsContinuousAndConvergedAlongTheBay) {
  // The exact static deflection under the load (bubble compliance) makes the
  // influence line independent of the mesh: 3 and 12 elements per bay agree.
  const Track coarse(diff_track_a(60, 3)), fine(diff_track_a(60, 12));
  for (double x = 19.5; x < 20.2; x += 0.0371) {
    const double a = static_deflection(coarse, x, x, 1e5), b = static_deflection(fine, x, x, 1e5);
    EXPECT_NEAR(a, b, 2e-3 * b) << "x = " << x;
  }
}

TEST(Track, LocalDeflectionInsideTheLoadedElementIsExactInStatics) {
  // Coarse mesh + element Green's function vs a mesh with nodes at both points.
  for (RailModel model : {RailModel::timoshenko, RailModel::euler_bernoulli}) {
    const TrackSpec coarse = diff_track_a(40, 3, model);
    for (auto [xf, xr] : {std::pair{13.02, 13.02}, {13.02, 13.11}, {13.11, 13.02}, {12.99, 13.05}}) {
      TrackSpec fine = coarse;
      fine.extra_nodes = {xf, xr};
      const double a = static_deflection(Track(coarse), xf, xr, 1e5), b = static_deflection(Track(fine), xf, xr, 1e5);
      EXPECT_NEAR(a, b, 1e-9 * b) << "force at " << xf << ", response at " << xr;
    }
  }
}

TEST(Track, ExtraNodesAreMeshNodes) {
  TrackSpec t = diff_track_a(10, 4);
  t.extra_nodes = {1.0, 2.0005, 0.3255};  // the last is within 1 mm of a sleeper: not added
  const Track track(t);
  int found = 0;
  for (double x : track.nodes()) found += (x == 1.0) + (x == 2.0005);
  EXPECT_EQ(found, 2);
  EXPECT_EQ(track.supports(), 10);
}

// The readers check the mesh against the bending wavelength without assembling
// a Track (rail_mesh_nodes / RailMeshSegments): both must give what Track builds.
TEST(Track, MeshWithoutAssemblyIsTheTracksMesh) {
  for (int epb : {1, 3, 6, 11}) {
    TrackSpec t = diff_track_a(12, epb);
    t.extra_nodes = {0.1, 1.0, 2.0005, 0.3255, 7.77};
    const Track track(t);
    std::vector<int> support_nodes;
    EXPECT_EQ(rail_mesh_nodes(t, &support_nodes), track.nodes()) << "elements_per_bay " << epb;
    ASSERT_EQ(support_nodes.size(), t.supports.size());
    for (std::size_t i = 0; i < support_nodes.size(); ++i)
      EXPECT_EQ(track.nodes()[support_nodes[i]], t.supports[i].position);
    double longest = 0;
    for (std::size_t i = 1; i < track.nodes().size(); ++i)
      longest = std::max(longest, track.nodes()[i] - track.nodes()[i - 1]);
    EXPECT_NEAR(RailMeshSegments(t).longest_element(epb), longest, 1e-12) << "elements_per_bay " << epb;
  }
}
/// Frequency of the largest |receptance| in [lo, hi] on a 1 Hz grid.
double peak_frequency(const Track& t, double x, double lo, double hi) {
  std::vector<double> f;
  for (double v = lo; v <= hi; v += 1.0) f.push_back(v);
  const auto r = track_receptance(t, x, x, f);
  std::size_t best = 0;
  for (std::size_t i = 1; i < r.size(); ++i)
    if (std::abs(r[i]) > std::abs(r[best])) best = i;
  return f[best];
}

/// First bending frequency of a simply supported span L [Hz].
double pinned_pinned(const RailSection& s, double span, bool timoshenko) {
  const double k = std::numbers::pi / span;
  if (!timoshenko) return k * k * std::sqrt(s.bending_stiffness / s.mass_per_length) / (2 * std::numbers::pi);
  // Timoshenko: ρI m/κGA ω⁴ − (m + k²ρI + k² EI m/κGA) ω² + EI k⁴ = 0, lower root.
  const double a = s.rotary_inertia * s.mass_per_length / s.shear_stiffness;
  const double b = s.mass_per_length + k * k * s.rotary_inertia +
                   k * k * s.bending_stiffness * s.mass_per_length / s.shear_stiffness;
  const double c = s.bending_stiffness * k * k * k * k;
  const double w2 = (b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
  return std::sqrt(w2) / (2 * std::numbers::pi);
}

TEST(Track, MidSpanReceptancePeaksAtThePinnedPinnedFrequency) {
  // Seed 002 rail, 0.65 m bays. The mid-span receptance peaks close to the
  // pinned–pinned frequency of one span: Euler ≈ 1214 Hz, Timoshenko ≈ 944 Hz.
  const double mid = 50 * 0.65;  // mid-span (cells are centred on sleepers)
  for (RailModel model : {RailModel::euler_bernoulli, RailModel::timoshenko}) {
    const bool tim = model == RailModel::timoshenko;
    const Track t(diff_track_a(100, 8, model));
    const double pp = pinned_pinned(testing::uic60_timoshenko(), 0.65, tim);
    const double peak = peak_frequency(t, mid, 0.8 * pp, 1.3 * pp);
    EXPECT_NEAR(peak, pp, 0.06 * pp) << (tim ? "Timoshenko" : "Euler") << " peak " << peak << " Hz vs " << pp;
    RecordProperty(tim ? "timoshenko_peak_Hz" : "euler_peak_Hz", std::to_string(peak));
    // Above the sleeper the pinned–pinned mode has a node: no peak there, the
    // receptance is lower than at mid-span.
    const auto at_sleeper = track_receptance(t, mid + 0.325, mid + 0.325, {peak});
    const auto at_mid = track_receptance(t, mid, mid, {peak});
    EXPECT_LT(std::abs(at_sleeper[0]), 0.5 * std::abs(at_mid[0]));
  }
}

TEST(Track, EulerAndTimoshenkoAgreeAtLowFrequencyAndDifferNearPinnedPinned) {
  // Below the track resonances the two rails differ only by the shear
  // deflection of UIC60 (≈ 5 % of the receptance above a sleeper for this
  // track); near pinned–pinned the Timoshenko resonance is ≥ 15 % lower.
  const double x = 50 * 0.65 + 0.325;
  const Track e(diff_track_a(100, 8, RailModel::euler_bernoulli)), t(diff_track_a(100, 8, RailModel::timoshenko));
  for (double f : {0.0, 20.0, 80.0}) {
    const auto re = track_receptance(e, x, x, {f}), rt = track_receptance(t, x, x, {f});
    EXPECT_NEAR(std::abs(rt[0]), std::abs(re[0]), 0.07 * std::abs(re[0])) << f << " Hz";
    EXPECT_GT(std::abs(rt[0]), std::abs(re[0])) << "shear adds flexibility";
  }
  const double mid = 50 * 0.65;
  EXPECT_LT(peak_frequency(t, mid, 700, 1500), 0.85 * peak_frequency(e, mid, 700, 1500));
}

TEST(Track, TimoshenkoWithRigidShearAndNoRotaryInertiaIsEuler) {
  TrackSpec stiff = diff_track_a(40, 6, RailModel::timoshenko);
  stiff.section.shear_stiffness = 1e16;
  stiff.section.rotary_inertia = 0;
  TrackSpec euler = diff_track_a(40, 6, RailModel::euler_bernoulli);
  euler.section.rotary_inertia = 0;
  const Track a(stiff), b(euler);
  const auto ra = track_receptance(a, 13.1, 13.1, {0, 300, 1200, 2500});
  const auto rb = track_receptance(b, 13.1, 13.1, {0, 300, 1200, 2500});
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_LT(std::abs(ra[i] - rb[i]), 1e-6 * std::abs(rb[i]));
}

TEST(Track, PinnedPinnedFrequencyConvergesUnderRefinement) {
  const double mid = 50 * 0.65;
  const double f4 = peak_frequency(Track(diff_track_a(100, 4)), mid, 800, 1200);
  const double f8 = peak_frequency(Track(diff_track_a(100, 8)), mid, 800, 1200);
  const double f16 = peak_frequency(Track(diff_track_a(100, 16)), mid, 800, 1200);
  EXPECT_LE(std::abs(f16 - f8), std::abs(f8 - f4) + 1.0);
  EXPECT_LE(std::abs(f16 - f8), 0.005 * f16);
}

TEST(Track, TransferReceptanceIsReciprocal) {
  const Track t(diff_track_a(60, 6));
  const auto a = track_receptance(t, 18.0, 20.3, {50, 400, 1100});
  const auto b = track_receptance(t, 20.3, 18.0, {50, 400, 1100});
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT(std::abs(a[i] - b[i]), 1e-9 * std::abs(a[i]));
}

TEST(Track, DofCountFollowsTheLayout) {
  // 10 bays × 4 elements: 41 nodes × 2 − clamped ends (2 × 2) + 10 sleepers.
  const Track t(diff_track_a(10, 4));
  EXPECT_EQ(t.elements(), 40);
  EXPECT_EQ(t.dofs(), 41 * 2 - 4 + 10);
  EXPECT_THROW(t.rail_at(-0.1), std::out_of_range);
  EXPECT_THROW(t.rail_at(6.6), std::out_of_range);
}

TEST(Track, RejectsNonPhysicalSpecs) {
  TrackSpec t = diff_track_a(10, 4);
  t.supports[3].pad.stiffness = -1;
  EXPECT_THROW(Track{t}, raildyn::InputError);
  t = diff_track_a(10, 4);
  t.supports[2].sleeper_mass = 0;
  EXPECT_THROW(Track{t}, raildyn::InputError);
  t = diff_track_a(10, 4);
  t.section.shear_stiffness = 0;
  EXPECT_THROW(Track{t}, raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
