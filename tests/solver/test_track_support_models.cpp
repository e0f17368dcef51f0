// Visco-elastic support models (DIFF track model B, seed 002 §3.1): the
// three-parameter pad and the four-parameter ballast with their massless
// internal DOFs, checked against the closed-form dynamic stiffness k(ω)
// (docs/theory.md §1.6) through the assembled track matrices.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "../support/track_b.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::diff_support_a;
using testing::diff_support_b;
using testing::diff_track_a;
using testing::diff_track_b;
using testing::with_support;

constexpr double kTwoPi = 2 * std::numbers::pi;
const std::vector<double> kOmega = {0.0, kTwoPi * 7.0, kTwoPi * 107.0, kTwoPi * 450.0, kTwoPi * 3000.0};

/// D(ω) = K + iωC − ω²M of a track, dense.
Eigen::MatrixXcd dynamic_matrix(const Track& t, double w) {
  const Eigen::MatrixXd K(t.stiffness()), C(t.damping()), M(t.mass());
  return K.cast<Complex>() + Complex(0, w) * C.cast<Complex>() - Complex(w * w, 0) * M.cast<Complex>();
}

/// Off-diagonal coupling between DOFs a and b after the DOF z is condensed
/// (z = −1: none); for a two-node element between a and b, −(this) is its
/// dynamic stiffness.
Complex condensed_coupling(const Eigen::MatrixXcd& D, int a, int b, int z) {
  if (z < 0) return D(a, b);
  return D(a, b) - D(a, z) * D(z, b) / D(z, z);
}

/// The rail displacement DOF at support i (a rail node).
int rail_w_dof(const Track& t, int support) {
  const RailInterpolation p = t.rail_at(t.spec().supports[support].position);
  return p.xi == 0.0 ? p.dofs[0] : p.dofs[2];
}

