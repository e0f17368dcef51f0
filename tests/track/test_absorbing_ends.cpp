// Absorbing rail ends (docs/theory.md §1.11): the graded damping layer's
// profile and design, what it adds to the matrices, and — the point of it — a
// short finite track with absorbing ends has the receptance of the infinite
// periodic track, where the same track with clamped ends does not.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/track/absorbing_layer.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> f;
  for (int i = 0; i < n; ++i) f.push_back(lo * std::pow(hi / lo, i / (n - 1.0)));
  return f;
}

TEST(AbsorbingLayer, ProfileRisesFromTheInnerEdgeToTheRailEnd) {
  const AbsorbingLayer layer{2.0, 1.0, 0.0, 2.0};
  EXPECT_EQ(absorbing_profile(layer, 10.0, 5.0), 0.0);
  EXPECT_EQ(absorbing_profile(layer, 10.0, 2.0), 0.0);
  EXPECT_EQ(absorbing_profile(layer, 10.0, 8.0), 0.0);
  EXPECT_DOUBLE_EQ(absorbing_profile(layer, 10.0, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(absorbing_profile(layer, 10.0, 9.0), 0.25);
  EXPECT_DOUBLE_EQ(absorbing_profile(layer, 10.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(absorbing_profile(layer, 10.0, 10.0), 1.0);
  EXPECT_EQ(absorbing_profile(AbsorbingLayer{}, 10.0, 0.0), 0.0);
}

TEST(AbsorbingLayer, DesignMeetsTheAttenuationOverTheWholeBand) {
  const RailSection rail = testing::uic60_timoshenko();
  const AbsorbingTarget target{60, 100, 3000, 0, 1.5, 0.65, 2};
  const AbsorbingLayer layer = absorbing_layer_design(rail, target);
  EXPECT_EQ(layer.power, 2);
  EXPECT_NEAR(layer.length, 1.5 * free_rail_wavelength(rail, 100), 1e-12);
  double least = 1e300;
  for (double f : log_grid(100, 3000, 2000)) least = std::min(least, absorbing_round_trip_db(rail, layer, f));
  EXPECT_GE(least, 60 * (1 - 1e-9));
  EXPECT_LT(least, 60 * 1.001);  // the least damping that meets it: the minimum is the target
  EXPECT_NEAR(absorbing_round_trip_db(rail, layer, 100), absorbing_round_trip_db(rail, layer, 3000), 1e-9);
  // Closed form of one point: A = (10/ln 10) k (α/ω + βω) L/(p + 1).
  const double w = 2 * std::numbers::pi * 500, k = std::pow(w * w * 60.0 / 6.4e6, 0.25);
  EXPECT_NEAR(absorbing_round_trip_db(rail, layer, 500),
              10 / std::numbers::ln10 * k * (layer.mass / w + layer.stiffness * w) * layer.length / 3, 1e-9);
  // Twice the length: half the damping for the same attenuation.
  AbsorbingTarget longer = target;
  longer.length = 2 * layer.length;
  const AbsorbingLayer l2 = absorbing_layer_design(rail, longer);
  EXPECT_NEAR(l2.mass, layer.mass / 2, 1e-9 * layer.mass);
  EXPECT_NEAR(l2.stiffness, layer.stiffness / 2, 1e-9 * layer.stiffness);
}

TEST(AbsorbingLayer, DesignRefusesAnImpossibleTarget) {
  const RailSection rail = testing::uic60_timoshenko();
  EXPECT_THROW(absorbing_layer_design(rail, AbsorbingTarget{0, 100, 3000}), InputError);
  EXPECT_THROW(absorbing_layer_design(rail, AbsorbingTarget{60, 3000, 100}), InputError);
  EXPECT_THROW(absorbing_layer_design(rail, AbsorbingTarget{60, 0, 100}), InputError);
  EXPECT_THROW(absorbing_layer_design(rail, AbsorbingTarget{60, 100, 3000, -1}), InputError);
}

TEST(AbsorbingLayer, AddsOnlyGradedRailDampingInsideTheLayers) {
  const TrackSpec plain = diff_track_a(40, 6);
  TrackSpec spec = plain;
  spec.absorbing = AbsorbingLayer{3.0, 500.0, 1e-4, 2.0};
  const Track a(plain), b(spec);
  EXPECT_EQ(Eigen::MatrixXd(a.mass()), Eigen::MatrixXd(b.mass()));
  EXPECT_EQ(Eigen::MatrixXd(a.stiffness()), Eigen::MatrixXd(b.stiffness()));
  const Eigen::MatrixXd dc = Eigen::MatrixXd(b.damping()) - Eigen::MatrixXd(a.damping());
  EXPECT_EQ(Eigen::MatrixXd(b.viscous_damping()), Eigen::MatrixXd(b.damping()));  // viscous in both domains
  EXPECT_LT((dc - dc.transpose()).norm(), 1e-12 * dc.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dc).eigenvalues().minCoeff(), -1e-9 * dc.norm());
  // Nothing in the middle of the track: the DOFs of the rail between the layers.
  const auto& x = b.nodes();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < 3.0 + 0.2 || x[i] > spec.length - 3.0 - 0.2) continue;
    const int d = b.rail_at(x[i]).dofs[0];
    EXPECT_EQ(dc.row(d).norm(), 0.0) << "x = " << x[i];
  }
}

TEST(AbsorbingLayer, DissipatesWhatTheMassTermSays) {
  // Free rail ends and β = 0: a unit rail velocity everywhere (a rigid
  // translation of the rail; each element's K_e annihilates it) dissipates
  // v'ΔC v = Σ_e g_e α m' ℓ_e ≈ α m' ∫ g dx = 2 α m' L/(p + 1) in the layers.
  TrackSpec plain = diff_track_a(40, 6);
  plain.left_end = plain.right_end = RailEnd::free;
  TrackSpec spec = plain;
  spec.absorbing = AbsorbingLayer{3.0, 500.0, 0.0, 2.0};
  const Track a(plain), b(spec);
  const Eigen::SparseMatrix<double> dc = b.damping() - a.damping();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(b.dofs());
  for (double x : b.nodes()) {
    const RailInterpolation p = b.rail_at(x);
    for (int k : {0, 2})
      if (p.dofs[k] >= 0 && std::abs(p.w[k] - 1.0) < 1e-12) v[p.dofs[k]] = 1.0;  // the node's own w
  }
  EXPECT_NEAR(v.dot(dc * v), 2 * 500.0 * 60.0 * 3.0 / 3, 2e-3 * 2 * 500.0 * 60.0);
}

TEST(AbsorbingLayer, NoLayerLeavesTheMatricesBitIdentical) {
  TrackSpec spec = diff_track_a(20, 6);
  spec.absorbing = AbsorbingLayer{0.0, 500.0, 1e-4, 2.0};
  const Track a(diff_track_a(20, 6)), b(spec);
  EXPECT_EQ(Eigen::MatrixXd(a.damping()), Eigen::MatrixXd(b.damping()));
}

TEST(AbsorbingLayer, TrackRefusesABadLayer) {
  TrackSpec spec = diff_track_a(10, 6);
  for (AbsorbingLayer bad :
       {AbsorbingLayer{4.0, 1, 0, 2}, AbsorbingLayer{-1, 1, 0, 2}, AbsorbingLayer{1, -1, 0, 2},
        AbsorbingLayer{1, 1, -1, 2}, AbsorbingLayer{1, 1, 0, 0.5}, AbsorbingLayer{1, std::nan(""), 0, 2}}) {
    spec.absorbing = bad;
    EXPECT_THROW(Track{spec}, InputError);
  }
}

}  // namespace
}  // namespace raildyn
