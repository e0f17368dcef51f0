#include "raildyn/solver/banded.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace raildyn {

int half_bandwidth(const Eigen::SparseMatrix<double>& A) {
  int b = 0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
      b = std::max(b, static_cast<int>(std::abs(it.row() - it.col())));
  return b;
}

namespace {

/// The lower band of A, (b + 1) × n, column j: band(k, j) = A(j + k, j).
Eigen::MatrixXd lower_band(const Eigen::SparseMatrix<double>& A, int b) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd band = Eigen::MatrixXd::Zero(b + 1, n);
  // Column-major sparse: column j, rows i ≥ j are the lower band.
  for (int j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (i >= j && i - j <= b) band(i - j, j) += it.value();
    }
  return band;
}

}  // namespace

SymmetricBand::SymmetricBand(const Eigen::SparseMatrix<double>& A, int bandwidth)
    : n_(static_cast<int>(A.rows())), b_(bandwidth < 0 ? half_bandwidth(A) : bandwidth) {
  if (b_ > kMaxBandwidth) {  // wide: the sparse matrix itself (its lower triangle mirrored)
    const Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
    sparse_ = lower.selfadjointView<Eigen::Lower>();
    return;
  }
  diag_ = lower_band(A, b_).transpose();
}

double SymmetricBand::operator()(int i, int j) const {
  if (i < j) std::swap(i, j);
  if (sparse_.size() > 0) return sparse_.coeff(i, j);
  return i - j <= b_ ? diag_(j, i - j) : 0.0;
}

namespace {

/// y = A x for A stored by diagonals (d + k n = diagonal k, zero-padded at its
/// end); B > 0: the half-bandwidth at compile time, B = 0: `b_runtime`.
template <int B>
void band_multiply(const double* d, int n, int b_runtime, const double* x, double* y) {
  const int b = B > 0 ? B : b_runtime;
  // Row i with the band clipped to [0, n).
  auto edge_row = [&](int i) {
    double s = d[i] * x[i];
    for (int k = 1; k <= b; ++k) {
      if (i + k < n) s += d[static_cast<std::ptrdiff_t>(k) * n + i] * x[i + k];
      if (i - k >= 0) s += d[static_cast<std::ptrdiff_t>(k) * n + i - k] * x[i - k];
    }
    y[i] = s;
  };
  const int lo = std::min(b, n), hi = std::max(lo, n - b);
  for (int i = 0; i < lo; ++i) edge_row(i);
  // Interior rows: the whole band lies inside; independent rows, so the
  // compiler vectorises this loop across i.
  for (int i = lo; i < hi; ++i) {
    double s = d[i] * x[i];
    for (int k = 1; k <= (B > 0 ? B : b); ++k) {
      const double* dk = d + static_cast<std::ptrdiff_t>(k) * n;
      s += dk[i] * x[i + k] + dk[i - k] * x[i - k];
    }
    y[i] = s;
  }
  for (int i = hi; i < n; ++i) edge_row(i);
}

}  // namespace

void SymmetricBand::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.resize(n_);
  if (sparse_.size() > 0) {
    y.noalias() = sparse_ * x;
    return;
  }
  const double* d = diag_.data();
  switch (b_) {
    case 1: return band_multiply<1>(d, n_, b_, x.data(), y.data());
    case 2: return band_multiply<2>(d, n_, b_, x.data(), y.data());
    case 3: return band_multiply<3>(d, n_, b_, x.data(), y.data());
    case 4: return band_multiply<4>(d, n_, b_, x.data(), y.data());
    case 5: return band_multiply<5>(d, n_, b_, x.data(), y.data());
    case 6: return band_multiply<6>(d, n_, b_, x.data(), y.data());
    case 7: return band_multiply<7>(d, n_, b_, x.data(), y.data());
    case 8: return band_multiply<8>(d, n_, b_, x.data(), y.data());
    default: return band_multiply<0>(d, n_, b_, x.data(), y.data());
  }
}

BandedCholesky::BandedCholesky(const Eigen::SparseMatrix<double>& A) { compute(A); }