double rel(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

TEST(SupportModels, ClosedFormsHaveTheSeriesLimits) {
  const SupportSpec b = diff_support_b();
  // Static stiffness: series springs, 240·240/480 = 120 MN/m and 300·150/450 = 100 MN/m,
  // the values of pad A and ballast A.
  EXPECT_NEAR(pad_static_stiffness(b), 120e6, 1e-6);
  EXPECT_NEAR(ballast_static_stiffness(b), 100e6, 1e-6);
  // High frequency: the dashpot locks, the pad tends to its series spring k_p1.
  EXPECT_LT(rel(pad_dynamic_stiffness(b, 1e9), Complex(240e6, 0)), 1e-5);
  // Kelvin: k + iωc.
  const SupportSpec a = diff_support_a();
  EXPECT_EQ(pad_dynamic_stiffness(a, 100.0), Complex(120e6, 100.0 * 25e3));
  EXPECT_EQ(ballast_dynamic_stiffness(a, 100.0), Complex(100e6, 100.0 * 82e3));
  // The three-parameter pad's loss factor peaks at ω* = √(k2 (k1 + k2)) / c with
  // η* = k1 / (2 √(k2 (k1 + k2))) (docs/theory.md §1.6).
  const double k1 = 240e6, k2 = 240e6, c = 80e3, ws = std::sqrt(k2 * (k1 + k2)) / c;
  auto eta = [&](double w) {
    const Complex k = pad_dynamic_stiffness(b, w);
    return k.imag() / k.real();
  };
  EXPECT_NEAR(eta(ws), k1 / (2 * std::sqrt(k2 * (k1 + k2))), 1e-12);
  EXPECT_LT(eta(0.99 * ws), eta(ws));
  EXPECT_LT(eta(1.01 * ws), eta(ws));
}

TEST(SupportModels, InternalDofsSitNextToTheirSleeperAndHaveNoMass) {
  const Track a(diff_track_a(10, 4)), b(diff_track_b(10, 4));
  EXPECT_EQ(b.dofs(), a.dofs() + 2 * 10);
  EXPECT_EQ(a.massless_dofs(), 0);
  EXPECT_EQ(b.massless_dofs(), 20);
  const Eigen::MatrixXd M(b.mass());
  auto bandwidth = [](const Eigen::SparseMatrix<double>& m) {
    int bw = 0;
    for (int j = 0; j < m.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(m, j); it; ++it)
        bw = std::max(bw, static_cast<int>(std::abs(it.row() - j)));
    return bw;
  };
  for (int i = 0; i < b.supports(); ++i) {
    EXPECT_EQ(a.pad_node_dof(i), -1);
    EXPECT_EQ(a.ballast_node_dof(i), -1);
    EXPECT_EQ(b.pad_node_dof(i), b.sleeper_dof(i) - 1);
    EXPECT_EQ(b.ballast_node_dof(i), b.sleeper_dof(i) + 1);
    for (int d : {b.pad_node_dof(i), b.ballast_node_dof(i)}) {
      EXPECT_EQ(M.row(d).cwiseAbs().sum(), 0.0);
      EXPECT_EQ(M.col(d).cwiseAbs().sum(), 0.0);
    }
  }
  EXPECT_LE(bandwidth(b.stiffness()), bandwidth(a.stiffness()) + 2);
}

TEST(SupportModels, PadStiffnessFromTheAssembledMatricesEqualsTheClosedForm) {
  for (const SupportSpec& s : {diff_support_a(), diff_support_b()}) {
    const Track t(with_support(diff_track_a(5, 4), s));
    for (double w : kOmega)
      for (int i = 0; i < t.supports(); ++i) {
        const Eigen::MatrixXcd D = dynamic_matrix(t, w);
        const Complex k = -condensed_coupling(D, rail_w_dof(t, i), t.sleeper_dof(i), t.pad_node_dof(i));
        EXPECT_LT(rel(k, pad_dynamic_stiffness(s, w)), 1e-10) << "support " << i << ", ω = " << w;
      }
  }
}

TEST(SupportModels, BallastStiffnessFromTheAssembledMatricesEqualsTheClosedForm) {
  // With a ballast mass the ballast element joins two DOFs: sleeper and mass.
  for (SupportSpec s : {diff_support_a(), diff_support_b()}) {
    s.ballast_mass = 300;
    s.subgrade = {80e6, 60e3};
    const Track t(with_support(diff_track_a(5, 4), s));
    for (double w : kOmega)
      for (int i = 0; i < t.supports(); ++i) {
        const Eigen::MatrixXcd D = dynamic_matrix(t, w);
        const Complex k = -condensed_coupling(D, t.sleeper_dof(i), t.ballast_dof(i), t.ballast_node_dof(i));
        EXPECT_LT(rel(k, ballast_dynamic_stiffness(s, w)), 1e-10) << "support " << i << ", ω = " << w;
      }
  }
}

/// Schur complement of D(ω) onto the rail DOFs (all support DOFs condensed).
Eigen::MatrixXcd rail_dynamic_stiffness(const Track& t, double w) {
  const Eigen::MatrixXcd D = dynamic_matrix(t, w);
  std::vector<int> rail, sup;
  std::vector<char> is_support(static_cast<std::size_t>(t.dofs()), 0);
  for (int i = 0; i < t.supports(); ++i)
    for (int d : {t.pad_node_dof(i), t.sleeper_dof(i), t.ballast_node_dof(i), t.ballast_dof(i)})
      if (d >= 0) is_support[static_cast<std::size_t>(d)] = 1;
  for (int d = 0; d < t.dofs(); ++d) (is_support[static_cast<std::size_t>(d)] ? sup : rail).push_back(d);
  auto block = [&](const std::vector<int>& r, const std::vector<int>& c) {
    Eigen::MatrixXcd b(r.size(), c.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = 0; j < c.size(); ++j) b(i, j) = D(r[i], c[j]);
    return b;
  };
  return block(rail, rail) - block(rail, sup) * block(sup, sup).partialPivLu().solve(block(sup, rail));
}

TEST(SupportModels, WholeSupportStiffnessFromTheAssembledMatricesEqualsTheClosedForm) {
  // Condensing every support DOF onto the rail adds k_support(ω) at the rail
  // seat: the difference between two tracks that share the rail is the
  // difference of their closed-form support stiffnesses, and zero elsewhere.
  SupportSpec b_mass = diff_support_b(), a_mass = diff_support_a();
  for (SupportSpec* s : {&b_mass, &a_mass}) {
    s->ballast_mass = 300;
    s->subgrade = {80e6, 60e3};
  }
  const std::vector<std::pair<SupportSpec, SupportSpec>> pairs = {
      {diff_support_b(), diff_support_a()}, {b_mass, a_mass}, {b_mass, diff_support_b()}};
  for (const auto& [p, q] : pairs) {
    const Track tp(with_support(diff_track_a(4, 3), p)), tq(with_support(diff_track_a(4, 3), q));
    for (double w : kOmega) {
      const Eigen::MatrixXcd diff = rail_dynamic_stiffness(tp, w) - rail_dynamic_stiffness(tq, w);
      const Complex expected = support_dynamic_stiffness(p, w) - support_dynamic_stiffness(q, w);
      const double scale = std::abs(support_dynamic_stiffness(p, w));
      // The rail DOFs come first in both tracks in the same order; the rail
      // seat of support i is the i-th w DOF at a support node.
      Eigen::MatrixXcd expected_diff = Eigen::MatrixXcd::Zero(diff.rows(), diff.cols());
      int row = 0;
      for (int d = 0, i = 0; d < tp.dofs(); ++d) {
        bool support_dof = false;
        for (int k = 0; k < tp.supports(); ++k)
          for (int e : {tp.pad_node_dof(k), tp.sleeper_dof(k), tp.ballast_node_dof(k), tp.ballast_dof(k)})
            support_dof = support_dof || e == d;
        if (support_dof) continue;
        if (i < tp.supports() && d == rail_w_dof(tp, i)) {
          expected_diff(row, row) = expected;
          ++i;
        }
        ++row;
      }
      EXPECT_LT((diff - expected_diff).cwiseAbs().maxCoeff(), 1e-10 * scale) << "ω = " << w;
    }
  }
}

/// Static rail deflection under a unit force at x.
double static_deflection(const Track& t, double x) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  const RailInterpolation p = t.rail_at(x);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(t.dofs());
  for (int i = 0; i < 4; ++i)
    if (p.dofs[i] >= 0) load[p.dofs[i]] += p.w[i];
  return t.rail_value(k.solve(load), p) + t.bubble(p, p);
}

