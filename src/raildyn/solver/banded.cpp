#include "raildyn/solver/banded.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <utility>

#include "raildyn/solver/simd.hpp"

// The quad kernels' helpers (Quad below) are always inlined into the kernels,
// so GCC's note that a 32-byte vector is passed differently with and without
// AVX (-Wpsabi, reported at the end of the file) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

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
    : n_(static_cast<int>(A.rows())), b_(bandwidth < 0 ? half_bandwidth(A) : bandwidth), near_(b_) {
  if (b_ > kMaxBandwidth) {
    // Wide: the diagonals 0 … near by diagonals (vectorised, one multiply–add
    // per stored value whether or not it is zero), the rest by rows (index,
    // gather, multiply–add, and the row's bounds); near is the width of least
    // estimated cost. The lower triangle is read, mirrored.
    std::vector<long> count(b_ + 1, 0);  // entries of the lower triangle per diagonal
    for (int j = 0; j < A.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
        if (it.row() >= j && it.row() - j <= b_) ++count[it.row() - j];
    long far = 0;
    for (int k = 1; k <= b_; ++k) far += 2 * count[k];
    // Measured (callgrind, bench_two_rails layout 2, AVX2): ≈ 2.4 instructions
    // per row and diagonal by diagonals up to 8 diagonals (with 11, 6.6: the
    // kernel runs out of registers), ≈ 11 per entry by rows.
    double best = 11.0 * static_cast<double>(far);
    near_ = 0;
    for (int k = 1; k <= 8; ++k) {
      far -= 2 * count[k];
      const double cost = 2.4 * k * n_ + 11.0 * static_cast<double>(far);
      if (cost < best) best = cost, near_ = k;
    }
    std::vector<Eigen::Triplet<double>> entries;
    for (int j = 0; j < A.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
        const int i = static_cast<int>(it.row());
        if (i - j > near_ && i - j <= b_) {
          entries.emplace_back(i, j, it.value());
          entries.emplace_back(j, i, it.value());
        }
      }
    std::sort(entries.begin(), entries.end(),
              [](const auto& a, const auto& b) { return a.row() != b.row() ? a.row() < b.row() : a.col() < b.col(); });
    far_col_.reserve(entries.size());
    far_val_.reserve(entries.size());
    for (const auto& e : entries) {  // duplicates (i, j) add up
      if (far_row_.empty() || far_row_.back() != e.row()) {
        far_row_.push_back(static_cast<int>(e.row()));
        far_start_.push_back(static_cast<int>(far_col_.size()));
      }
      far_col_.push_back(static_cast<int>(e.col()));
      far_val_.push_back(e.value());
    }
    far_start_.push_back(static_cast<int>(far_col_.size()));
  }
  diag_ = lower_band(A, near_).transpose();
}

double SymmetricBand::operator()(int i, int j) const {
  if (i < j) std::swap(i, j);
  if (i - j <= near_) return diag_(j, i - j);
  const auto row = std::lower_bound(far_row_.begin(), far_row_.end(), i);
  if (i - j > b_ || row == far_row_.end() || *row != i) return 0.0;
  const auto r = row - far_row_.begin();
  double s = 0;
  for (int p = far_start_[r]; p < far_start_[r + 1]; ++p)
    if (far_col_[p] == j) s += far_val_[p];
  return s;
}

namespace {

/// y = A x for A stored by diagonals (d + k n = diagonal k, zero-padded at its
/// end); B > 0: the half-bandwidth at compile time, B = 0: `b_runtime`.
template <int B>
[[gnu::always_inline]] inline void band_multiply_rows(const double* d, int n, int b_runtime, const double* x,
                                                      double* y) {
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

template <int B>
void band_multiply_plain(const double* d, int n, int b_runtime, const double* x, double* y) {
  band_multiply_rows<B>(d, n, b_runtime, x, y);
}

#if RAILDYN_HAVE_AVX2_KERNELS
template <int B>
RAILDYN_AVX2_KERNEL void band_multiply_avx2(const double* d, int n, int b_runtime, const double* x, double* y) {
  band_multiply_rows<B>(d, n, b_runtime, x, y);
}
#endif

/// band_multiply_rows four doubles at a time where the CPU has AVX2 (simd.hpp:
/// the same results).
template <int B>
void band_multiply(const double* d, int n, int b_runtime, const double* x, double* y) {
#if RAILDYN_HAVE_AVX2_KERNELS
  if (cpu_has_avx2()) return band_multiply_avx2<B>(d, n, b_runtime, x, y);
#endif
  band_multiply_plain<B>(d, n, b_runtime, x, y);
}

}  // namespace

namespace {

/// Columns per pass of the block kernels (their accumulators live on the stack).
constexpr int kBlockChunk = 64;

/// multiply_rows' kernel on the columns c0 … c0 + w − 1 (w ≤ kBlockChunk) of
/// X and Y (row length `cols`): band_multiply_rows' products and sums, in its
/// order, for each column.
[[gnu::always_inline]] inline void band_multiply_block_rows(const double* d, int n, int b, const double* X, double* Y,
                                                            int cols, int c0, int w, bool add) {
  double s[kBlockChunk];
  auto row = [&](int i) { return X + static_cast<std::ptrdiff_t>(i) * cols + c0; };
  auto finish = [&](int i) {
    double* __restrict y = Y + static_cast<std::ptrdiff_t>(i) * cols + c0;
    if (add)
      for (int c = 0; c < w; ++c) y[c] += s[c];
    else
      for (int c = 0; c < w; ++c) y[c] = s[c];
  };
  auto edge_row = [&](int i) {
    const double* __restrict xi = row(i);
    for (int c = 0; c < w; ++c) s[c] = d[i] * xi[c];
    for (int k = 1; k <= b; ++k) {
      const double* dk = d + static_cast<std::ptrdiff_t>(k) * n;
      if (i + k < n) {
        const double* __restrict xp = row(i + k);
        const double a = dk[i];
        for (int c = 0; c < w; ++c) s[c] += a * xp[c];
      }
      if (i - k >= 0) {
        const double* __restrict xm = row(i - k);
        const double a = dk[i - k];
        for (int c = 0; c < w; ++c) s[c] += a * xm[c];
      }
    }
    finish(i);
  };
  const int lo = std::min(b, n), hi = std::max(lo, n - b);
  for (int i = 0; i < lo; ++i) edge_row(i);
  for (int i = lo; i < hi; ++i) {
    const double* __restrict xi = row(i);
    const double a0 = d[i];
    for (int c = 0; c < w; ++c) s[c] = a0 * xi[c];
    for (int k = 1; k <= b; ++k) {
      const double* dk = d + static_cast<std::ptrdiff_t>(k) * n;
      const double ap = dk[i], am = dk[i - k];
      const double* __restrict xp = row(i + k);
      const double* __restrict xm = row(i - k);
      for (int c = 0; c < w; ++c) s[c] += ap * xp[c] + am * xm[c];
    }
    finish(i);
  }
  for (int i = hi; i < n; ++i) edge_row(i);
}

void band_multiply_block_plain(const double* d, int n, int b, const double* X, double* Y, int cols, int c0, int w,
                               bool add) {
  band_multiply_block_rows(d, n, b, X, Y, cols, c0, w, add);
}

#if RAILDYN_HAVE_AVX2_KERNELS
RAILDYN_AVX2_KERNEL void band_multiply_block_avx2(const double* d, int n, int b, const double* X, double* Y, int cols,
                                                  int c0, int w, bool add) {
  band_multiply_block_rows(d, n, b, X, Y, cols, c0, w, add);
}
#endif

}  // namespace

namespace {

/// Four doubles: four columns of a block, lane-wise (GCC/Clang vector
/// extension: two SSE2 or one AVX2 instruction; each lane computes exactly what
/// a scalar loop would).
using Quad = double __attribute__((vector_size(32)));

[[gnu::always_inline]] inline Quad load_quad(const double* p) {
  Quad q;
  std::memcpy(&q, p, sizeof q);
  return q;
}
[[gnu::always_inline]] inline void store_quad(double* p, Quad q) { std::memcpy(p, &q, sizeof q); }

/// band_multiply_rows on four columns at once (X, Y point at the block's
/// column c0; rows `cols` apart). B > 0: the half-bandwidth at compile time;
/// B = 0: `b` at run time, and each interior row's sum stops at reach[i], the
/// last k with a nonzero A(i, i ± k) (the terms beyond add ±0: the same values).
template <int B>
[[gnu::always_inline]] inline void band_multiply_quad(const double* d, const int* reach, int n, int b_runtime,
                                                      const double* X, double* Y, int cols, bool add) {
  const int b = B > 0 ? B : b_runtime;
  auto x = [&](int i) { return load_quad(X + static_cast<std::ptrdiff_t>(i) * cols); };
  auto finish = [&](int i, const Quad& s) {
    double* y = Y + static_cast<std::ptrdiff_t>(i) * cols;
    store_quad(y, add ? load_quad(y) + s : s);
  };
  auto edge_row = [&](int i) {
    Quad s = d[i] * x(i);
    for (int k = 1; k <= b; ++k) {
      if (i + k < n) s += d[static_cast<std::ptrdiff_t>(k) * n + i] * x(i + k);
      if (i - k >= 0) s += d[static_cast<std::ptrdiff_t>(k) * n + i - k] * x(i - k);
    }
    finish(i, s);
  };
  const int lo = std::min(b, n), hi = std::max(lo, n - b);
  for (int i = 0; i < lo; ++i) edge_row(i);
  for (int i = lo; i < hi; ++i) {
    Quad s = d[i] * x(i);
    const int r = B > 0 ? B : reach[i];
    for (int k = 1; k <= r; ++k) {
      const double* dk = d + static_cast<std::ptrdiff_t>(k) * n;
      s += dk[i] * x(i + k) + dk[i - k] * x(i - k);
    }
    finish(i, s);
  }
  for (int i = hi; i < n; ++i) edge_row(i);
}

/// twisted_solve on four columns at once (X at the block's column c0, rows
/// `cols` apart): the same windows and order, the top and bottom chains in
/// two quads instead of the two lanes of a pair.
template <int B>
[[gnu::always_inline]] inline void twisted_solve_quad(const double* pairs, const double* mid, int n, int m, double* X,
                                                      int cols) {
  constexpr int ld = B + 1;
  const int mb = n - 2 * m;
  auto at = [&](int i) { return X + static_cast<std::ptrdiff_t>(i) * cols; };
  Quad wt[B], wb[B];
  for (int k = 0; k < B; ++k) wt[k] = load_quad(at(k)), wb[k] = load_quad(at(n - 1 - k));
  int j = 0;
  for (; j < m; ++j) {
    const double* l = pairs + static_cast<std::ptrdiff_t>(j) * ld * 2;
    const Quad yt = wt[0], yb = wb[0];
    store_quad(at(j), yt);
    store_quad(at(n - 1 - j), yb);
    for (int k = 1; k < B; ++k) wt[k - 1] = wt[k] - l[2 * k] * yt, wb[k - 1] = wb[k] - l[2 * k + 1] * yb;
    wt[B - 1] = load_quad(at(j + B)) - l[2 * B] * yt;
    // From j = m − B on, row n − 1 − j − B is in the middle block: the bottom's part starts at 0.
    wb[B - 1] = (j < m - B ? load_quad(at(n - 1 - j - B)) : Quad{}) - l[2 * B + 1] * yb;
  }
  Quad zb[B + 1];
  for (int r = 0; r < mb; ++r) zb[r] = load_quad(at(m + r));
  for (int k = 0; k < B; ++k) zb[k] = wt[k];
  for (int k = 0; k < B; ++k) zb[mb - 1 - k] += wb[k];
  for (int r = 1; r < mb; ++r)
    for (int c = 0; c < r; ++c) zb[r] -= mid[r * mb + c] * zb[c];
  for (int r = 0; r < mb; ++r) zb[r] *= mid[r * mb + r];
  for (int r = mb - 2; r >= 0; --r)
    for (int c = r + 1; c < mb; ++c) zb[r] -= mid[c * mb + r] * zb[c];
  for (int r = 0; r < mb; ++r) store_quad(at(m + r), zb[r]);
  Quad vt[B], vb[B];
  for (int k = 1; k <= B; ++k) vt[k - 1] = zb[k - 1], vb[k - 1] = zb[mb - k];
  for (j = m - 1; j >= 0; --j) {
    const double* l = pairs + static_cast<std::ptrdiff_t>(j) * ld * 2;
    Quad st = load_quad(at(j)) * l[0], sb = load_quad(at(n - 1 - j)) * l[1];
    for (int k = B; k >= 2; --k) st -= l[2 * k] * vt[k - 1], sb -= l[2 * k + 1] * vb[k - 1];
    st -= l[2] * vt[0];
    sb -= l[3] * vb[0];
    store_quad(at(j), st);
    store_quad(at(n - 1 - j), sb);
    for (int k = B - 1; k >= 1; --k) vt[k] = vt[k - 1], vb[k] = vb[k - 1];
    vt[0] = st;
    vb[0] = sb;
  }
}

/// The quad kernels over all column quads of a block (cols a multiple of 4).
template <int B>
[[gnu::always_inline]] inline void band_multiply_quads(const double* d, int n, const double* X, double* Y, int cols,
                                                       bool add) {
  for (int c0 = 0; c0 < cols; c0 += 4) band_multiply_quad<B>(d, nullptr, n, B, X + c0, Y + c0, cols, add);
}
template <int B>
[[gnu::always_inline]] inline void twisted_solve_quads(const double* pairs, const double* mid, int n, int m, double* X,
                                                       int cols) {
  for (int c0 = 0; c0 < cols; c0 += 4) twisted_solve_quad<B>(pairs, mid, n, m, X + c0, cols);
}

template <int B>
void band_multiply_quads_plain(const double* d, int n, const double* X, double* Y, int cols, bool add) {
  band_multiply_quads<B>(d, n, X, Y, cols, add);
}
template <int B>
void twisted_solve_quads_plain(const double* pairs, const double* mid, int n, int m, double* X, int cols) {
  twisted_solve_quads<B>(pairs, mid, n, m, X, cols);
}
#if RAILDYN_HAVE_AVX2_KERNELS
template <int B>
RAILDYN_AVX2_KERNEL void band_multiply_quads_avx2(const double* d, int n, const double* X, double* Y, int cols,
                                                  bool add) {
  band_multiply_quads<B>(d, n, X, Y, cols, add);
}
template <int B>
RAILDYN_AVX2_KERNEL void twisted_solve_quads_avx2(const double* pairs, const double* mid, int n, int m, double* X,
                                                  int cols) {
  twisted_solve_quads<B>(pairs, mid, n, m, X, cols);
}
#endif

template <int B>
void band_multiply_quads_any(const double* d, int n, const double* X, double* Y, int cols, bool add) {
#if RAILDYN_HAVE_AVX2_KERNELS
  if (cpu_has_avx2()) return band_multiply_quads_avx2<B>(d, n, X, Y, cols, add);
#endif
  band_multiply_quads_plain<B>(d, n, X, Y, cols, add);
}
template <int B>
void twisted_solve_quads_any(const double* pairs, const double* mid, int n, int m, double* X, int cols) {
#if RAILDYN_HAVE_AVX2_KERNELS
  if (cpu_has_avx2()) return twisted_solve_quads_avx2<B>(pairs, mid, n, m, X, cols);
#endif
  twisted_solve_quads_plain<B>(pairs, mid, n, m, X, cols);
}

/// The product on four columns at a time for a half-bandwidth above 8 (a
/// one-rail track with a joint's bars, b = 10, most rows reaching 4), each
/// row up to its reach.
[[gnu::always_inline]] inline void band_multiply_profile_quads(const double* d, const int* reach, int n, int b,
                                                               const double* X, double* Y, int cols, bool add) {
  for (int c0 = 0; c0 < cols; c0 += 4) band_multiply_quad<0>(d, reach, n, b, X + c0, Y + c0, cols, add);
}

/// band_solve<0> (one-sided, b > 8) on four columns at a time: column j of L
/// is used up to reach[j], its last nonzero entry (x −= 0·y leaves x as it is).
[[gnu::always_inline]] inline void band_solve_profile_quads(const double* a, const int* reach, int n, int b, double* X,
                                                            int cols) {
  const int ld = b + 1;
  for (int c0 = 0; c0 < cols; c0 += 4) {
    auto at = [&](int i) { return X + static_cast<std::ptrdiff_t>(i) * cols + c0; };
    for (int j = 0; j < n; ++j) {
      const double* l = a + static_cast<std::ptrdiff_t>(j) * ld;
      const Quad y = load_quad(at(j));
      for (int k = 1; k <= reach[j]; ++k) store_quad(at(j + k), load_quad(at(j + k)) - l[k] * y);
    }
    for (int j = n - 1; j >= 0; --j) {
      const double* l = a + static_cast<std::ptrdiff_t>(j) * ld;
      Quad s = load_quad(at(j)) * l[0];
      for (int k = 1; k <= reach[j]; ++k) s -= l[k] * load_quad(at(j + k));
      store_quad(at(j), s);
    }
  }
}

void band_multiply_profile_plain(const double* d, const int* reach, int n, int b, const double* X, double* Y, int cols,
                                 bool add) {
  band_multiply_profile_quads(d, reach, n, b, X, Y, cols, add);
}
void band_solve_profile_plain(const double* a, const int* reach, int n, int b, double* X, int cols) {
  band_solve_profile_quads(a, reach, n, b, X, cols);
}
#if RAILDYN_HAVE_AVX2_KERNELS
RAILDYN_AVX2_KERNEL void band_multiply_profile_avx2(const double* d, const int* reach, int n, int b, const double* X,
                                                    double* Y, int cols, bool add) {
  band_multiply_profile_quads(d, reach, n, b, X, Y, cols, add);
}
RAILDYN_AVX2_KERNEL void band_solve_profile_avx2(const double* a, const int* reach, int n, int b, double* X, int cols) {
  band_solve_profile_quads(a, reach, n, b, X, cols);
}
#endif

/// The quad product for half-bandwidths 1 … 8; false for others.
bool band_multiply_by_quads(const double* d, int n, int b, const double* X, double* Y, int cols, bool add) {
  switch (b) {
    case 1: band_multiply_quads_any<1>(d, n, X, Y, cols, add); return true;
    case 2: band_multiply_quads_any<2>(d, n, X, Y, cols, add); return true;
    case 3: band_multiply_quads_any<3>(d, n, X, Y, cols, add); return true;
    case 4: band_multiply_quads_any<4>(d, n, X, Y, cols, add); return true;
    case 5: band_multiply_quads_any<5>(d, n, X, Y, cols, add); return true;
    case 6: band_multiply_quads_any<6>(d, n, X, Y, cols, add); return true;
    case 7: band_multiply_quads_any<7>(d, n, X, Y, cols, add); return true;
    case 8: band_multiply_quads_any<8>(d, n, X, Y, cols, add); return true;
    default: return false;
  }
}

}  // namespace

void SymmetricBand::multiply_rows(const double* X, double* Y, int cols, bool add) const {
  if (!far_row_.empty()) {
    // Wide (entries beyond the near band; no one-rail track has them): column
    // by column through multiply().
    Eigen::VectorXd x(n_), y(n_);
    for (int c = 0; c < cols; ++c) {
      for (int i = 0; i < n_; ++i) x[i] = X[static_cast<std::ptrdiff_t>(i) * cols + c];
      multiply(x, y);
      for (int i = 0; i < n_; ++i) {
        double& out = Y[static_cast<std::ptrdiff_t>(i) * cols + c];
        out = add ? out + y[i] : y[i];
      }
    }
    return;
  }
  const double* d = diag_.data();
  // Four columns at a time, the band compiled in: the common case.
  if (cols % 4 == 0 && band_multiply_by_quads(d, n_, near_, X, Y, cols, add)) return;
  if (cols % 4 == 0 && near_ > 8) {
    // Wider bands (a joint's bars) are wide in a few rows only: each row's
    // reach, found here (a few percent of the product's cost for a block).
    std::vector<int> reach(static_cast<std::size_t>(n_), 0);
    for (int i = 0; i < n_; ++i) {
      int r = near_;
      auto zero = [&](int k) {
        const double* dk = d + static_cast<std::ptrdiff_t>(k) * n_;
        return (i + k >= n_ || dk[i] == 0) && (i - k < 0 || dk[i - k] == 0);
      };
      while (r > 0 && zero(r)) --r;
      reach[static_cast<std::size_t>(i)] = r;
    }
#if RAILDYN_HAVE_AVX2_KERNELS
    if (cpu_has_avx2()) return band_multiply_profile_avx2(d, reach.data(), n_, near_, X, Y, cols, add);
#endif
    return band_multiply_profile_plain(d, reach.data(), n_, near_, X, Y, cols, add);
  }
  for (int c0 = 0; c0 < cols; c0 += kBlockChunk) {
    const int w = std::min(kBlockChunk, cols - c0);
#if RAILDYN_HAVE_AVX2_KERNELS
    if (cpu_has_avx2()) {
      band_multiply_block_avx2(d, n_, near_, X, Y, cols, c0, w, add);
      continue;
    }
#endif
    band_multiply_block_plain(d, n_, near_, X, Y, cols, c0, w, add);
  }
}

void SymmetricBand::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.resize(n_);
  const double* d = diag_.data();
  switch (near_) {
    case 1: band_multiply<1>(d, n_, near_, x.data(), y.data()); break;
    case 2: band_multiply<2>(d, n_, near_, x.data(), y.data()); break;
    case 3: band_multiply<3>(d, n_, near_, x.data(), y.data()); break;
    case 4: band_multiply<4>(d, n_, near_, x.data(), y.data()); break;
    case 5: band_multiply<5>(d, n_, near_, x.data(), y.data()); break;
    case 6: band_multiply<6>(d, n_, near_, x.data(), y.data()); break;
    case 7: band_multiply<7>(d, n_, near_, x.data(), y.data()); break;
    case 8: band_multiply<8>(d, n_, near_, x.data(), y.data()); break;
    default: band_multiply<0>(d, n_, near_, x.data(), y.data()); break;
  }
  const int* start = far_start_.data();
  const int* col = far_col_.data();
  const double* val = far_val_.data();
  double* out = y.data();
  const double* in = x.data();
  for (std::size_t r = 0; r < far_row_.size(); ++r) {
    double s = 0;
    for (int p = start[r]; p < start[r + 1]; ++p) s += val[p] * in[col[p]];
    out[far_row_[r]] += s;
  }
}

/// The wide factor P A Pᵀ = L D Lᵀ: order[k] is the DOF of A eliminated k-th;
/// L strictly below its diagonal, once by rows (row_*) and once by columns
/// (col_*), indices in elimination order; inv_d = 1 / D.
struct BandedCholesky::WideFactor {
  std::vector<int> order, row_start, row_col, col_start, col_row;
  std::vector<double> row_val, col_val, inv_d;
  // Or, when `core` is set, the condensed factor (condense() below): the
  // retained DOFs R (`retained[k]` = the DOF of A that is row k of the core)
  // in a band factor of their Schur complement S, and the interior I as small
  // blocks ("leaves") c = 0, 1, …: DOFs leaf_dof[leaf_start[c] …) (s of them,
  // ascending), their neighbours in R (core rows) leaf_nbr[nbr_start[c] …)
  // (t); the LDLᵀ factor of the leaf's block A_cc, a band of half-bandwidth
  // leaf_band[c] by rows from leaf_l[l_start[c]] (row a: 1 / D(a), then
  // L(a, a − 1), …, L(a, a − band), zero beyond the leaf), and from
  // leaf_w[w_start[c]] W_c = A_cc⁻¹ A_cR (s × t, row-major).
  std::shared_ptr<const BandedCholesky> core;
  // The couplings A_Rc by entries: leaf c has coupling_start[c] …, each a core
  // row, the leaf-local DOF and the value.
  std::vector<int> retained, leaf_start, leaf_dof, nbr_start, leaf_nbr, leaf_band, l_start, w_start;
  std::vector<int> coupling_start, coupling_row, coupling_dof;
  // The retained DOFs as runs of consecutive DOFs: run r is DOFs run_dof[r] …
  // run_dof[r] + run_length[r] − 1, core rows from run_row[r] (gathers by copies).
  std::vector<int> run_dof, run_row, run_length;
  std::vector<double> leaf_l, leaf_w, coupling_val;
  double cost = 0;  // estimated instructions per solve (the choice between factors)
  // (Static members here: a nested class has the access of BandedCholesky's members.)
  static std::shared_ptr<WideFactor> condense(const Eigen::SparseMatrix<double>& A, int reach, bool& failed);
  /// The band factorisation (b ≤ kMaxBandwidth) of A into c; the pivot test
  /// against `reference` (A's diagonal if null).
  static void compute_band(BandedCholesky& c, const Eigen::SparseMatrix<double>& A, const double* reference);
};

BandedCholesky::BandedCholesky(const Eigen::SparseMatrix<double>& A) { compute(A); }

namespace {

/// Approximate minimum degree order of the symmetric A (the lower triangle
/// mirrored): order[k] = the DOF eliminated k-th.
std::vector<int> minimum_degree_order(const Eigen::SparseMatrix<double>& A) {
  const Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p;
  Eigen::AMDOrdering<int>()(full, p);
  return std::vector<int>(p.indices().data(), p.indices().data() + p.indices().size());
}

/// Right-looking band LDLᵀ, in place, of the first `eliminate` columns of the
/// size × size band a ((b + 1) per column, a[j (b+1) + k] = A(j+k, j)): column
/// j gives D(j) and L(·, j), then updates the trailing (b × b) triangle,
/// A(j+m, j+k) −= L(j+m, j) D(j) L(j+k, j); afterwards a[j (b+1)] = 1 / D(j)
/// and a[j (b+1) + k] = L(j+k, j). Columns ≥ eliminate are left holding their
/// Schur complement. False if a pivot fails the test (diagonal: the original
/// diagonal entries, stride apart).
bool eliminate_band(double* a, int b, int size, int eliminate, const double* diagonal, int stride) {
  const int ld = b + 1;
  for (int j = 0; j < eliminate; ++j) {
    double* col = a + static_cast<std::ptrdiff_t>(j) * ld;
    const double d = col[0];
    // A pivot that lost all but round-off of its original diagonal means the
    // matrix is numerically singular (e.g. stiffnesses 1e16 times apart).
    if (!(d > 1e-13 * diagonal[static_cast<std::ptrdiff_t>(j) * stride]) || !std::isfinite(d)) return false;
    const int kmax = std::min(b, size - 1 - j);
    for (int k = 1; k <= kmax; ++k) {
      double* target = a + static_cast<std::ptrdiff_t>(j + k) * ld;  // column j + k
      const double lk = col[k] / d;
      for (int m = k; m <= kmax; ++m) target[m - k] -= col[m] * lk;  // col[m] = L(j+m, j) D(j)
    }
    for (int k = 1; k <= kmax; ++k) col[k] /= d;
    col[0] = 1.0 / d;
  }
  return true;
}

/// The leaves of the condensed wide factor: the DOFs of A with no coupling
/// farther than `reach` from them in the DOF numbering (a beam sleeper's
/// nodes, reach 3: two DOFs per node), in connected groups of at most
/// kMaxLeaf DOFs and neighbours; the rest (the rails and the seats) is
/// retained. The reaches tried (the cheapest factor is kept).
constexpr int kMaxLeaf = 64;
constexpr int kLeafReaches[] = {1, 2, 3, 4, 5, 6, 8, 12, 16};

/// Estimated instructions per solve of a band factor (callgrind, fitted to
/// bench_two_rails): the twisted kernel (b ≤ 8) ≈ 11 + 3.7 b per row (one
/// rail b = 4: 25.6; two rails b = 7: 36.6), the one-sided one with the band
/// at run time ≈ 10 + 9 b (b = 15: 145).
double band_solve_cost(int n, int b) { return n * (b <= 8 ? 11.0 + 3.7 * b : 10.0 + 9.0 * b); }

}  // namespace

/// Block elimination of the leaves (exact, not an approximation):
///   A = [A_II A_IR; A_RI A_RR],  S = A_RR − A_RI A_II⁻¹ A_IR  (retained DOFs in
///   their original order, S banded if the leaves were what made A wide),
///   A x = y  ⇔  S x_R = y_R − Wᵀ y_I,  x_I = A_II⁻¹ y_I − W x_R  (W = A_II⁻¹ A_IR),
/// A_II block diagonal (one block per leaf). Each leaf's block is factorised
/// LDLᵀ with the pivot test of eliminate_band against A's diagonal; S's band
/// factor tests its pivots against A's diagonal too. Returns null if A does
/// not have this shape (a leaf too large, S's band wider than kMaxBandwidth);
/// `failed` is set if A is not (numerically) positive definite.
std::shared_ptr<BandedCholesky::WideFactor> BandedCholesky::WideFactor::condense(const Eigen::SparseMatrix<double>& A,
                                                                                 int reach, bool& failed) {
  failed = false;
  const int n = static_cast<int>(A.rows());
  std::vector<std::vector<std::pair<int, double>>> adj(n);  // off-diagonal entries, both triangles
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  std::vector<char> leaf(n, 1);
  for (int j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (i < j) continue;
      if (i == j) {
        diagonal[i] += it.value();
        continue;
      }
      adj[i].emplace_back(j, it.value());
      adj[j].emplace_back(i, it.value());
      if (i - j > reach) leaf[i] = leaf[j] = 0;
    }
  std::vector<int> core_row(n, -1);
  auto f = std::make_shared<WideFactor>();
  for (int i = 0; i < n; ++i)
    if (!leaf[i]) {
      core_row[i] = static_cast<int>(f->retained.size());
      f->retained.push_back(i);
    }
  const int nr = static_cast<int>(f->retained.size());
  if (nr == 0 || nr == n) return nullptr;
  for (int r = 0; r < nr; ++r)
    if (r > 0 && f->retained[r] == f->retained[r - 1] + 1) {
      ++f->run_length.back();
    } else {
      f->run_dof.push_back(f->retained[r]);
      f->run_row.push_back(r);
      f->run_length.push_back(1);
    }
  // S starts as A_RR; each leaf subtracts A_RI A_II⁻¹ A_IR on its neighbours.
  std::map<std::pair<int, int>, double> s;  // (row, column) of S's lower triangle, core rows
  for (int r = 0; r < nr; ++r) {
    const int i = f->retained[r];
    s[{r, r}] += diagonal[i];
    for (const auto& [j, v] : adj[i])
      if (core_row[j] >= 0 && core_row[j] < r) s[{r, core_row[j]}] += v;
  }
  std::vector<char> seen(n, 0);
  f->leaf_start.push_back(0);
  f->nbr_start.push_back(0);
  f->l_start.push_back(0);
  f->coupling_start.push_back(0);
  f->w_start.push_back(0);
  for (int i0 = 0; i0 < n; ++i0) {
    if (!leaf[i0] || seen[i0]) continue;
    std::vector<int> dofs{i0}, nbrs;  // the leaf (breadth first), its core neighbours
    seen[i0] = 1;
    for (std::size_t q = 0; q < dofs.size(); ++q)
      for (const auto& [j, v] : adj[dofs[q]]) {
        if (leaf[j] && !seen[j]) {
          seen[j] = 1;
          dofs.push_back(j);
          if (static_cast<int>(dofs.size()) > kMaxLeaf) return nullptr;
        } else if (!leaf[j] && std::find(nbrs.begin(), nbrs.end(), core_row[j]) == nbrs.end()) {
          nbrs.push_back(core_row[j]);
        }
      }
    std::sort(dofs.begin(), dofs.end());
    std::sort(nbrs.begin(), nbrs.end());
    const int ns = static_cast<int>(dofs.size()), nt = static_cast<int>(nbrs.size());
    if (nt > kMaxLeaf) return nullptr;
    Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(ns, ns), acr = Eigen::MatrixXd::Zero(ns, nt);
    for (int a = 0; a < ns; ++a) {
      acc(a, a) = diagonal[dofs[a]];
      for (const auto& [j, v] : adj[dofs[a]]) {
        if (leaf[j]) {
          acc(a, std::lower_bound(dofs.begin(), dofs.end(), j) - dofs.begin()) += v;
        } else {
          acr(a, std::lower_bound(nbrs.begin(), nbrs.end(), core_row[j]) - nbrs.begin()) += v;
          f->coupling_row.push_back(core_row[j]);
          f->coupling_dof.push_back(a);
          f->coupling_val.push_back(v);
        }
      }
    }
    // LDLᵀ of the leaf's block in its DOF order, the pivot test of eliminate_band.
    Eigen::MatrixXd l = acc;
    for (int j = 0; j < ns; ++j) {
      double d = l(j, j);
      for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k) * l(k, k);
      if (!(d > 1e-13 * diagonal[dofs[j]]) || !std::isfinite(d)) {
        failed = true;
        return nullptr;
      }
      l(j, j) = d;
      for (int i = j + 1; i < ns; ++i) {
        double v = l(i, j);
        for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k) * l(k, k);
        l(i, j) = v / d;
      }
    }
    int band = 0;  // of the leaf's block in its DOF order; its factor has no fill beyond
    for (int j = 0; j < ns; ++j)
      for (int i = j + 1; i < ns; ++i)
        if (acc(i, j) != 0) band = std::max(band, i - j);
    Eigen::MatrixXd w = acr;  // W = A_cc⁻¹ A_cR by the factor
    for (int c = 0; c < nt; ++c) {
      for (int i = 1; i < ns; ++i)
        for (int k = 0; k < i; ++k) w(i, c) -= l(i, k) * w(k, c);
      for (int i = 0; i < ns; ++i) w(i, c) /= l(i, i);
      for (int i = ns - 2; i >= 0; --i)
        for (int k = i + 1; k < ns; ++k) w(i, c) -= l(k, i) * w(k, c);
    }
    const Eigen::MatrixXd update = acr.transpose() * w;  // A_RI A_II⁻¹ A_IR on the neighbours
    for (int a = 0; a < nt; ++a)
      for (int b = 0; b <= a; ++b) s[{nbrs[a], nbrs[b]}] -= 0.5 * (update(a, b) + update(b, a));
    f->leaf_dof.insert(f->leaf_dof.end(), dofs.begin(), dofs.end());
    f->leaf_nbr.insert(f->leaf_nbr.end(), nbrs.begin(), nbrs.end());
    f->leaf_band.push_back(band);
    for (int a = 0; a < ns; ++a) {
      f->leaf_l.push_back(1.0 / l(a, a));
      for (int k = 1; k <= band; ++k) f->leaf_l.push_back(a - k >= 0 ? l(a, a - k) : 0.0);
    }
    for (int a = 0; a < ns; ++a)
      for (int b = 0; b < nt; ++b) f->leaf_w.push_back(w(a, b));
    f->leaf_start.push_back(static_cast<int>(f->leaf_dof.size()));
    f->nbr_start.push_back(static_cast<int>(f->leaf_nbr.size()));
    f->l_start.push_back(static_cast<int>(f->leaf_l.size()));
    f->w_start.push_back(static_cast<int>(f->leaf_w.size()));
    f->coupling_start.push_back(static_cast<int>(f->coupling_row.size()));
    // Per row: the copy in, the two substitutions (≈ 5 + 3 b each) and x_I = z − W x_R
    // (≈ 5 + 4 t); per coupling ≈ 10 (callgrind, layout 2: ≈ 1 060 per 20-DOF sleeper).
    // A band above 4 runs with the band at run time: ≈ 12 b per row instead of 6 b.
    f->cost += ns * (22.0 + (band <= 4 ? 6.0 : 12.0) * band + 4.0 * nt) +
               10.0 * (static_cast<double>(f->coupling_row.size()) - f->coupling_start[f->coupling_start.size() - 2]) +
               60;
  }
  int bs = 0;
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto& [rc, v] : s) {
    bs = std::max(bs, rc.first - rc.second);
    entries.emplace_back(rc.first, rc.second, v);
    if (rc.first != rc.second) entries.emplace_back(rc.second, rc.first, v);
  }
  if (bs > kMaxBandwidth) return nullptr;
  f->cost += band_solve_cost(nr, bs) + 30.0 * static_cast<double>(f->run_dof.size());  // the copies by runs
  Eigen::SparseMatrix<double> S(nr, nr);
  S.setFromTriplets(entries.begin(), entries.end());
  Eigen::VectorXd reference(nr);
  for (int r = 0; r < nr; ++r) reference[r] = diagonal[f->retained[r]];
  auto core = std::make_shared<BandedCholesky>();
  compute_band(*core, S, reference.data());
  if (!core->info()) {
    failed = true;
    return nullptr;
  }
  f->core = std::move(core);
  return f;
}

