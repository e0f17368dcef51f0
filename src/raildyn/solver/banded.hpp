#pragma once
/// @file
/// Symmetric banded matrices: the LDLᵀ factorisation of the Newmark effective
/// stiffness and the mass-matrix product, the two O(n) kernels of a time step.
///
/// The track's DOFs are numbered along the rail (track.hpp), so K̂ = K + a₁C
/// + a₀M has a small half-bandwidth b (4 for DIFF track A, 6 for track B) and
/// its factor has no fill-in outside the band. Both kernels keep the band
/// dense, without index indirection, and have the common bandwidths compiled
/// in (the inner loops over the band unroll):
///  - the product y = A x stores A by diagonals (each diagonal contiguous), so
///    the loop over rows vectorises;
///  - the factor L (unit lower triangular, A = L D Lᵀ) is stored column by
///    column; the substitutions keep the b values they are working on in
///    registers (a sliding window), so each row costs b multiply–adds and one
///    load of its band, and the chain from one row to the next is a single
///    multiply and subtract (no division or scaling by the pivot on the chain:
///    that is why LDLᵀ rather than L Lᵀ).

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <memory>
#include <vector>

namespace raildyn {

/// Half-bandwidths above this are not stored as a band ("wide" matrices):
/// SymmetricBand keeps the entries near the diagonal by diagonals and the
/// others in compressed rows, and BandedCholesky a sparse LDLᵀ in a fill-
/// reducing order (below). Every one-rail track lies far below (b = 4 … 10);
/// a two-rail track on beam sleepers (whose DOFs sit between two rail nodes
/// along x, b ≈ 30) lies above, and its sparse factor has almost no fill.
///
/// The wide factor: the DOFs are eliminated in approximate minimum degree
/// order (AMD: low-degree DOFs such as a beam sleeper's interior nodes go
/// first, so their fill stays near the rail seats; for the 100-bay two-rail
/// beam-sleeper track of bench/bench_two_rails.cpp L has 3.8 entries per row
/// against 5.4 in the DOF numbering); L is kept twice on flat arrays, by rows
/// for the forward substitution and by columns for the backward one, so both
/// are gathers (dot products) in the order of elimination, with the
/// permutation folded into the first and last access of each entry: nothing
/// is allocated or copied per solve (Eigen's SimplicialLDLT, which computes
/// the factor, permutes into temporaries at every solve). Or, since session
/// 13, the condensed factor: DOFs coupled only near themselves in the
/// numbering (a beam sleeper's interior) are eliminated exactly as "leaves",
/// each block by its own band LDLᵀ, and their Schur complement on the rest
/// (rails and rail seats, half-bandwidth ≈ 7) is factorised by the twisted
/// band kernel below. Which of the two is used is chosen per matrix from a
/// fitted instruction estimate (banded.cpp; docs/theory.md §6).
inline constexpr int kMaxBandwidth = 16;

/// Largest |i − j| over the stored entries of A.
int half_bandwidth(const Eigen::SparseMatrix<double>& A);

/// A symmetric band matrix, stored by diagonals.
class SymmetricBand {
 public:
  SymmetricBand() = default;
  /// Copies the lower band of the symmetric A (the upper triangle is not read).
  /// `bandwidth` < 0: the half-bandwidth of A.
  explicit SymmetricBand(const Eigen::SparseMatrix<double>& A, int bandwidth = -1);

  int rows() const { return n_; }
  int bandwidth() const { return b_; }
  /// A(i, j) for |i − j| ≤ bandwidth (0 outside).
  double operator()(int i, int j) const;

  /// y = A x (y is overwritten; no allocation if y has the right size).
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  /// Y = A X, or Y += A X if `add`, for a block of `cols` vectors stored by
  /// rows (X[i cols + c] is entry i of vector c; Y likewise, not overlapping
  /// X). Each band entry is loaded once for the whole row of the block and the
  /// loop over the columns vectorises. Every column gets the products and sums
  /// of multiply() in the same order, so the same values whatever `cols`.
  void multiply_rows(const double* X, double* Y, int cols, bool add) const;