TEST(SupportModels, StaticDeflectionEqualsKelvinWithTheSeriesStiffness) {
  // Pad B and ballast B have the static stiffnesses of pad A and ballast A
  // (series springs): the static deflection is the same along a bay.
  const Track a(diff_track_a(40, 6)), b(diff_track_b(40, 6));
  for (double x = 12.9; x < 13.7; x += 0.0913) {
    const double wa = static_deflection(a, x), wb = static_deflection(b, x);
    EXPECT_NEAR(wb, wa, 1e-10 * wa) << "x = " << x;
  }
  // With other values: a track of Kelvin elements with k = k1 k2 / (k1 + k2).
  SupportSpec s = diff_support_b();
  s.pad_series_stiffness = 500e6;
  s.ballast_lower.stiffness = 70e6;
  SupportSpec k = diff_support_a();
  k.pad.stiffness = pad_static_stiffness(s);
  k.ballast.stiffness = ballast_static_stiffness(s);
  EXPECT_NEAR(k.pad.stiffness, 500e6 * 240e6 / 740e6, 1e-6);
  EXPECT_NEAR(k.ballast.stiffness, 300e6 * 70e6 / 370e6, 1e-6);
  const Track ts(with_support(diff_track_a(40, 6), s)), tk(with_support(diff_track_a(40, 6), k));
  EXPECT_NEAR(static_deflection(ts, 13.0), static_deflection(tk, 13.0), 1e-10 * static_deflection(tk, 13.0));
}

/// The Kelvin element with the same complex stiffness at ω: k = Re k(ω), c = Im k(ω)/ω.
Kelvin equivalent_kelvin(Complex k, double w) { return Kelvin{k.real(), k.imag() / w}; }

TEST(SupportModels, ReceptanceAtEachFrequencyEqualsKelvinWithTheSameComplexStiffness) {
  // At a single frequency a visco-elastic element acts exactly like a Kelvin
  // element with its complex stiffness: model B's receptance equals that of
  // a Kelvin track whose values are set from k(ω) at that ω.
  const TrackSpec b = diff_track_b(30, 6);
  const Track tb(b);
  const double x = b.supports[14].position, xm = x + 0.325;
  for (double f : {20.0, 107.0, 307.0, 945.0, 2500.0}) {
    const double w = kTwoPi * f;
    SupportSpec k = diff_support_a();
    k.pad = equivalent_kelvin(pad_dynamic_stiffness(diff_support_b(), w), w);
    k.ballast = equivalent_kelvin(ballast_dynamic_stiffness(diff_support_b(), w), w);
    const Track tk(with_support(b, k));
    for (double xr : {x, xm}) {
      const Complex ab = track_receptance(tb, x, xr, {f})[0], ak = track_receptance(tk, x, xr, {f})[0];
      EXPECT_LT(rel(ab, ak), 1e-9) << f << " Hz, x_r = " << xr;
    }
  }
}

