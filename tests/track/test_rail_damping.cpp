// The rail's loss factor and Rayleigh damping as matrices (docs/theory.md
// §1.10): D = η K_rail, C_visc = C_supports + αM + βK, C = C_visc + η/ω_ref K_rail.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;

double rel(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

TEST(RailDamping, WithoutLossFactorAndRayleighTheMatricesAreUnchanged) {
  const Track t(diff_track_a(20, 6));
  EXPECT_EQ(t.structural_damping().nonZeros(), 0);
  EXPECT_EQ(t.structural_damping().rows(), t.dofs());
  EXPECT_EQ(&t.viscous_damping(), &t.damping());
}

TEST(RailDamping, StructuralDampingIsTheLossFactorTimesTheRailsStrainEnergy) {
  // uᵀ D u = η uᵀ K_rail u, and uᵀ K_rail u = uᵀ K u minus the supports'
  // spring energy Σ k_p (w_i − z_s,i)² + k_b z_s,i², computed here from the
  // support DOFs: K_rail is the rail's beam elements alone.
  TrackSpec spec = diff_track_a(20, 6);
  spec.rail_loss_factor = 0.02;
  const Track t(spec);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  Eigen::VectorXd load = Eigen::VectorXd::Zero(t.dofs());
  const RailInterpolation p = t.rail_at(6.3);
  for (int i = 0; i < 4; ++i) load[p.dofs[i]] += 1e5 * p.w[i];
  const Eigen::VectorXd u = k.solve(load);
  double supports = 0;
  for (int i = 0; i < t.supports(); ++i) {
    const double w = u[t.support_rail_dof(i)], z = u[t.sleeper_dof(i)];
    supports += 120e6 * (w - z) * (w - z) + 100e6 * z * z;
  }
  const double total = u.dot(t.stiffness() * u), rail = total - supports;
  EXPECT_GT(rail, 0.1 * total);
  EXPECT_NEAR(u.dot(t.structural_damping() * u), 0.02 * rail, 1e-9 * 0.02 * rail);
  // The structural damping is symmetric and only on rail DOFs.
  EXPECT_LT(rel(Eigen::SparseMatrix<double>(t.structural_damping().transpose()), t.structural_damping()), 1e-15);
  for (int i = 0; i < t.supports(); ++i) EXPECT_EQ(t.structural_damping().col(t.sleeper_dof(i)).norm(), 0.0);
}

TEST(RailDamping, TimeDomainDampingAddsRayleighAndTheLossFactorsViscousEquivalent) {
  const TrackSpec plain = diff_track_a(20, 6);
  TrackSpec spec = plain;
  spec.rail_loss_factor = 0.03;
  spec.loss_factor_frequency = 800;
  spec.rayleigh = {5.0, 2e-6};
  const Track t0(plain), t(spec);
  // Nothing else changes: M and K are those of the undamped track.
  EXPECT_EQ((t.mass() - t0.mass()).norm(), 0.0);
  EXPECT_EQ((t.stiffness() - t0.stiffness()).norm(), 0.0);
  const Eigen::SparseMatrix<double> cv = t0.damping() + 5.0 * t0.mass() + 2e-6 * t0.stiffness();
  EXPECT_LT(rel(t.viscous_damping(), cv), 1e-15);
  const double omega_ref = 2 * std::numbers::pi * 800;
  const Eigen::SparseMatrix<double> c = cv + (1 / omega_ref) * t.structural_damping();
  EXPECT_LT(rel(t.damping(), c), 1e-15);
  // At f_ref the viscous equivalent dissipates what the loss factor does: ω_ref (η/ω_ref) K_rail = η K_rail.
  EXPECT_LT(rel(Eigen::SparseMatrix<double>(omega_ref * (t.damping() - t.viscous_damping())), t.structural_damping()),
            1e-12);
  // Rayleigh alone: no structural damping, C_visc = C.
  spec.rail_loss_factor = 0;
  const Track r(spec);
  EXPECT_EQ(r.structural_damping().nonZeros(), 0);
  EXPECT_LT(rel(r.damping(), cv), 1e-15);
}

TEST(RailDamping, RejectsNegativeOrNonFiniteCoefficients) {
  auto rejects = [](TrackSpec t, const std::string& part) {
    try {
      const Track track(t);
      ADD_FAILURE() << "accepted, expected: " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  TrackSpec t = diff_track_a(10, 4);
  t.rail_loss_factor = -0.01;
  rejects(t, "rail loss factor");
  t.rail_loss_factor = std::nan("");
  rejects(t, "rail loss factor");
  t.rail_loss_factor = 0.01;
  t.loss_factor_frequency = 0;
  rejects(t, "reference frequency");
  t.loss_factor_frequency = 1000;
  t.rayleigh.mass = -1;
  rejects(t, "mass coefficient");
  t.rayleigh.mass = 0;
  t.rayleigh.stiffness = std::numeric_limits<double>::infinity();
  rejects(t, "stiffness coefficient");
}

}  // namespace
}  // namespace raildyn
