// Band storage, band Cholesky and band matrix product against Eigen's dense
// and sparse solvers.
#include <gtest/gtest.h>

#include <random>

#include "../support/diff_track.hpp"
#include "raildyn/solver/banded.hpp"

namespace raildyn {
namespace {

/// A random symmetric positive definite matrix with half-bandwidth b.
Eigen::SparseMatrix<double> random_spd_band(int n, int b, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) {
    t.emplace_back(j, j, 2.0 * b + 1.0 + u(gen));  // diagonally dominant
    for (int k = 1; k <= b && j + k < n; ++k) {
      const double v = u(gen);
      t.emplace_back(j + k, j, v);
      t.emplace_back(j, j + k, v);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// A random symmetric positive definite matrix shaped like a two-rail track on
/// beam sleepers: a backbone (4 DOFs per group, each coupled to the next 5
/// backbone DOFs) and after each group a leaf chain of `leaf` DOFs (each
/// coupled to the next two) hung on two backbone DOFs, so the backbone's
/// couplings jump over the leaf and the half-bandwidth exceeds kMaxBandwidth.
/// Diagonally dominant; the diagonal is `shift` + the row's |off-diagonal| sum.
Eigen::SparseMatrix<double> random_spd_ladder(int groups, int leaf, unsigned seed, double shift = 1.0) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<int> backbone;
  std::vector<std::vector<int>> leaves;
  int next = 0;
  for (int g = 0; g < groups; ++g) {
    for (int k = 0; k < 4; ++k) backbone.push_back(next++);
    leaves.emplace_back();
    for (int k = 0; k < leaf; ++k) leaves.back().push_back(next++);
  }
  for (int k = 0; k < 4; ++k) backbone.push_back(next++);
  const int n = next;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  auto couple = [&](int i, int j) { D(i, j) = D(j, i) = u(gen); };
  for (std::size_t a = 0; a < backbone.size(); ++a)
    for (std::size_t c = a + 1; c <= a + 5 && c < backbone.size(); ++c) couple(backbone[a], backbone[c]);
  for (int g = 0; g < groups; ++g) {
    const std::vector<int>& l = leaves[g];
    for (int k = 0; k < leaf; ++k)
      for (int m = k + 1; m <= k + 2 && m < leaf; ++m) couple(l[k], l[m]);
    couple(l[2], backbone[4 * g]);
    couple(l[leaf - 3], backbone[4 * g + 2]);
  }
  for (int i = 0; i < n; ++i) D(i, i) = shift + D.row(i).cwiseAbs().sum();
  return D.sparseView();
}

TEST(Banded, HalfBandwidthAndEntries) {
  const Eigen::SparseMatrix<double> A = random_spd_band(30, 4, 1);
  EXPECT_EQ(half_bandwidth(A), 4);
  const SymmetricBand band(A);
  const Eigen::MatrixXd D(A);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) EXPECT_EQ(band(i, j), D(i, j));
}

TEST(Banded, ProductEqualsSparseProduct) {
  for (int b : {0, 1, 3, 7}) {
    const Eigen::SparseMatrix<double> A = random_spd_band(57, b, 2 + b);
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(57, -1.0, 2.0).array().sin();
    Eigen::VectorXd y;
    SymmetricBand(A).multiply(x, y);
    const Eigen::VectorXd ref = A * x;
    EXPECT_LT((y - ref).norm(), 1e-13 * ref.norm()) << "b = " << b;
  }
}

TEST(Banded, CholeskySolvesLikeTheDenseFactorisation) {
  for (int b : {0, 1, 5, 12}) {
    const Eigen::SparseMatrix<double> A = random_spd_band(80, b, 10 + b);
    const BandedCholesky chol(A);
    ASSERT_TRUE(chol.info());
    EXPECT_EQ(chol.bandwidth(), b);
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(80, 0.0, 1.0);
    const Eigen::VectorXd ref = Eigen::MatrixXd(A).llt().solve(x);
    chol.solve_in_place(x);
    EXPECT_LT((x - ref).norm(), 1e-12 * ref.norm()) << "b = " << b;
    Eigen::Matrix<double, Eigen::Dynamic, 4> X = Eigen::Matrix<double, Eigen::Dynamic, 4>::Random(80, 4);
    const Eigen::MatrixXd R = Eigen::MatrixXd(A).llt().solve(Eigen::MatrixXd(X));
    chol.solve_in_place(X);
    EXPECT_LT((Eigen::MatrixXd(X) - R).norm(), 1e-12 * R.norm());
  }
}

// The twisted order (b = 1 … 8, n ≥ 5 b; b or b + 1 middle DOFs as n − b is
// even or odd) and the one-sided order just below it, against the dense
// factorisation; and the two orders against each other.
TEST(Banded, TwistedCholeskySolvesLikeTheDenseFactorisation) {
  for (int b = 1; b <= 8; ++b)
    for (int n : {5 * b - 1, 5 * b, 5 * b + 1, 5 * b + 4, 97, 300}) {
      const Eigen::SparseMatrix<double> A = random_spd_band(n, b, 100 * b + n);
      const BandedCholesky chol(A);
      ASSERT_TRUE(chol.info());
      Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
      const Eigen::VectorXd ref = Eigen::MatrixXd(A).llt().solve(x);
      chol.solve_in_place(x);
      EXPECT_LT((x - ref).norm(), 1e-14 * ref.norm()) << "b = " << b << ", n = " << n;
      EXPECT_LT((A * x - Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin().matrix()).norm(), 1e-14 * n)
          << "b = " << b << ", n = " << n;
    }
}

// The block kernels (rows of a block of right-hand sides) give every column
// exactly what the one-column kernels give it, whatever the number of
// columns (up to and past the kernels' chunk of 64): one-sided and twisted
// band factors, a wide factor, narrow and wide products, with and without `add`.
TEST(Banded, BlockSolveAndProductEqualTheOneColumnKernelsExactly) {
  struct Case {
    Eigen::SparseMatrix<double> A;
    const char* what;
  };
  std::vector<Case> cases;
  for (int b : {0, 1, 4, 6, 8, 12}) cases.push_back({random_spd_band(b == 0 ? 20 : 23 * b + 3, b, 7 + b), "band"});
  cases.push_back({random_spd_band(19, 4, 3), "one-sided band (n < 5 b)"});
  cases.push_back({random_spd_ladder(6, 22, 9), "wide"});
  {  // b = 4 with a few couplings at distance 10 in the middle (a joint's bars): b = 10, most rows reach 4
    Eigen::SparseMatrix<double> A = random_spd_band(200, 4, 21);
    for (int i : {100, 101, 104}) {
      A.coeffRef(i + 10, i) = A.coeffRef(i, i + 10) = 0.5;
      A.coeffRef(i, i) += 1.0;
      A.coeffRef(i + 10, i + 10) += 1.0;
    }
    cases.push_back({A, "band with a local wide coupling"});
  }
  for (const Case& t : cases) {
    const int n = static_cast<int>(t.A.rows());
    const BandedCholesky chol(t.A);
    ASSERT_TRUE(chol.info());
    const SymmetricBand band(t.A);
    for (int cols : {1, 3, 4, 8, 12, 70}) {
      std::mt19937 gen(static_cast<unsigned>(n * cols));
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      std::vector<double> X(static_cast<std::size_t>(n) * cols), Y(X.size()), Z(X.size());
      for (double& v : X) v = u(gen);
      for (double& v : Z) v = u(gen);
      Y = X;
      chol.solve_rows_in_place(Y.data(), cols);
      std::vector<double> P(X.size()), Q = Z;
      band.multiply_rows(X.data(), P.data(), cols, false);
      band.multiply_rows(X.data(), Q.data(), cols, true);
      for (int c = 0; c < cols; ++c) {
        Eigen::VectorXd x(n), y, z(n);
        for (int i = 0; i < n; ++i) x[i] = X[static_cast<std::size_t>(i) * cols + c];
        for (int i = 0; i < n; ++i) z[i] = Z[static_cast<std::size_t>(i) * cols + c];
        band.multiply(x, y);
        chol.solve_in_place(x);
        for (int i = 0; i < n; ++i) {
          const std::size_t k = static_cast<std::size_t>(i) * cols + c;
          ASSERT_EQ(Y[k], x[i]) << t.what << " n = " << n << ", cols = " << cols << ", column " << c << ", row " << i;
          ASSERT_EQ(P[k], y[i]) << t.what << " n = " << n << ", cols = " << cols << ", column " << c << ", row " << i;
          ASSERT_EQ(Q[k], z[i] + y[i]) << t.what << " n = " << n << ", column " << c << ", row " << i;
        }
      }
    }
  }
}

TEST(Banded, TwistedCholeskyRejectsIndefiniteMatricesWhereverThePivotFails) {
  // n = 41, b = 3: top 0 … 18, middle 19 … 21, bottom 22 … 40.
  for (int i : {0, 10, 18, 19, 20, 21, 22, 30, 40}) {
    Eigen::SparseMatrix<double> A = random_spd_band(41, 3, 5);
    ASSERT_TRUE(BandedCholesky(A).info());
    A.coeffRef(i, i) = -5.0;
    EXPECT_FALSE(BandedCholesky(A).info()) << "i = " << i;
  }
}

TEST(Banded, CholeskyRejectsAnIndefiniteMatrix) {
  Eigen::SparseMatrix<double> A = random_spd_band(20, 2, 3);
  A.coeffRef(7, 7) = -5.0;
  EXPECT_FALSE(BandedCholesky(A).info());
}

TEST(Banded, CholeskyRejectsANumericallySingularMatrix) {
  // [[k, −k], [−k, k + 1]] with k = 1e300: exactly SPD, but the second pivot
  // k + 1 − k is lost to round-off.
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1e300;
  A.insert(1, 0) = -1e300;
  A.insert(0, 1) = -1e300;
  A.insert(1, 1) = 1e300 + 1.0;
  EXPECT_FALSE(BandedCholesky(A).info());
  A.coeffRef(0, 0) = A.coeffRef(1, 1) = 2.0;
  A.coeffRef(1, 0) = A.coeffRef(0, 1) = -1.0;
  EXPECT_TRUE(BandedCholesky(A).info());
}

TEST(Banded, WideBandCholeskySolvesLikeTheDenseFactorisation) {
  for (int leaf : {12, 22}) {
    const Eigen::SparseMatrix<double> A = random_spd_ladder(9, leaf, 40 + leaf);
    const int n = static_cast<int>(A.rows());
    const BandedCholesky chol(A);
    ASSERT_TRUE(chol.info());
    EXPECT_GT(chol.bandwidth(), kMaxBandwidth);
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
    const Eigen::VectorXd ref = Eigen::MatrixXd(A).llt().solve(x);
    chol.solve_in_place(x);
    EXPECT_LT((x - ref).norm(), 1e-13 * ref.norm()) << "leaf = " << leaf;
    Eigen::Matrix<double, Eigen::Dynamic, 4> X = Eigen::Matrix<double, Eigen::Dynamic, 4>::Random(n, 4);
    const Eigen::MatrixXd R = Eigen::MatrixXd(A).llt().solve(Eigen::MatrixXd(X));
    chol.solve_in_place(X);
    EXPECT_LT((Eigen::MatrixXd(X) - R).norm(), 1e-13 * R.norm());
    // The same solve as Eigen's sparse LDLᵀ (what the wide path used before).
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    Eigen::VectorXd y = Eigen::VectorXd::Ones(n);
    const Eigen::VectorXd ref2 = ldlt.solve(y);
    chol.solve_in_place(y);
    EXPECT_LT((y - ref2).norm(), 1e-13 * ref2.norm());
  }
}

TEST(Banded, WideBandCholeskyRejectsIndefiniteAndNumericallySingularMatrices) {
  Eigen::SparseMatrix<double> A = random_spd_ladder(6, 20, 7);
  ASSERT_GT(half_bandwidth(A), kMaxBandwidth);
  ASSERT_TRUE(BandedCholesky(A).info());
  for (int i : {0, 9, 30, static_cast<int>(A.rows()) - 1}) {  // backbone and leaf DOFs
    Eigen::SparseMatrix<double> B = A;
    B.coeffRef(i, i) = -5.0;
    EXPECT_FALSE(BandedCholesky(B).info()) << "negative diagonal at " << i;
  }
  // Exactly SPD but singular in floating point: a pair of DOFs in a leaf,
  // [[k, −k], [−k, k + 1]] with k = 1e300 and no other coupling; whichever is
  // eliminated first, the second pivot k + 1 − k is lost to round-off.
  Eigen::MatrixXd D(A);
  const int i = 10, j = 11;
  D.row(i).setZero();
  D.col(i).setZero();
  D.row(j).setZero();
  D.col(j).setZero();
  D(i, i) = 1e300;
  D(i, j) = D(j, i) = -1e300;
  D(j, j) = 1e300 + 1.0;
  EXPECT_FALSE(BandedCholesky(D.sparseView()).info());
  D(i, i) = D(j, j) = 2.0;
  D(i, j) = D(j, i) = -1.0;
  EXPECT_TRUE(BandedCholesky(D.sparseView()).info());
}

TEST(Banded, WideBandProductEqualsSparseProduct) {
  const Eigen::SparseMatrix<double> A = random_spd_ladder(8, 22, 5);
  const int n = static_cast<int>(A.rows());
  const SymmetricBand band(A);
  EXPECT_EQ(band.bandwidth(), half_bandwidth(A));
  const Eigen::MatrixXd D(A);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) ASSERT_EQ(band(i, j), D(i, j)) << i << ", " << j;
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
  Eigen::VectorXd y;
  band.multiply(x, y);
  const Eigen::VectorXd ref = A * x;
  EXPECT_LT((y - ref).norm(), 1e-14 * ref.norm());
}

/// K̂ = K + a1 C + a0 M (Δt = 2e-5 s) of DIFF track A on two rails over
/// `bays` bays, the sleepers Timoshenko beams of 10 elements (as
/// bench/bench_two_rails.cpp layouts 2–5), `reduction` > 0: Craig–Bampton.
Eigen::SparseMatrix<double> two_rail_beam_khat(int bays, bool distributed, double reduction) {
  TrackSpec t = testing::two_rails_of(testing::diff_track_a(bays));
  t.sleeper.model = SleeperModel::beam;
  t.sleeper.length = 2.6;
  t.sleeper.bending_stiffness = 6.3e6;
  t.sleeper.shear_stiffness = 670e6;
  t.sleeper.mass_per_length = 108;
  t.sleeper.rotary_inertia = 0.4;
  t.sleeper.elements = 10;
  t.sleeper.reduction_frequency = reduction;
  if (distributed) {
    t.sleeper.distributed_ballast = true;
    t.sleeper.foundation = {75e6, 60e3};
    for (SupportSpec& s : t.supports) s.ballast = Kelvin{};
  }
  const Track track(t);
  const double a0 = 1.0 / (0.25 * 4e-10), a1 = 0.5 / (0.25 * 2e-5);
  return track.stiffness() + a1 * track.damping() + a0 * track.mass();
}

// The wide factor of the two-rail beam-sleeper tracks: each sleeper's
// interior condensed onto the band of the rails and seats (banded.cpp,
// WideFactor::condense; chosen for layouts 2, 3 and the reduced 4, 5 of
// bench_two_rails), against the dense factorisation and Eigen's sparse LDLᵀ,
// for one right-hand side and for four.
TEST(Banded, TwoRailBeamSleeperMatrixIsSolvedLikeTheDenseFactorisation) {
  for (const auto& [distributed, reduction] : {std::pair{false, 0.0}, {true, 0.0}, {false, 6000.0}, {true, 6000.0}}) {
    const Eigen::SparseMatrix<double> A = two_rail_beam_khat(12, distributed, reduction);
    const int n = static_cast<int>(A.rows());
    ASSERT_GT(half_bandwidth(A), kMaxBandwidth);
    const BandedCholesky chol(A);
    ASSERT_TRUE(chol.info());
    const Eigen::MatrixXd D(A);
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
    const Eigen::VectorXd rhs = x;
    const Eigen::VectorXd ref = D.llt().solve(rhs);
    chol.solve_in_place(x);
    EXPECT_LT((x - ref).norm(), 1e-13 * ref.norm()) << distributed << ", " << reduction;
    EXPECT_LT((A * x - rhs).norm(), 1e-13 * (D.cwiseAbs() * ref.cwiseAbs()).norm());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    Eigen::Matrix<double, Eigen::Dynamic, 4> X = Eigen::Matrix<double, Eigen::Dynamic, 4>::Random(n, 4);
    const Eigen::MatrixXd R = ldlt.solve(Eigen::MatrixXd(X));
    chol.solve_in_place(X);
    EXPECT_LT((Eigen::MatrixXd(X) - R).norm(), 1e-13 * R.norm()) << distributed << ", " << reduction;
  }
}

// A pivot failure anywhere — in a sleeper's interior (a leaf), at a seat or on
// a rail (the band core) — makes the factor fail, as for every other path.
TEST(Banded, TwoRailBeamSleeperFactorRejectsIndefiniteMatrices) {
  const Eigen::SparseMatrix<double> A = two_rail_beam_khat(8, false, 0.0);
  const int n = static_cast<int>(A.rows());
  ASSERT_TRUE(BandedCholesky(A).info());
  for (int i = 0; i < n; i += 7) {
    Eigen::SparseMatrix<double> B = A;
    B.coeffRef(i, i) = -B.coeffRef(i, i);
    EXPECT_FALSE(BandedCholesky(B).info()) << "negative diagonal at " << i;
  }
}

TEST(Banded, NewmarkMatrixOfTheSeed002TrackIsNarrowAndSolvedExactly) {
  const Track track(testing::diff_track_a(20));
  const double a0 = 1.0 / (0.25 * 4e-10), a1 = 0.5 / (0.25 * 2e-5);
  const Eigen::SparseMatrix<double> K = track.stiffness() + a1 * track.damping() + a0 * track.mass();
  const BandedCholesky chol(K);
  ASSERT_TRUE(chol.info());
  EXPECT_LE(chol.bandwidth(), 6);  // DOFs numbered along the rail
  Eigen::VectorXd x = Eigen::VectorXd::Ones(track.dofs());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
  const Eigen::VectorXd ref = ldlt.solve(x);
  chol.solve_in_place(x);
  EXPECT_LT((x - ref).norm(), 1e-10 * ref.norm());
}

}  // namespace
}  // namespace raildyn
