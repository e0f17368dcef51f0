// Complex modes of the damped track (solver/complex_modes.hpp): shift-invert
// Krylov–Schur vs the dense state-space solution, closed forms for
// proportional and zero damping, over-damped real modes with a singular mass
// matrix (massless DOFs), and the receptance rebuilt by complex modal
// superposition vs the direct solve (docs/theory.md §9.1, docs/validation.md).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/solver/complex_modes.hpp"
#include "raildyn/solver/modes.hpp"

#include "../support/cases.hpp"
#include "../support/cli.hpp"
#include "../support/track_b.hpp"

namespace {

using namespace raildyn;
using SpMat = Eigen::SparseMatrix<double>;
using cd = std::complex<double>;
constexpr double two_pi = 2 * std::numbers::pi;

/// Every dense mode inside the region of `cm` has a sparse counterpart with the
/// same eigenvalue (relative `tol`) and, where it is well separated, the same
/// normalised shape; and nothing else was returned.
void expect_same_modes(const ComplexModes& dense, const ComplexModes& cm, double f_min, double f_max, double tol) {
  const double wa = two_pi * f_min, wb = two_pi * f_max;
  int pairs = 0, real = 0;
  for (const ComplexMode& d : dense.pairs) {
    if (d.lambda.imag() < wa || d.lambda.imag() > wb || -d.lambda.real() > cm.decay_max) continue;
    ++pairs;
    double best = HUGE_VAL, gap = HUGE_VAL;
    const ComplexMode* match = nullptr;
    for (const ComplexMode& s : cm.pairs) {
      const double e = std::abs(s.lambda - d.lambda) / std::abs(d.lambda);
      if (e < best) {
        best = e;
        match = &s;
      }
    }
    for (const ComplexMode& o : dense.pairs)
      if (&o != &d) gap = std::min(gap, std::abs(o.lambda - d.lambda) / std::abs(d.lambda));
    ASSERT_NE(match, nullptr);
    EXPECT_LE(best, tol) << "lambda = " << d.lambda;
    if (gap > 1e-3) {
      EXPECT_LE((match->shape - d.shape).norm(), 1e-6 * d.shape.norm()) << "lambda = " << d.lambda;
    }
  }
  for (const ComplexMode& d : dense.real) {
    if (-d.lambda.real() < wa || -d.lambda.real() > cm.real_max) continue;
    ++real;
    double best = HUGE_VAL;
    for (const ComplexMode& s : cm.real) best = std::min(best, std::abs(s.lambda - d.lambda) / std::abs(d.lambda));
    EXPECT_LE(best, tol) << "lambda = " << d.lambda;
  }
  EXPECT_EQ(static_cast<int>(cm.pairs.size()), pairs);
  EXPECT_EQ(static_cast<int>(cm.real.size()), real);
}

TEST(ComplexModes, SparseAgreesWithDenseStateSpaceOnAShortTrack) {
  const Track track(raildyn::testing::diff_track_a(8));
  ComplexModeOptions o;
  o.f_max = 3000;
  o.nev = 12;  // several shifts
  const ComplexModes cm = complex_modes(track, o);
  const ComplexModes dense = dense_complex_modes(track.mass(), track.damping(), track.stiffness());
  EXPECT_GT(cm.shifts, 2);
  ASSERT_GT(cm.pairs.size(), 20u);
  EXPECT_TRUE(cm.real.empty());  // track A: no over-damped mode
  expect_same_modes(dense, cm, 0, 3000, 1e-8);
  EXPECT_LE(cm.max_backward_error, 1e-12);
  for (const ComplexMode& m : cm.pairs) {
    EXPECT_GT(m.damping_ratio(), 0);
    EXPECT_LT(m.damping_ratio(), 0.4);
    EXPECT_NEAR(m.natural_frequency() * m.natural_frequency(),
                m.damped_frequency() * m.damped_frequency() + std::pow(m.lambda.real() / two_pi, 2),
                1e-9 * m.natural_frequency() * m.natural_frequency());
    // Normalisation φᵀ(2λM + C)φ = 1.
    const cd a = (m.shape.transpose() *
                  (2.0 * m.lambda * (track.mass().cast<cd>() * m.shape) + track.damping().cast<cd>() * m.shape))
                     .value();
    EXPECT_NEAR(std::abs(a - 1.0), 0, 1e-10);
  }
}

TEST(ComplexModes, BandWithFminSkipsLowerModes) {
  const Track track(raildyn::testing::diff_track_a(8));
  ComplexModeOptions o;
  o.f_min = 300;
  o.f_max = 1500;
  const ComplexModes cm = complex_modes(track, o);
  const ComplexModes dense = dense_complex_modes(track.mass(), track.damping(), track.stiffness());
  expect_same_modes(dense, cm, 300, 1500, 1e-8);
  ASSERT_FALSE(cm.pairs.empty());
  EXPECT_GE(cm.pairs.front().damped_frequency(), 300);
  EXPECT_LE(cm.pairs.back().damped_frequency(), 1500);
}

TEST(ComplexModes, RayleighDampingFollowsTheRealModesInClosedForm) {
  const Track track(raildyn::testing::diff_track_a(8));
  const double a = 40, b = 2e-6;  // C = aM + bK: ζ = a/2ω + bω/2
  const SpMat C = a * track.mass() + b * track.stiffness();
  ComplexModeOptions o;
  o.f_max = 2500;
  const ComplexModes cm = complex_modes(track.mass(), C, track.stiffness(), o);
  const Modes real = dense_modes(track.mass(), track.stiffness());
  int expected = 0;
  for (Eigen::Index j = 0; j < real.omega.size(); ++j) {
    const double w = real.omega(j), zeta = a / (2 * w) + b * w / 2, wd = w * std::sqrt(1 - zeta * zeta);
    if (wd > two_pi * 2500) continue;
    ++expected;
    const cd lambda(-zeta * w, wd);
    double best = HUGE_VAL;
    const ComplexMode* m = nullptr;
    for (const ComplexMode& c : cm.pairs)
      if (std::abs(c.lambda - lambda) < best) {
        best = std::abs(c.lambda - lambda);
        m = &c;
      }
    ASSERT_NE(m, nullptr);
    EXPECT_LE(best, 1e-8 * w) << "mode " << j + 1;
    EXPECT_NEAR(m->damping_ratio(), zeta, 1e-8) << "mode " << j + 1;
    // The shape is the real mode ψ (ψᵀMψ = 1) times 1/√(2iω_d).
    const double sep = std::min(j > 0 ? w - real.omega(j - 1) : HUGE_VAL,
                                j + 1 < real.omega.size() ? real.omega(j + 1) - w : HUGE_VAL);
    if (sep > 1e-4 * w) {
      const Eigen::VectorXcd psi = real.shapes.col(j).cast<cd>() / std::sqrt(cd(0, 2 * wd));
      const double e = std::min((m->shape - psi).norm(), (m->shape + psi).norm());
      EXPECT_LE(e, 1e-6 * psi.norm()) << "mode " << j + 1;
    }
  }
  EXPECT_EQ(static_cast<int>(cm.pairs.size()), expected);
  EXPECT_GT(expected, 20);
}

TEST(ComplexModes, WithoutDampingTheEigenvaluesArePlusMinusIOmega) {
  const Track track(raildyn::testing::diff_track_a(10));
  const SpMat C(track.dofs(), track.dofs());
  ComplexModeOptions o;
  o.f_max = 2000;
  const ComplexModes cm = complex_modes(track.mass(), C, track.stiffness(), o);
  ModeOptions mo;
  mo.f_max = 2000;
  const Modes real = sparse_modes(track.mass(), track.stiffness(), mo);
  ASSERT_EQ(static_cast<Eigen::Index>(cm.pairs.size()), real.omega.size());
  for (std::size_t j = 0; j < cm.pairs.size(); ++j) {
    const double w = real.omega(static_cast<Eigen::Index>(j));
    EXPECT_NEAR(cm.pairs[j].lambda.real(), 0, 1e-9 * w);
    EXPECT_NEAR(cm.pairs[j].lambda.imag(), w, 1e-9 * w);
    EXPECT_NEAR(cm.pairs[j].damping_ratio(), 0, 1e-9);
  }
}

/// n uncoupled units: mass m on a spring k1 to the ground, and a Maxwell arm
/// (spring k2 to a massless node, dashpot c from it to the ground).
struct MaxwellUnits {
  SpMat M, C, K;
  std::vector<double> m, k1, k2, c;
};

MaxwellUnits maxwell_units(int units) {
  MaxwellUnits s;
  std::vector<Eigen::Triplet<double>> tm, tc, tk;
  for (int i = 0; i < units; ++i) {
    const double m = 10 + 3 * i, k1 = 1e6 * (1 + 0.2 * i), k2 = 4e6 * (1 + 0.1 * i), c = 2e3 * (1 + 0.3 * i);
    const int x = 2 * i, y = 2 * i + 1;  // mass, massless node
    tm.emplace_back(x, x, m);
    tk.emplace_back(x, x, k1 + k2);
    tk.emplace_back(x, y, -k2);
    tk.emplace_back(y, x, -k2);
    tk.emplace_back(y, y, k2);
    tc.emplace_back(y, y, c);
    s.m.push_back(m);
    s.k1.push_back(k1);
    s.k2.push_back(k2);
    s.c.push_back(c);
  }
  const int n = 2 * units;
  s.M.resize(n, n);
  s.C.resize(n, n);
  s.K.resize(n, n);
  s.M.setFromTriplets(tm.begin(), tm.end());
  s.C.setFromTriplets(tc.begin(), tc.end());
  s.K.setFromTriplets(tk.begin(), tk.end());
  return s;
}

TEST(ComplexModes, MasslessMaxwellArmGivesTheOverdampedRealRootOfTheCubic) {
  // det Q(λ) of a unit = (mλ² + k1 + k2)(cλ + k2) − k2² = mcλ³ + mk2λ² + c(k1 + k2)λ + k1k2:
  // three finite eigenvalues (M singular), one real and one pair.
  const MaxwellUnits s = maxwell_units(8);
  ComplexModeOptions o;
  o.f_max = 200;
  o.decay_max = 3000;
  o.real_max = 3000;
  o.nev = 4;
  const ComplexModes cm = complex_modes(s.M, s.C, s.K, o);
  ASSERT_EQ(cm.real.size(), 8u);
  ASSERT_EQ(cm.pairs.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const double m = s.m[i], k1 = s.k1[i], k2 = s.k2[i], c = s.c[i];
    const auto p = [&](double l) { return ((m * c * l + m * k2) * l + c * (k1 + k2)) * l + k1 * k2; };
    // The real root by bisection on [−k2/c·10, 0] (p(0) > 0, p(−∞) < 0).
    double lo = -10 * k2 / c, hi = 0;
    ASSERT_LT(p(lo), 0);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (p(mid) < 0 ? lo : hi) = mid;
    }
    const double root = 0.5 * (lo + hi);
    bool found = false;
    for (const ComplexMode& r : cm.real) found = found || std::abs(r.lambda.real() - root) <= 1e-9 * std::abs(root);
    EXPECT_TRUE(found) << "unit " << i << " real root " << root;
  }
  // Each pair is a root of its unit's cubic.
  for (const ComplexMode& pm : cm.pairs) {
    double best = HUGE_VAL;
    for (std::size_t i = 0; i < 8; ++i) {
      const cd l = pm.lambda;
      const cd v =
          ((s.m[i] * s.c[i] * l + s.m[i] * s.k2[i]) * l + s.c[i] * (s.k1[i] + s.k2[i])) * l + s.k1[i] * s.k2[i];
      best = std::min(best, std::abs(v) / (s.k1[i] * s.k2[i]));
    }
    EXPECT_LE(best, 1e-9) << pm.lambda;
  }
  for (const ComplexMode& r : cm.real) EXPECT_DOUBLE_EQ(r.damping_ratio(), 1.0);
}