 private:
  int n_ = 0, b_ = 0;
  int near_ = 0;  // the diagonals kept in diag_: b_, or fewer for a wide A
  // n × (near + 1), column k = diagonal k: diag_(i, k) = A(i + k, i) = A(i, i + k),
  // zero for i + k ≥ n.
  Eigen::MatrixXd diag_;
  // b > kMaxBandwidth: the entries beyond the near band, both triangles, by
  // rows: row far_row_[r] has far_start_[r] … far_start_[r + 1] − 1 (only the
  // rows that have such entries; all empty for a narrow A).
  std::vector<int> far_row_, far_start_, far_col_;
  std::vector<double> far_val_;
};

/// Factorisation A = L D Lᵀ (L unit lower triangular) of a symmetric positive
/// definite band matrix, without pivoting (none is needed for SPD matrices).
///
/// For half-bandwidths 1 … 8 (compiled in) and n ≥ 5 b the factorisation is
/// twisted (a "burn at both ends" order): the DOFs 0 … m − 1 are eliminated
/// from the top, the DOFs n − 1 … n − m from the bottom, and the b or b + 1
/// DOFs between them last (m = (n − b) / 2). Each substitution is then two
/// independent chains of m rows, from both ends towards the middle and back,
/// computed together, one in each lane of a two-double vector: the row-to-row
/// dependency (one multiply and one subtraction) is that of one chain, for
/// two rows. Same operation count as the one-sided order; the factor differs
/// from it only by round-off.
class BandedCholesky {
 public:
  BandedCholesky() = default;
  /// Factorises A. info() is false if A is not (numerically) positive
  /// definite: a pivot ≤ 0, not finite, or below 1e-13 of its diagonal entry.
  explicit BandedCholesky(const Eigen::SparseMatrix<double>& A);
  void compute(const Eigen::SparseMatrix<double>& A);

  bool info() const { return ok_; }
  int rows() const { return n_; }
  int bandwidth() const { return b_; }

  /// x ← A⁻¹ x, in place, for one right-hand side.
  void solve_in_place(Eigen::VectorXd& x) const { solve_column(x.data()); }
  /// X ← A⁻¹ X for a block of `cols` right-hand sides stored by rows
  /// (X[i cols + c] is entry i of column c): each row of the substitutions
  /// updates the whole row of the block (contiguous, vectorised), so a block
  /// costs far less per column than `cols` separate chains. Every column gets
  /// exactly the operations of solve_in_place, in the same order (the same
  /// values, whatever `cols`). A wide factor solves column by column.
  void solve_rows_in_place(double* X, int cols) const;
  /// X ← A⁻¹ X, in place, column by column.
  template <int Cols>
  void solve_in_place(Eigen::Matrix<double, Eigen::Dynamic, Cols>& X) const {
    for (Eigen::Index c = 0; c < X.cols(); ++c) solve_column(X.col(c).data());
  }

 private:
  void solve_column(double* x) const;
  int n_ = 0, b_ = 0;
  bool ok_ = false;
  struct WideFactor;                        // b > kMaxBandwidth (banded.cpp)
  std::shared_ptr<const WideFactor> wide_;  // shared by copies: it is constant
  mutable Eigen::VectorXd work_;            // the wide solve's vector in elimination order
  // (b + 1) × n, column j of L below the diagonal: band_(k, j) = L(j + k, j)
  // for k ≥ 1 (zero beyond the last row); band_(0, j) = 1 / D(j).
  // Twisted (split_ = m > 0): band_ is 2 (b + 1) × m, column j the pairs
  // (top's, bottom's) of L(j + k, j) for k = 0 … b (k = 0: 1 / D(j)), the
  // bottom numbered from the end (its row r is DOF n − 1 − r); middle_ the
  // n − 2m ∈ {b, b + 1} DOFs between them, dense, row-major L below the
  // diagonal, 1 / D on it.
  Eigen::MatrixXd band_;
  int split_ = 0;
  std::vector<double> middle_;
};

}  // namespace raildyn