void BandedCholesky::compute(const Eigen::SparseMatrix<double>& A) {
  n_ = static_cast<int>(A.rows());
  b_ = half_bandwidth(A);
  sparse_.reset();
  if (b_ > kMaxBandwidth) {  // wide band: sparse LDLᵀ (AMD ordering), the same pivot test
    auto f = std::make_shared<SparseLdlt>();
    const Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
    f->compute(lower);
    const Eigen::VectorXd d = f->vectorD();
    ok_ = f->info() == Eigen::Success && d.allFinite();
    // D of the permuted matrix against the permuted diagonal of A.
    if (ok_) {
      const Eigen::VectorXd diagonal = f->permutationP() * Eigen::VectorXd(A.diagonal());
      for (int j = 0; j < n_ && ok_; ++j) ok_ = d[j] > 1e-13 * diagonal[j];
    }
    sparse_ = std::move(f);
    work_.resize(n_);
    return;
  }
  band_ = lower_band(A, b_);
  ok_ = true;
  const int ld = b_ + 1;
  double* a = band_.data();
  const Eigen::VectorXd diagonal = band_.row(0).transpose();
  // Right-looking band LDLᵀ: column j gives D(j) and L(·, j), then updates the
  // trailing (b × b) triangle: A(j+m, j+k) −= L(j+m, j) D(j) L(j+k, j).
  for (int j = 0; j < n_; ++j) {
    double* col = a + static_cast<std::ptrdiff_t>(j) * ld;
    const double d = col[0];
    // A pivot that lost all but round-off of its original diagonal means the
    // matrix is numerically singular (e.g. stiffnesses 1e16 times apart).
    if (!(d > 1e-13 * diagonal[j]) || !std::isfinite(d)) {
      ok_ = false;
      return;
    }
    const int kmax = std::min(b_, n_ - 1 - j);
    for (int k = 1; k <= kmax; ++k) {
      double* target = a + static_cast<std::ptrdiff_t>(j + k) * ld;  // column j + k
      const double lk = col[k] / d;
      for (int m = k; m <= kmax; ++m) target[m - k] -= col[m] * lk;  // col[m] = L(j+m, j) D(j)
    }
    for (int k = 1; k <= kmax; ++k) col[k] /= d;
    col[0] = 1.0 / d;
  }
}

namespace {

/// Solves L D Lᵀ x = rhs in place (x holds rhs on entry), B as in band_multiply.
/// a: the factor, (b + 1) per column, a[j ld] = 1/D(j), a[j ld + k] = L(j+k, j).
template <int B>
void band_solve(const double* a, int n, int b_runtime, double* x) {
  const int b = B > 0 ? B : b_runtime;
  const int ld = b + 1;
  auto col = [&](int j) { return a + static_cast<std::ptrdiff_t>(j) * ld; };
  // Rows with the whole band inside the matrix use the register window.
  const int interior = B > 0 ? std::max(0, n - B) : 0;

  // Forward, L y = rhs, by columns: y_j is final once columns < j are done,
  // then x_{j+k} −= L(j+k, j) y_j. w[k] holds the pending x_{j+k}.
  int j = 0;
  if constexpr (B > 0) {
    if (interior > 0) {
      double w[B];
      for (int k = 0; k < B; ++k) w[k] = x[k];
      for (; j < interior; ++j) {
        const double* l = col(j);
        const double y = w[0];
        x[j] = y;
        for (int k = 1; k < B; ++k) w[k - 1] = w[k] - l[k] * y;
        w[B - 1] = x[j + B] - l[B] * y;
      }
      for (int k = 0; k < B; ++k) x[j + k] = w[k];
    }
  }
  for (; j < n; ++j) {
    const double* l = col(j);
    const double y = x[j];
    for (int k = 1; k < std::min(ld, n - j); ++k) x[j + k] -= l[k] * y;
  }

  // Backward, Lᵀ x = D⁻¹ y, by rows of Lᵀ: x_j = y_j / D(j) − Σ_k L(j+k, j) x_{j+k}.
  for (j = n - 1; j >= interior; --j) {
    const double* l = col(j);
    double s = x[j] * l[0];
    for (int k = 1; k < std::min(ld, n - j); ++k) s -= l[k] * x[j + k];
    x[j] = s;
  }
  if constexpr (B > 0) {
    if (interior > 0) {
      double w[B];  // w[k − 1] = x_{j+k}
      for (int k = 1; k <= B; ++k) w[k - 1] = x[j + k];
      for (; j >= 0; --j) {
        const double* l = col(j);
        // The newest value x_{j+1} enters last: the row-to-row dependency is one
        // multiply and one subtraction.
        double s = x[j] * l[0];
        for (int k = B; k >= 2; --k) s -= l[k] * w[k - 1];
        s -= l[1] * w[0];
        x[j] = s;
        for (int k = B - 1; k >= 1; --k) w[k] = w[k - 1];
        w[0] = s;
      }
    }
  }
}

}  // namespace

void BandedCholesky::solve_column(double* x) const {
  if (sparse_) {
    Eigen::Map<Eigen::VectorXd> v(x, n_);
    work_ = v;
    v = sparse_->solve(work_);
    return;
  }
  const double* a = band_.data();
  switch (b_) {
    case 1: return band_solve<1>(a, n_, b_, x);
    case 2: return band_solve<2>(a, n_, b_, x);
    case 3: return band_solve<3>(a, n_, b_, x);
    case 4: return band_solve<4>(a, n_, b_, x);
    case 5: return band_solve<5>(a, n_, b_, x);
    case 6: return band_solve<6>(a, n_, b_, x);
    case 7: return band_solve<7>(a, n_, b_, x);
    case 8: return band_solve<8>(a, n_, b_, x);
    default: return band_solve<0>(a, n_, b_, x);
  }
}

}  // namespace raildyn