TEST(ComplexModes, TrackModelBHasOverdampedRealModesAndMatchesTheDenseSolution) {
  const Track track(raildyn::testing::diff_track_b(6));
  ASSERT_GT(track.massless_dofs(), 0);
  ComplexModeOptions o;
  o.f_max = 3000;
  o.real_max = 1e4;  // both groups of real modes (pad and ballast internal nodes)
  o.nev = 16;
  const ComplexModes cm = complex_modes(track, o);
  const ComplexModes dense = dense_complex_modes(track.mass(), track.damping(), track.stiffness());
  expect_same_modes(dense, cm, 0, 3000, 1e-8);
  EXPECT_GE(static_cast<int>(cm.real.size()), 2 * 6 - 2);
  for (const ComplexMode& r : cm.real) {
    EXPECT_LT(r.lambda.real(), 0);
    EXPECT_LE(r.backward_error, 1e-12);
  }
}

/// max |H_modal − H_direct| / max |H_direct| over `dofs` at `f` [Hz].
double superposition_error(const SpMat& M, const SpMat& C, const SpMat& K, const ComplexModes& modes,
                           const std::vector<int>& dofs, double f) {
  const double w = two_pi * f;
  const Eigen::SparseMatrix<cd> Z = K.cast<cd>() + cd(0, w) * C.cast<cd>() - (w * w) * M.cast<cd>();
  Eigen::SparseLU<Eigen::SparseMatrix<cd>> lu(Z);
  Eigen::MatrixXcd direct(dofs.size(), dofs.size());
  for (std::size_t j = 0; j < dofs.size(); ++j) {
    Eigen::VectorXcd e = Eigen::VectorXcd::Zero(K.rows());
    e(dofs[j]) = 1;
    const Eigen::VectorXcd u = lu.solve(e);
    for (std::size_t i = 0; i < dofs.size(); ++i)
      direct(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = u(dofs[i]);
  }
  const Eigen::MatrixXcd modal = modal_receptance(modes, w, dofs);
  return (modal - direct).cwiseAbs().maxCoeff() / direct.cwiseAbs().maxCoeff();
}

TEST(ComplexModes, ModalSuperpositionOfAllModesIsTheDirectReceptance) {
  for (const bool model_b : {false, true}) {
    const Track track(model_b ? raildyn::testing::diff_track_b(6) : raildyn::testing::diff_track_a(6));
    const ComplexModes all = dense_complex_modes(track.mass(), track.damping(), track.stiffness());
    const int rail = track.rail_at(0.5 * track.spec().length).dofs(0);
    std::vector<int> dofs{rail, track.rail_at(track.spec().supports[2].position).dofs(0), track.sleeper_dof(2)};
    if (model_b) dofs.push_back(track.pad_node_dof(2));
    for (double f : {20.0, 117.0, 400.0, 944.0, 2500.0})
      EXPECT_LE(superposition_error(track.mass(), track.damping(), track.stiffness(), all, dofs, f), 1e-8)
          << (model_b ? "track B" : "track A") << " at " << f << " Hz";
  }
  // The uncoupled Maxwell units (singular M), with the sparse solver's modes:
  // a region holding all 3 finite eigenvalues of each unit.
  const MaxwellUnits s = maxwell_units(8);
  ComplexModeOptions o;
  o.f_max = 200;
  o.decay_max = 3000;
  o.real_max = 3000;
  o.nev = 4;
  const ComplexModes cm = complex_modes(s.M, s.C, s.K, o);
  ASSERT_EQ(cm.real.size() + 2 * cm.pairs.size(), 24u);
  for (double f : {1.0, 30.0, 50.0, 500.0})
    EXPECT_LE(superposition_error(s.M, s.C, s.K, cm, {0, 1, 6, 7, 15}, f), 1e-9) << f << " Hz";
}

TEST(ComplexModes, RejectsBadOptions) {
  const Track track(raildyn::testing::diff_track_a(5));
  ComplexModeOptions o;
  EXPECT_THROW(complex_modes(track, o), raildyn::InputError);  // f_max = 0
  o.f_max = 1000;
  o.f_min = 1000;
  EXPECT_THROW(complex_modes(track, o), raildyn::InputError);
  o.f_min = 0;
  o.decay_max = -1;
  EXPECT_THROW(complex_modes(track, o), raildyn::InputError);
  o.decay_max = 1000;
  o.nev = 2;
  EXPECT_THROW(complex_modes(track, o), raildyn::InputError);
}

}  // namespace
