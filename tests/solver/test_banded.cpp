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