TEST(SupportModels, StiffSeriesSpringGivesTheKelvinReceptance) {
  // k_p1 → ∞: the three-parameter pad becomes the Kelvin pad [k_p2 ‖ c_p]; one
  // ballast set infinitely stiff: the four-parameter ballast becomes the other
  // set. The difference falls like 1/k (first order in |k(ω)|/k_series).
  const std::vector<double> f = {10, 107, 307, 945, 3000};
  const TrackSpec base = diff_track_a(30, 6);
  const double x = base.supports[14].position;
  SupportSpec kelvin_pad = diff_support_a();  // pad [240 MN/m ‖ 80 kNs/m], ballast A
  kelvin_pad.pad = {240e6, 80e3};
  const auto ref_pad = track_receptance(Track(with_support(base, kelvin_pad)), x, x, f);
  SupportSpec kelvin_ballast = diff_support_a();  // pad A, ballast [150 MN/m ‖ 190 kNs/m]
  kelvin_ballast.ballast = {150e6, 190e3};
  const auto ref_ballast = track_receptance(Track(with_support(base, kelvin_ballast)), x, x, f);
  std::vector<double> prev_pad(f.size(), 1.0), prev_ballast(f.size(), 1.0);
  for (double stiff : {1e11, 1e12, 1e13}) {
    SupportSpec p = diff_support_a();
    p.pad_model = PadModel::three_parameter;
    p.pad_series_stiffness = stiff;
    p.pad = {240e6, 80e3};
    const auto rp = track_receptance(Track(with_support(base, p)), x, x, f);
    SupportSpec q = diff_support_a();
    q.ballast_model = BallastModel::four_parameter;
    q.ballast = {stiff, 0.0};
    q.ballast_lower = {150e6, 190e3};
    const auto rq = track_receptance(Track(with_support(base, q)), x, x, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double dp = rel(rp[i], ref_pad[i]), dq = rel(rq[i], ref_ballast[i]);
      // |k(ω)| ≤ |240e6 + iω 80e3| ≈ 1.5e9 N/m at 3 kHz: the bound 10 |k|/k_series.
      EXPECT_LT(dp, 10 * std::abs(Complex(240e6, kTwoPi * f[i] * 80e3)) / stiff) << stiff << ", " << f[i] << " Hz";
      EXPECT_LT(dq, 10 * std::abs(Complex(150e6, kTwoPi * f[i] * 190e3)) / stiff) << stiff << ", " << f[i] << " Hz";
      EXPECT_LT(dp, 0.2 * prev_pad[i]) << stiff << ", " << f[i] << " Hz";
      EXPECT_LT(dq, 0.2 * prev_ballast[i]) << stiff << ", " << f[i] << " Hz";
      prev_pad[i] = dp;
      prev_ballast[i] = dq;
    }
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_LT(prev_pad[i], 1e-3) << f[i] << " Hz";
    EXPECT_LT(prev_ballast[i], 1e-3) << f[i] << " Hz";
  }
}

TEST(SupportModels, InvalidCombinationsAreRejected) {
  auto build = [](const SupportSpec& s) { return Track(with_support(diff_track_a(3, 2), s)); };
  SupportSpec s = diff_support_a();
  s.pad_series_stiffness = 1e8;  // only for the three-parameter pad
  EXPECT_THROW(build(s), raildyn::InputError);
  s = diff_support_b();
  s.pad_series_stiffness = 0;
  EXPECT_THROW(build(s), raildyn::InputError);
  s = diff_support_b();
  s.pad_series_stiffness = HUGE_VAL;
  EXPECT_THROW(build(s), raildyn::InputError);
  s = diff_support_b();
  s.ballast_lower.stiffness = 0;
  EXPECT_THROW(build(s), raildyn::InputError);
  s = diff_support_a();
  s.ballast_lower = {1e8, 0};  // only for the four-parameter ballast
  EXPECT_THROW(build(s), raildyn::InputError);
  EXPECT_NO_THROW(build(diff_support_b()));
}

}  // namespace
}  // namespace raildyn