void BandedCholesky::compute(const Eigen::SparseMatrix<double>& A) {
  n_ = static_cast<int>(A.rows());
  b_ = half_bandwidth(A);
  wide_.reset();
  if (b_ > kMaxBandwidth) {
    // Wide band: a sparse LDLᵀ in minimum degree order, or the leaves
    // condensed onto a band (exact block elimination), whichever solves in
    // fewer instructions by estimate; the same pivot test.
    auto f = std::make_shared<WideFactor>();
    f->order = minimum_degree_order(A);
    std::vector<int> position(n_);
    for (int k = 0; k < n_; ++k) position[f->order[k]] = k;
    std::vector<Eigen::Triplet<double>> entries;  // the lower triangle of P A Pᵀ
    for (int j = 0; j < A.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
        if (it.row() >= j) {
          const int r = position[it.row()], c = position[j];
          entries.emplace_back(std::max(r, c), std::min(r, c), it.value());
        }
    Eigen::SparseMatrix<double> B(n_, n_);
    B.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(B);
    const Eigen::VectorXd d = ldlt.vectorD();
    ok_ = ldlt.info() == Eigen::Success && d.allFinite();
    for (int k = 0; k < n_ && ok_; ++k) ok_ = d[k] > 1e-13 * B.coeff(k, k);
    if (!ok_) return;
    const Eigen::SparseMatrix<double>& L = ldlt.matrixL().nestedExpression();
    f->row_start.assign(n_ + 1, 0);
    f->col_start.assign(n_ + 1, 0);
    for (int j = 0; j < n_; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        if (it.row() > j) ++f->col_start[j + 1], ++f->row_start[it.row() + 1];
    for (int k = 0; k < n_; ++k) {
      f->col_start[k + 1] += f->col_start[k];
      f->row_start[k + 1] += f->row_start[k];
    }
    const int nnz = f->col_start[n_];
    f->col_row.resize(nnz);
    f->col_val.resize(nnz);
    f->row_col.resize(nnz);
    f->row_val.resize(nnz);
    std::vector<int> next(f->row_start.begin(), f->row_start.end() - 1);
    for (int j = 0, p = 0; j < n_; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        if (it.row() > j) {
          const int i = static_cast<int>(it.row());
          f->col_row[p] = i;
          f->col_val[p++] = it.value();
          f->row_col[next[i]] = j;  // columns ascending within each row
          f->row_val[next[i]++] = it.value();
        }
    f->inv_d.resize(n_);
    for (int k = 0; k < n_; ++k) f->inv_d[k] = 1.0 / d[k];
    // ≈ 8.5 per entry of L and pass, ≈ 7 per row and pass (callgrind, layouts 2 and 4: 381 k and 438 k).
    f->cost = 17.0 * nnz + 14.0 * n_;
    for (const int reach : kLeafReaches) {
      bool failed = false;
      auto c = WideFactor::condense(A, reach, failed);
      if (c && c->cost < f->cost) f = std::move(c);
    }
    work_.resize(n_);  // condensed: the core's vector, then the leaves' z_I
    wide_ = std::move(f);
    return;
  }
  WideFactor::compute_band(*this, A, nullptr);
}

void BandedCholesky::WideFactor::compute_band(BandedCholesky& c, const Eigen::SparseMatrix<double>& A,
                                              const double* reference) {
  c.n_ = static_cast<int>(A.rows());
  c.b_ = half_bandwidth(A);
  c.wide_.reset();
  const Eigen::MatrixXd band = lower_band(A, c.b_);
  // The pivot test's reference: A's diagonal, or (a condensed core) the
  // diagonal of the matrix it was condensed from.
  const Eigen::VectorXd diagonal = reference ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(reference, c.n_))
                                             : Eigen::VectorXd(band.row(0).transpose());
  c.split_ = 0;
  c.middle_.clear();
  if (c.b_ < 1 || c.b_ > 8 || c.n_ < 5 * c.b_) {  // one-sided
    c.band_ = band;
    c.ok_ = eliminate_band(c.band_.data(), c.b_, c.n_, c.n_, diagonal.data(), 1);
    return;
  }
  // Twisted: top T = 0 … m − 1, bottom n − 1 … n − m (numbered from the end),
  // middle M = the mb DOFs between. T and the bottom are more than b apart,
  // so each is a band factorisation of its rows and M, and M's block
  // receives both Schur complements.
  const int b = c.b_, m = (c.n_ - b) / 2, mb = c.n_ - 2 * m;
  c.split_ = m;
  Eigen::MatrixXd top = Eigen::MatrixXd::Zero(b + 1, m + mb), bottom = Eigen::MatrixXd::Zero(b + 1, m + mb);
  for (int j = 0; j < m + mb; ++j)
    for (int k = 0; k <= b && j + k < m + mb; ++k) top(k, j) = band(k, j);
  for (int r = 0; r < m; ++r)  // bottom(k, r) = A(n−1−r, n−1−r−k); its M × M part stays 0
    for (int k = 0; k <= b; ++k) bottom(k, r) = band(k, c.n_ - 1 - r - k);
  const Eigen::VectorXd bottom_diagonal = diagonal.reverse();
  c.ok_ = eliminate_band(top.data(), b, m + mb, m, diagonal.data(), 1) &&
          eliminate_band(bottom.data(), b, m + mb, m, bottom_diagonal.data(), 1);
  if (!c.ok_) return;
  c.band_.resize(2 * (b + 1), m);
  for (int j = 0; j < m; ++j)
    for (int k = 0; k <= b; ++k) c.band_(2 * k, j) = top(k, j), c.band_(2 * k + 1, j) = bottom(k, j);
  // M's block S = A_MM − (top's Schur complement) − (bottom's); row r of M is
  // DOF m + r, the bottom's row m + mb − 1 − r. Then S = L D Lᵀ, dense.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(mb, mb);
  for (int c = 0; c < mb; ++c)
    for (int r = c; r < mb && r - c <= b; ++r) S(r, c) = S(c, r) = top(r - c, m + c) + bottom(r - c, m + mb - 1 - r);
  c.middle_.assign(static_cast<std::size_t>(mb) * mb, 0.0);
  for (int j = 0; j < mb; ++j) {
    double d = S(j, j);
    for (int k = 0; k < j; ++k) d -= S(j, k) * S(j, k) * S(k, k);
    if (!(d > 1e-13 * diagonal[m + j]) || !std::isfinite(d)) {
      c.ok_ = false;
      return;
    }
    S(j, j) = d;
    for (int i = j + 1; i < mb; ++i) {
      double s = S(i, j);
      for (int k = 0; k < j; ++k) s -= S(i, k) * S(j, k) * S(k, k);
      S(i, j) = s / d;
    }
  }
  for (int i = 0; i < mb; ++i) {
    for (int j = 0; j < i; ++j) c.middle_[static_cast<std::size_t>(i) * mb + j] = S(i, j);
    c.middle_[static_cast<std::size_t>(i) * mb + i] = 1.0 / S(i, i);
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

/// A leaf's L D Lᵀ z = y in place (z holds y on entry), l by rows (WideFactor:
/// row a = 1 / D(a), L(a, a − 1) … L(a, a − b)); B > 0: b at compile time, the
/// rows ≥ B with a register window as in band_solve.
template <int B>
void leaf_solve(const double* l, int n, int b_runtime, double* z) {
  const int b = B > 0 ? B : b_runtime, ld = b + 1;
  int a = 0;
  for (; a < std::min(n, b); ++a) {  // forward: z_a −= Σ_k L(a, a − k) z_{a−k}
    double s = z[a];
    for (int k = 1; k <= a; ++k) s -= l[a * ld + k] * z[a - k];
    z[a] = s;
  }
  if constexpr (B > 0) {
    if (a < n) {
      double w[B];  // w[k − 1] = z_{a−k}
      for (int k = 1; k <= B; ++k) w[k - 1] = z[a - k];
      for (; a < n; ++a) {
        const double* r = l + a * ld;
        double s = z[a];
        for (int k = B; k >= 2; --k) s -= r[k] * w[k - 1];
        s -= r[1] * w[0];
        z[a] = s;
        for (int k = B - 1; k >= 1; --k) w[k] = w[k - 1];
        w[0] = s;
      }
    }
  } else {
    for (; a < n; ++a) {
      double s = z[a];
      for (int k = 1; k <= b; ++k) s -= l[a * ld + k] * z[a - k];
      z[a] = s;
    }
  }
  // Backward: z_a = z_a / D(a) − Σ_k L(a + k, a) z_{a+k}.
  for (a = n - 1; a >= std::max(0, n - b); --a) {
    double s = z[a] * l[a * ld];
    for (int k = 1; k <= n - 1 - a; ++k) s -= l[(a + k) * ld + k] * z[a + k];
    z[a] = s;
  }
  if constexpr (B > 0) {
    if (a >= 0) {
      double v[B];  // v[k − 1] = z_{a+k}
      for (int k = 1; k <= B; ++k) v[k - 1] = z[a + k];
      for (; a >= 0; --a) {
        double s = z[a] * l[a * ld];
        for (int k = B; k >= 2; --k) s -= l[(a + k) * ld + k] * v[k - 1];
        s -= l[(a + 1) * ld + 1] * v[0];
        z[a] = s;
        for (int k = B - 1; k >= 1; --k) v[k] = v[k - 1];
        v[0] = s;
      }
    }
  } else {
    for (; a >= 0; --a) {
      double s = z[a] * l[a * ld];
      for (int k = 1; k <= b; ++k) s -= l[(a + k) * ld + k] * z[a + k];
      z[a] = s;
    }
  }
}

/// A leaf's x_I = z_I − W x_R (W s × t row-major; T > 0: t at compile time).
template <int T>
void leaf_back(const double* w, const int* nbr, const double* z, const double* xr, const int* dof, int ns,
               int t_runtime, double* x) {
  const int t = T > 0 ? T : t_runtime;
  double xn[T > 0 ? T : kMaxLeaf];
  for (int k = 0; k < t; ++k) xn[k] = xr[nbr[k]];
  for (int a = 0; a < ns; ++a) {
    double s = z[a];
    for (int k = 0; k < t; ++k) s -= w[a * t + k] * xn[k];
    x[dof[a]] = s;
  }
}

/// Two doubles, one per chain of the twisted solve (GCC/Clang vector
/// extension: SSE2 on x86-64, NEON on ARM; lane-wise, so each lane computes
/// exactly what a scalar loop would).
using Pair = double __attribute__((vector_size(16)));

/// The twisted solve (BandedCholesky's class comment), B = b ≥ 1: pairs the
/// factor, 2 (B + 1) per column (lane 0 the top's, lane 1 the bottom's),
/// mid the middle block of mb DOFs (m … m + mb − 1). x holds rhs on entry; the
/// bottom's x is xr[−r] = x[n − 1 − r].
template <int B>
void twisted_solve(const double* pairs, const double* mid, int n, int m, double* x) {
  constexpr int ld = B + 1;
  const int mb = n - 2 * m;
  double* const xr = x + (n - 1);
  const Pair* l0 = reinterpret_cast<const Pair*>(pairs);
  // Forward: w[k] holds both chains' pending x_{j+k}; row j is final when it
  // leaves. In the last B rows the chains reach M: the top loads M's
  // right-hand side, the bottom 0, so that the two windows add up to M's
  // pending values.
  Pair w[B];
  for (int k = 0; k < B; ++k) w[k] = Pair{x[k], xr[-k]};
  int j = 0;
  for (; j < m - B; ++j) {
    const Pair* l = l0 + static_cast<std::ptrdiff_t>(j) * ld;
    const Pair y = w[0];
    x[j] = y[0];
    xr[-j] = y[1];
    for (int k = 1; k < B; ++k) w[k - 1] = w[k] - l[k] * y;
    w[B - 1] = Pair{x[j + B], xr[-(j + B)]} - l[B] * y;
  }
  for (; j < m; ++j) {
    const Pair* l = l0 + static_cast<std::ptrdiff_t>(j) * ld;
    const Pair y = w[0];
    x[j] = y[0];
    xr[-j] = y[1];
    for (int k = 1; k < B; ++k) w[k - 1] = w[k] - l[k] * y;
    w[B - 1] = Pair{x[j + B], 0.0} - l[B] * y;  // x_{j+B} is in M: the bottom's part starts at 0
  }
  // w[k] = (top's pending x_{m+k}, bottom's pending contribution to x_{m+mb−1−k}).
  double* z = x + m;
  double zb[B + 1];
  for (int r = 0; r < mb; ++r) zb[r] = z[r];
  for (int k = 0; k < B; ++k) zb[k] = w[k][0];
  for (int k = 0; k < B; ++k) zb[mb - 1 - k] += w[k][1];
  // The middle block: L D Lᵀ z = y, dense.
  for (int r = 1; r < mb; ++r)
    for (int c = 0; c < r; ++c) zb[r] -= mid[r * mb + c] * zb[c];
  for (int r = 0; r < mb; ++r) zb[r] *= mid[r * mb + r];
  for (int r = mb - 2; r >= 0; --r)
    for (int c = r + 1; c < mb; ++c) zb[r] -= mid[c * mb + r] * zb[c];
  for (int r = 0; r < mb; ++r) z[r] = zb[r];

  // Backward, from the middle outwards: x_j = y_j / D(j) − Σ_k L(j+k, j) x_{j+k},
  // the newest value entering last; v[k − 1] = x_{j+k}.
  Pair v[B];
  for (int k = 1; k <= B; ++k) v[k - 1] = Pair{zb[k - 1], zb[mb - k]};
  for (j = m - 1; j >= 0; --j) {
    const Pair* l = l0 + static_cast<std::ptrdiff_t>(j) * ld;
    Pair s = Pair{x[j], xr[-j]} * l[0];
    for (int k = B; k >= 2; --k) s -= l[k] * v[k - 1];
    s -= l[1] * v[0];
    x[j] = s[0];
    xr[-j] = s[1];
    for (int k = B - 1; k >= 1; --k) v[k] = v[k - 1];
    v[0] = s;
  }
}

}  // namespace

void BandedCholesky::solve_column(double* x) const {
  if (wide_ && wide_->core) {
    // Condensed: z_I = A_II⁻¹ y_I, y_R −= A_RI z_I (= Wᵀ y_I), S x_R = y_R
    // (band), x_I = z_I − W x_R.
    const WideFactor& f = *wide_;
    const int nr = static_cast<int>(f.retained.size());
    double* __restrict xr = work_.data();
    double* __restrict zi = work_.data() + nr;
    const int runs = static_cast<int>(f.run_dof.size());
    for (int r = 0; r < runs; ++r) std::copy_n(x + f.run_dof[r], f.run_length[r], xr + f.run_row[r]);
    const int leaves = static_cast<int>(f.leaf_start.size()) - 1;
    for (int c = 0; c < leaves; ++c) {
      const int* dof = f.leaf_dof.data() + f.leaf_start[c];
      double* z = zi + f.leaf_start[c];
      const int ns = f.leaf_start[c + 1] - f.leaf_start[c];
      for (int a = 0; a < ns; ++a) z[a] = x[dof[a]];
      const double* l = f.leaf_l.data() + f.l_start[c];
      switch (f.leaf_band[c]) {
        case 1: leaf_solve<1>(l, ns, 1, z); break;
        case 2: leaf_solve<2>(l, ns, 2, z); break;
        case 3: leaf_solve<3>(l, ns, 3, z); break;
        case 4: leaf_solve<4>(l, ns, 4, z); break;
        default: leaf_solve<0>(l, ns, f.leaf_band[c], z); break;
      }
      for (int p = f.coupling_start[c]; p < f.coupling_start[c + 1]; ++p)
        xr[f.coupling_row[p]] -= f.coupling_val[p] * z[f.coupling_dof[p]];
    }
    f.core->solve_column(xr);
    for (int c = 0; c < leaves; ++c) {
      const int ns = f.leaf_start[c + 1] - f.leaf_start[c], nt = f.nbr_start[c + 1] - f.nbr_start[c];
      const int* dof = f.leaf_dof.data() + f.leaf_start[c];
      const int* nbr = f.leaf_nbr.data() + f.nbr_start[c];
      const double* w = f.leaf_w.data() + f.w_start[c];
      const double* z = zi + f.leaf_start[c];
      switch (nt) {
        case 1: leaf_back<1>(w, nbr, z, xr, dof, ns, 1, x); break;
        case 2: leaf_back<2>(w, nbr, z, xr, dof, ns, 2, x); break;
        case 3: leaf_back<3>(w, nbr, z, xr, dof, ns, 3, x); break;
        case 4: leaf_back<4>(w, nbr, z, xr, dof, ns, 4, x); break;
        default: leaf_back<0>(w, nbr, z, xr, dof, ns, nt, x); break;
      }
    }
    for (int r = 0; r < runs; ++r) std::copy_n(xr + f.run_row[r], f.run_length[r], x + f.run_dof[r]);
    return;
  }
  if (wide_) {
    // Forward L y = P x by rows, y in work_ (elimination order); backward
    // Lᵀ z = D⁻¹ y by columns, z overwriting y and written back to x at Pᵀ.
    // Both inner loops are gathers: one index, two loads, a multiply and a
    // subtraction per entry of L.
    const WideFactor& f = *wide_;
    const int* __restrict order = f.order.data();
    const int* __restrict row_start = f.row_start.data();
    const int* __restrict row_col = f.row_col.data();
    const double* __restrict row_val = f.row_val.data();
    const int* __restrict col_start = f.col_start.data();
    const int* __restrict col_row = f.col_row.data();
    const double* __restrict col_val = f.col_val.data();
    const double* __restrict inv_d = f.inv_d.data();
    double* __restrict y = work_.data();
    for (int k = 0; k < n_; ++k) {
      double s = x[order[k]];
      for (int p = row_start[k]; p < row_start[k + 1]; ++p) s -= row_val[p] * y[row_col[p]];
      y[k] = s;
    }
    for (int k = n_ - 1; k >= 0; --k) {
      double s = y[k] * inv_d[k];
      for (int p = col_start[k]; p < col_start[k + 1]; ++p) s -= col_val[p] * y[col_row[p]];
      y[k] = s;
      x[order[k]] = s;
    }
    return;
  }
  const double* a = band_.data();
  if (split_ > 0) {
    const double* mid = middle_.data();
    switch (b_) {
      case 1: return twisted_solve<1>(a, mid, n_, split_, x);
      case 2: return twisted_solve<2>(a, mid, n_, split_, x);
      case 3: return twisted_solve<3>(a, mid, n_, split_, x);
      case 4: return twisted_solve<4>(a, mid, n_, split_, x);
      case 5: return twisted_solve<5>(a, mid, n_, split_, x);
      case 6: return twisted_solve<6>(a, mid, n_, split_, x);
      case 7: return twisted_solve<7>(a, mid, n_, split_, x);
      case 8: return twisted_solve<8>(a, mid, n_, split_, x);
      default: break;
    }
  }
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

namespace {

/// The block versions of band_solve and twisted_solve (solve_rows_in_place):
/// the columns c0 … c0 + w − 1 of X (row length `cols`), each column through
/// exactly the operations of the one-column kernel, in its order.
struct BlockRows {
  double* X;
  int cols, c0, w;
  double* row(int i) const { return X + static_cast<std::ptrdiff_t>(i) * cols + c0; }
  /// x_r −= l x_j
  [[gnu::always_inline]] void sub(int r, double l, int j) const {
    double* __restrict xr = row(r);
    const double* __restrict xj = row(j);
    for (int c = 0; c < w; ++c) xr[c] -= l * xj[c];
  }
  [[gnu::always_inline]] void scale(int r, double l) const {
    double* __restrict xr = row(r);
    for (int c = 0; c < w; ++c) xr[c] *= l;
  }
};

/// band_solve on a block: `window` is band_solve's B > 0 (b ≤ 8 compiled in),
/// whose interior rows sum the backward substitution from the far end of the
/// band (k = b … 1) and whose last b rows, like every row of B = 0, from k = 1.
[[gnu::always_inline]] inline void band_solve_block(const double* a, int n, int b, bool window, const BlockRows& x) {
  const int ld = b + 1;
  for (int j = 0; j < n; ++j) {
    const double* l = a + static_cast<std::ptrdiff_t>(j) * ld;
    for (int k = 1; k < std::min(ld, n - j); ++k) x.sub(j + k, l[k], j);
  }
  const int interior = window ? std::max(0, n - b) : 0;
  for (int j = n - 1; j >= 0; --j) {
    const double* l = a + static_cast<std::ptrdiff_t>(j) * ld;
    x.scale(j, l[0]);
    if (j >= interior)
      for (int k = 1; k < std::min(ld, n - j); ++k) x.sub(j, l[k], j + k);
    else
      for (int k = b; k >= 1; --k) x.sub(j, l[k], j + k);
  }
}

/// twisted_solve on a block (b = B ≤ 8): the bottom chain's contributions to
/// the middle block are summed apart from zero and added at the end, as the
/// one-column kernel's second lane does.
[[gnu::always_inline]] inline void twisted_solve_block(const double* pairs, const double* mid, int n, int m, int b,
                                                       const BlockRows& x) {
  const int ld = b + 1, mb = n - 2 * m;
  auto top = [&](int j, int k) { return pairs[(static_cast<std::ptrdiff_t>(j) * ld + k) * 2]; };
  auto bottom = [&](int j, int k) { return pairs[(static_cast<std::ptrdiff_t>(j) * ld + k) * 2 + 1]; };
  double pending[9][kBlockChunk];  // the bottom's part of middle row mb − 1 − k, k < b ≤ 8
  for (int k = 0; k < b; ++k)
    for (int c = 0; c < x.w; ++c) pending[k][c] = 0.0;
  for (int j = 0; j < m; ++j) {
    for (int k = 1; k <= b; ++k) x.sub(j + k, top(j, k), j);
    const double* __restrict y = x.row(n - 1 - j);
    for (int k = 1; k <= b; ++k) {
      const int r = j + k;  // bottom row r = DOF n − 1 − r
      if (r < m) {
        x.sub(n - 1 - r, bottom(j, k), n - 1 - j);
      } else {
        const double l = bottom(j, k);
        double* __restrict p = pending[r - m];
        for (int c = 0; c < x.w; ++c) p[c] -= l * y[c];
      }
    }
  }
  for (int k = 0; k < b; ++k) {
    double* __restrict z = x.row(m + mb - 1 - k);
    const double* __restrict p = pending[k];
    for (int c = 0; c < x.w; ++c) z[c] += p[c];
  }
  for (int r = 1; r < mb; ++r)
    for (int c = 0; c < r; ++c) x.sub(m + r, mid[r * mb + c], m + c);
  for (int r = 0; r < mb; ++r) x.scale(m + r, mid[r * mb + r]);
  for (int r = mb - 2; r >= 0; --r)
    for (int c = r + 1; c < mb; ++c) x.sub(m + r, mid[c * mb + r], m + c);
  for (int j = m - 1; j >= 0; --j) {
    x.scale(j, top(j, 0));
    for (int k = b; k >= 1; --k) x.sub(j, top(j, k), j + k);
    x.scale(n - 1 - j, bottom(j, 0));
    for (int k = b; k >= 1; --k) x.sub(n - 1 - j, bottom(j, k), n - 1 - j - k);
  }
}

void solve_block_plain(const double* a, const double* mid, int n, int m, int b, const BlockRows& x) {
  if (m > 0)
    twisted_solve_block(a, mid, n, m, b, x);
  else
    band_solve_block(a, n, b, b >= 1 && b <= 8, x);
}

#if RAILDYN_HAVE_AVX2_KERNELS
RAILDYN_AVX2_KERNEL void solve_block_avx2(const double* a, const double* mid, int n, int m, int b, const BlockRows& x) {
  if (m > 0)
    twisted_solve_block(a, mid, n, m, b, x);
  else
    band_solve_block(a, n, b, b >= 1 && b <= 8, x);
}
#endif

}  // namespace

void BandedCholesky::solve_rows_in_place(double* X, int cols) const {
  if (wide_) {
    Eigen::VectorXd x(n_);
    for (int c = 0; c < cols; ++c) {
      for (int i = 0; i < n_; ++i) x[i] = X[static_cast<std::ptrdiff_t>(i) * cols + c];
      solve_column(x.data());
      for (int i = 0; i < n_; ++i) X[static_cast<std::ptrdiff_t>(i) * cols + c] = x[i];
    }
    return;
  }
  const int m = split_ > 0 && b_ >= 1 && b_ <= 8 ? split_ : 0;
  if (m == 0 && b_ > 8 && cols % 4 == 0) {
    // One-sided band_solve<0>, four columns at a time, each column of L up
    // to its last nonzero entry (found here: a few percent of a block solve).
    const int ld = b_ + 1;
    const double* a = band_.data();
    std::vector<int> reach(static_cast<std::size_t>(n_), 0);
    for (int j = 0; j < n_; ++j) {
      int r = std::min(b_, n_ - 1 - j);
      while (r > 0 && a[static_cast<std::ptrdiff_t>(j) * ld + r] == 0) --r;
      reach[static_cast<std::size_t>(j)] = r;
    }
#if RAILDYN_HAVE_AVX2_KERNELS
    if (cpu_has_avx2()) return band_solve_profile_avx2(a, reach.data(), n_, b_, X, cols);
#endif
    return band_solve_profile_plain(a, reach.data(), n_, b_, X, cols);
  }
  if (m > 0 && cols % 4 == 0) {  // four columns at a time, the band compiled in: the common case
    const double* a = band_.data();
    const double* mid = middle_.data();
    switch (b_) {
      case 1: return twisted_solve_quads_any<1>(a, mid, n_, m, X, cols);
      case 2: return twisted_solve_quads_any<2>(a, mid, n_, m, X, cols);
      case 3: return twisted_solve_quads_any<3>(a, mid, n_, m, X, cols);
      case 4: return twisted_solve_quads_any<4>(a, mid, n_, m, X, cols);
      case 5: return twisted_solve_quads_any<5>(a, mid, n_, m, X, cols);
      case 6: return twisted_solve_quads_any<6>(a, mid, n_, m, X, cols);
      case 7: return twisted_solve_quads_any<7>(a, mid, n_, m, X, cols);
      case 8: return twisted_solve_quads_any<8>(a, mid, n_, m, X, cols);
      default: break;
    }
  }
  for (int c0 = 0; c0 < cols; c0 += kBlockChunk) {
    const BlockRows x{X, cols, c0, std::min(kBlockChunk, cols - c0)};
#if RAILDYN_HAVE_AVX2_KERNELS
    if (cpu_has_avx2()) {
      solve_block_avx2(band_.data(), middle_.data(), n_, m, b_, x);
      continue;
    }
#endif
    solve_block_plain(band_.data(), middle_.data(), n_, m, b_, x);
  }
}

}  // namespace raildyn
