#include "raildyn/solver/complex_modes.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "raildyn/core/error.hpp"

namespace raildyn {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using cd = std::complex<double>;
using CSpMat = Eigen::SparseMatrix<cd>;
using VecC = Eigen::VectorXcd;
using MatC = Eigen::MatrixXcd;
constexpr double two_pi = 2 * std::numbers::pi;

double norm1(const SpMat& A) {
  double best = 0;
  for (int j = 0; j < A.outerSize(); ++j) {
    double s = 0;
    for (SpMat::InnerIterator it(A, j); it; ++it) s += std::abs(it.value());
    best = std::max(best, s);
  }
  return best;
}

void check_matrices(const SpMat& M, const SpMat& C, const SpMat& K) {
  const Eigen::Index n = K.rows();
  if (n < 1 || K.cols() != n || M.rows() != n || M.cols() != n || C.rows() != n || C.cols() != n)
    throw std::logic_error("complex modes: M, C and K must be square, non-empty and of the same size");
}

/// The three matrices as complex, with their 1-norms.
struct Pencil {
  CSpMat M, C, K;
  double nM = 0, nC = 0, nK = 0;
  Pencil(const SpMat& m, const SpMat& c, const SpMat& k)
      : M(m.cast<cd>()), C(c.cast<cd>()), K(k.cast<cd>()), nM(norm1(m)), nC(norm1(c)), nK(norm1(k)) {}
  int n() const { return static_cast<int>(K.rows()); }
  double backward_error(cd lambda, const VecC& phi) const {
    const VecC r = lambda * lambda * (M * phi) + lambda * (C * phi) + K * phi;
    const double l = std::abs(lambda);
    const double den = (l * l * nM + l * nC + nK) * phi.norm();
    return den > 0 ? r.norm() / den : HUGE_VAL;
  }
};

/// y = T(σ) x = (A − σB)⁻¹ B x on the scaled state [y₁; y₂/ρ] (docs/theory.md §9.1).
class ShiftInvert {
 public:
  ShiftInvert(const Pencil& p, cd sigma, double rho) : p_(p), sigma_(sigma), rho_(rho), n_(p.n()) {
    const CSpMat Q = (sigma * sigma) * p.M + sigma * p.C + p.K;
    lu_.analyzePattern(Q);
    lu_.factorize(Q);
    if (lu_.info() != Eigen::Success)
      throw NumericalError(fmt::format("complex modes: Q(sigma) is singular at the shift {:.6g}{:+.6g}i 1/s",
                                       sigma.real(), sigma.imag()));
  }
  void apply(const VecC& x, VecC& y) {
    const auto x1 = x.head(n_);
    const VecC x2 = rho_ * x.tail(n_);
    const VecC rhs = p_.M * x2 + p_.C * x1 + sigma_ * (p_.M * x1);
    const VecC y1 = -lu_.solve(rhs);
    y.resize(2 * n_);
    y.head(n_) = y1;
    y.tail(n_) = (sigma_ * y1 + x1) / rho_;
    ++applications;
  }
  int applications = 0;

 private:
  const Pencil& p_;
  cd sigma_;
  double rho_;
  int n_;
  Eigen::SparseLU<CSpMat, Eigen::COLAMDOrdering<int>> lu_;
};

/// Swaps the diagonal entries k, k+1 of the upper-triangular S (S ← GᴴSG, U ← UG).
void swap_schur(MatC& S, MatC& U, Eigen::Index k) {
  const cd a = S(k, k), b = S(k, k + 1), c = S(k + 1, k + 1);
  const cd d = c - a;
  const double nrm = std::hypot(std::abs(b), std::abs(d));
  if (nrm == 0) return;  // equal eigenvalues, nothing to swap
  const cd g11 = b / nrm, g21 = d / nrm;
  Eigen::Matrix2cd G;
  G << g11, -std::conj(g21), g21, std::conj(g11);
  S.middleRows(k, 2) = G.adjoint() * S.middleRows(k, 2);
  S.middleCols(k, 2) = S.middleCols(k, 2) * G;
  U.middleCols(k, 2) = U.middleCols(k, 2) * G;
  S(k + 1, k) = 0;
}

/// Eigenvector of the upper-triangular S for its diagonal entry i (unit norm, zeros below i).
VecC triangular_eigenvector(const MatC& S, Eigen::Index i) {
  VecC x = VecC::Zero(S.rows());
  x(i) = 1;
  const cd t = S(i, i);
  const double tiny = 1e-14 * std::max(std::abs(t), 1e-300);
  for (Eigen::Index j = i - 1; j >= 0; --j) {
    cd s = 0;
    for (Eigen::Index l = j + 1; l <= i; ++l) s += S(j, l) * x(l);
    cd den = S(j, j) - t;
    if (std::abs(den) < tiny) den = tiny;
    x(j) = -s / den;
  }
  return x / x.norm();
}

/// Converged Ritz pairs of one shift: the `count` eigenvalues nearest σ.
struct ShiftResult {
  std::vector<cd> lambda;
  std::vector<VecC> y;  // scaled state vectors
  double radius = 0;    // |λ − σ| of the farthest one (all nearer eigenvalues are in the list)
};

/// Krylov–Schur with the nev largest |θ| wanted, Krylov dimension m.
ShiftResult krylov_schur(ShiftInvert& op, cd sigma, int N, int nev, int m, double tol, int max_restarts,
                         unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  MatC V(N, m + 1);
  MatC H = MatC::Zero(m + 1, m);
  auto random_vector = [&]() {
    VecC r(N);
    for (int i = 0; i < N; ++i) r(i) = cd(g(rng), g(rng));
    return r;
  };
  VecC w;
  {
    const VecC r = random_vector();
    op.apply(r, w);  // in the range of T: no component along the infinite eigenvalues (singular M)
    V.col(0) = w / w.norm();
  }
  int k = 0;
  const int keep = std::min(m - 1, nev + (m - nev) / 2);
  for (int restart = 0;; ++restart) {
    for (int j = k; j < m; ++j) {
      op.apply(V.col(j), w);
      const double wn = w.norm();
      VecC h = V.leftCols(j + 1).adjoint() * w;
      w.noalias() -= V.leftCols(j + 1) * h;
      const VecC h2 = V.leftCols(j + 1).adjoint() * w;  // second pass (full re-orthogonalisation)
      w.noalias() -= V.leftCols(j + 1) * h2;
      h += h2;
      H.col(j).head(j + 1) = h;
      double beta = w.norm();
      if (beta <= 1e-13 * wn) {
        // Invariant subspace: continue with a fresh direction, no coupling.
        VecC r = random_vector();
        for (int pass = 0; pass < 2; ++pass) r -= V.leftCols(j + 1) * (V.leftCols(j + 1).adjoint() * r);
        w = r;
        beta = 0;
        V.col(j + 1) = w / w.norm();
      } else {
        V.col(j + 1) = w / beta;
      }
      H(j + 1, j) = beta;
    }
    Eigen::ComplexSchur<MatC> schur(H.topLeftCorner(m, m), true);
    if (schur.info() != Eigen::Success) throw NumericalError("complex modes: Schur decomposition failed");
    MatC S = schur.matrixT(), U = schur.matrixU();
    // Largest |θ| first (selection sort by adjacent swaps).
    for (int t = 0; t + 1 < m; ++t) {
      int best = t;
      for (int j = t + 1; j < m; ++j)
        if (std::abs(S(j, j)) > std::abs(S(best, best))) best = j;
      for (int j = best - 1; j >= t; --j) swap_schur(S, U, j);
    }
    const Eigen::RowVectorXcd b = H.row(m) * U;
    // Converged prefix (positions sorted by |θ|, so a prefix = the nearest eigenvalues).
    int conv = 0;
    std::vector<VecC> s;
    while (conv < m) {
      VecC x = triangular_eigenvector(S, conv);
      const double res = std::abs((b.head(conv + 1) * x.head(conv + 1)).value());  // ‖T y − θ y‖, ‖y‖ = 1
      // θ ≈ 0 (an infinite eigenvalue, singular M) is judged against the largest |θ|.
      const double t = std::abs(S(conv, conv)), t0 = std::abs(S(0, 0));
      if (!(res <= tol * (t <= 1e-8 * t0 ? t0 : t))) break;
      s.push_back(std::move(x));
      ++conv;
    }
    if (conv >= nev || restart >= max_restarts) {
      ShiftResult out;
      for (int i = 0; i < conv; ++i) {
        const cd theta = S(i, i);
        if (std::abs(theta) <= 1e-8 * std::abs(S(0, 0))) {
          // Only infinite eigenvalues are left: every finite one has been found.
          out.radius = HUGE_VAL;
          break;
        }
        out.lambda.push_back(sigma + 1.0 / theta);
        out.y.push_back(V.leftCols(m) * (U * s[static_cast<std::size_t>(i)]));
        out.radius = std::max(out.radius, std::abs(1.0 / theta));
      }
      return out;
    }
    // Truncate to the `keep` leading Schur vectors: T V_k = V_k S_k + v_{m+1} b_k.
    const MatC Vk = V.leftCols(m) * U.leftCols(keep);
    V.leftCols(keep) = Vk;
    V.col(keep) = V.col(m);
    H.setZero();
    H.topLeftCorner(keep, keep) = S.topLeftCorner(keep, keep);
    H.row(keep).head(keep) = b.head(keep);
    k = keep;
  }
}

/// Root of m λ² + c λ + k = 0 nearest to `near`.
cd quadratic_root(cd m, cd c, cd k, cd near) {
  if (std::abs(m) * std::abs(near) <= 1e-13 * std::abs(c)) return -k / c;
  const cd disc = std::sqrt(c * c - 4.0 * m * k);
  const cd r1 = (-c + disc) / (2.0 * m), r2 = (-c - disc) / (2.0 * m);
  return std::abs(r1 - near) <= std::abs(r2 - near) ? r1 : r2;
}

/// The first entry (lowest DOF index) with at least half the largest magnitude
/// (robust against the equal-magnitude entries of symmetric track modes).
cd leading_entry(const VecC& phi) {
  const double top = phi.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < phi.size(); ++j)
    if (std::abs(phi(j)) >= 0.5 * top) return phi(j);
  return 0;
}

/// Normalise φᵀ(2λM + C)φ = 1 and fix the sign; false if that is impossible.
bool normalise(const Pencil& p, cd lambda, VecC& phi) {
  const cd a2 = (phi.transpose() * (2.0 * lambda * (p.M * phi) + p.C * phi)).value();  // φᵀ(2λM + C)φ
  const double scale = phi.squaredNorm() * (2 * std::abs(lambda) * p.nM + p.nC);
  if (!(std::abs(a2) > 1e-12 * scale)) return false;
  phi /= std::sqrt(a2);
  const cd lead = leading_entry(phi);
  if (lead.real() < 0 || (lead.real() == 0 && lead.imag() < 0)) phi = -phi;
  return true;
}

/// One candidate eigenpair.
struct Found {
  cd lambda;
  VecC phi;
  double eta = 0;
};

/// Eigenpair (λ, φ) from a converged scaled state y = [φ; λφ/ρ]: best of the
/// two blocks, Rayleigh refinement, real modes made exactly real.
Found extract(const Pencil& p, cd lambda, const VecC& y, double rho, double real_threshold) {
  const int n = p.n();
  Found f;
  VecC a = y.head(n), b = y.tail(n) * (rho / lambda);
  const double ea = p.backward_error(lambda, a), eb = p.backward_error(lambda, b);
  f.phi = ea <= eb ? a : b;
  f.lambda = lambda;
  f.eta = std::min(ea, eb);
  const bool real = std::abs(lambda.imag()) <= real_threshold * std::abs(lambda);
  if (real) {
    Eigen::Index j = 0;
    f.phi.cwiseAbs().maxCoeff(&j);
    VecC r = (f.phi * (std::conj(f.phi(j)) / std::abs(f.phi(j)))).real().cast<cd>();
    const Eigen::VectorXd rr = r.real();
    const double m = rr.dot(p.M.real() * rr), c = rr.dot(p.C.real() * rr), k = rr.dot(p.K.real() * rr);
    double l = lambda.real();
    if (std::abs(m) * std::abs(l) <= 1e-13 * std::abs(c)) {
      l = -k / c;
    } else {
      const double disc = c * c - 4 * m * k;
      if (disc >= 0) {
        const double r1 = (-c + std::sqrt(disc)) / (2 * m), r2 = (-c - std::sqrt(disc)) / (2 * m);
        l = std::abs(r1 - l) <= std::abs(r2 - l) ? r1 : r2;
      }
    }
    const double er = p.backward_error(cd(l, 0), r);
    if (er <= std::max(f.eta, 1e-300) * 10 || er <= 1e-13) {
      f.lambda = cd(l, 0);
      f.phi = r;
      f.eta = er;
    }
    return f;
  }
  const cd m = (f.phi.transpose() * (p.M * f.phi))(0), c = (f.phi.transpose() * (p.C * f.phi))(0),
           k = (f.phi.transpose() * (p.K * f.phi))(0);
  const cd l = quadratic_root(m, c, k, f.lambda);
  const double er = p.backward_error(l, f.phi);
  if (er < f.eta) {
    f.lambda = l;
    f.eta = er;
  }
  return f;
}

constexpr double real_threshold = 1e-9;  // |Im λ| ≤ this · |λ|: an over-damped real mode

/// Adds a shift's batch to `all`: where eigenvalues of the batch and of `all`
/// coincide (relative 1e-8), the group with more members wins (nearly
/// degenerate pairs are then taken from a single shift).
void merge(std::vector<Found>& all, std::vector<Found>& batch) {
  const auto close = [](cd a, cd b) { return std::abs(a - b) <= 1e-8 * std::max(std::abs(a), std::abs(b)); };
  std::vector<bool> done(batch.size(), false);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (done[i]) continue;
    std::vector<std::size_t> B, E;
    for (std::size_t j = i; j < batch.size(); ++j)
      if (!done[j] && close(batch[j].lambda, batch[i].lambda)) B.push_back(j);
    for (std::size_t j = 0; j < all.size(); ++j)
      if (close(all[j].lambda, batch[i].lambda)) E.push_back(j);
    for (std::size_t j : B) done[j] = true;
    if (!E.empty() && B.size() <= E.size()) continue;
    for (auto it = E.rbegin(); it != E.rend(); ++it) all.erase(all.begin() + static_cast<std::ptrdiff_t>(*it));
    for (std::size_t j : B) all.push_back(std::move(batch[j]));
  }
}

}  // namespace

double ComplexMode::natural_frequency() const { return std::abs(lambda) / two_pi; }
double ComplexMode::damped_frequency() const { return lambda.imag() / two_pi; }
double ComplexMode::damping_ratio() const { return -lambda.real() / std::abs(lambda); }

double quadratic_backward_error(const SpMat& M, const SpMat& C, const SpMat& K, cd lambda, const VecC& phi) {
  check_matrices(M, C, K);
  return Pencil(M, C, K).backward_error(lambda, phi);
}

ComplexModes complex_modes(const SpMat& M, const SpMat& C, const SpMat& K, const ComplexModeOptions& o) {
  check_matrices(M, C, K);
  if (!(o.f_min >= 0) || !std::isfinite(o.f_min)) throw InputError("complex modes: f_min must be >= 0 and finite");
  if (!(o.f_max > o.f_min) || !std::isfinite(o.f_max))
    throw InputError("complex modes: f_max must be finite and > f_min");
  const double D = std::isnan(o.decay_max) ? 2000.0 : o.decay_max;
  const double R = std::isnan(o.real_max) ? D : o.real_max;
  if (!(D > 0) || !std::isfinite(D)) throw InputError("complex modes: decay_max must be > 0 and finite");
  if (!(R >= 0) || !std::isfinite(R)) throw InputError("complex modes: real_max must be >= 0 and finite");
  if (o.nev < 4) throw InputError("complex modes: nev must be >= 4");
  if (!(o.tolerance > 0) || !(o.max_backward_error > 0) || o.max_restarts < 1)
    throw InputError("complex modes: tolerance, max_backward_error and max_restarts must be > 0");

  const Pencil p(M, C, K);
  const int n = p.n(), N = 2 * n;
  const double wa = two_pi * o.f_min, wb = two_pi * o.f_max, alpha = D / 2;
  ComplexModes out;
  out.decay_max = D;
  out.real_max = R;
  std::vector<Found> all;
  struct Disc {
    cd sigma;
    double r;
  };
  std::vector<Disc> discs;
  std::vector<cd> seen;  // every converged eigenvalue (for deeper_pairs_seen)

  int last_count = 0;  // eigenvalues converged at the last shift
  // Runs one shift with (at least) `nev` wanted; returns the covered radius.
  auto run_shift = [&](cd sigma, int nev) {
    if (N <= 8 || nev >= N / 2) {
      // Tiny system or a request for most of the spectrum: take the dense solution.
      throw NumericalError(
          fmt::format("complex modes: {} eigenvalues wanted near {:.6g}{:+.6g}i 1/s for a state "
                      "of size {}: use dense_complex_modes for so small a system",
                      nev, sigma.real(), sigma.imag(), N));
    }
    const int m = std::min(N - 1, std::max(2 * nev + 20, nev + 40));
    const double rho = std::max(std::abs(sigma), 1.0);
    ShiftInvert op(p, sigma, rho);
    ShiftResult r = krylov_schur(op, sigma, N, nev, m, o.tolerance, o.max_restarts,
                                 static_cast<unsigned>(1234567 + 7919 * out.shifts));
    ++out.shifts;
    out.operator_applications += op.applications;
    std::vector<Found> batch;
    for (std::size_t i = 0; i < r.lambda.size(); ++i) {
      seen.push_back(r.lambda[i]);
      if (r.lambda[i].imag() < -real_threshold * std::abs(r.lambda[i])) continue;  // conjugate of a nearer one
      batch.push_back(extract(p, r.lambda[i], r.y[i], rho, real_threshold));
    }
    merge(all, batch);
    discs.push_back({sigma, r.radius});
    last_count = static_cast<int>(r.lambda.size());
    return r.radius;
  };
  const int nev_cap = std::max(o.nev, N / 2 - 1);
  // More eigenvalues per shift when the disc was too small: radius r reached,
  // radius `need` wanted; the count grows like the disc's area.
  auto grow = [&](int nev, cd sigma, double r, double need) {
    if (nev >= nev_cap)
      throw NumericalError(
          fmt::format("complex modes: no coverage around {:.6g}{:+.6g}i 1/s even with {} "
                      "eigenvalues per shift (decay_max {} 1/s too deep?)",
                      sigma.real(), sigma.imag(), nev, D));
    const double area = r > 0 ? std::min(need * need / (r * r), 16.0) : 4.0;
    return std::min({std::max(2 * nev, static_cast<int>(std::ceil(1.2 * last_count * area))), 3 * nev, nev_cap});
  };

  // 1. Pairs: shifts on the line Re σ = −decay_max/2, marching up in Im σ.
  {
    double covered = wa, w = wa;
    int nev = o.nev, gaps = 0;
    while (covered < wb) {
      const cd sigma(-alpha, w);
      const double r = run_shift(sigma, nev);
      const double h = r > alpha ? std::sqrt(r * r - alpha * alpha) : 0.0;
      if (h > 0 && w - h <= covered) {
        covered = w + h;
        w = std::min(covered + 0.8 * h, wb);
        gaps = 0;
        nev = std::max(o.nev, (nev + o.nev) / 2);
      } else if (h <= 0) {
        nev = grow(nev, sigma, r, 1.3 * alpha);
      } else {
        w = covered + 0.5 * h;  // gap below the disc: move closer
        if (++gaps >= 3) nev = grow(nev, sigma, r, 1.5 * r);
      }
    }
  }
  // 2. Over-damped real modes: |λ| ∈ [2π f_min, real_max] on the negative real axis.
  if (R > wa) {
    double covered = wa;  // [wa, covered] of |λ| is known
    // what the discs so far cover of the real axis (in |λ|)
    bool extended = true;
    while (extended) {
      extended = false;
      for (const Disc& d : discs) {
        if (d.r <= std::abs(d.sigma.imag())) continue;
        const double s = std::sqrt(d.r * d.r - d.sigma.imag() * d.sigma.imag());
        const double lo = -d.sigma.real() - s, hi = -d.sigma.real() + s;
        if (lo <= covered && hi > covered) {
          covered = hi;
          extended = true;
        }
      }
    }
    double step = std::max(alpha, 0.05 * R);
    int nev = o.nev, gaps = 0;
    while (covered < R) {
      const double c = std::min(covered + 0.8 * step, R);
      const cd sigma(-c, 0);
      const double r = run_shift(sigma, nev);
      if (r > 0 && c - r <= covered) {
        covered = c + r;
        step = r;
        gaps = 0;
      } else if (r <= 0) {
        nev = grow(nev, sigma, r, step);
      } else {
        step = 0.5 * r;
        if (++gaps >= 3) nev = grow(nev, sigma, r, 1.5 * r);
      }
    }
  }

  // 3. Keep exactly the region; normalise; check.
  for (Found& f : all) {
    const cd l = f.lambda;
    ComplexMode mode;
    if (l.imag() == 0) {
      if (!(-l.real() >= wa && -l.real() <= R)) continue;
    } else {
      if (!(l.imag() >= wa && l.imag() <= wb && -l.real() <= D)) continue;
    }
    if (!(f.eta <= o.max_backward_error))
      throw NumericalError(
          fmt::format("complex modes: the eigenpair at lambda = {:.8g}{:+.8g}i 1/s has the "
                      "backward error {:.3g} (limit {:.3g})",
                      l.real(), l.imag(), f.eta, o.max_backward_error));
    mode.lambda = l;
    mode.shape = f.phi;
    if (!normalise(p, l, mode.shape))
      throw NumericalError(
          fmt::format("complex modes: phi^T (2 lambda M + C) phi = 0 at lambda = {:.8g}{:+.8g}i "
                      "1/s (defective eigenvalue)",
                      l.real(), l.imag()));
    mode.backward_error = f.eta;
    out.max_backward_error = std::max(out.max_backward_error, f.eta);
    (l.imag() == 0 ? out.real : out.pairs).push_back(std::move(mode));
  }
  for (cd l : seen)
    if (l.imag() >= wa && l.imag() <= wb && -l.real() > D && std::abs(l.imag()) > real_threshold * std::abs(l))
      ++out.deeper_pairs_seen;
  std::sort(out.pairs.begin(), out.pairs.end(),
            [](const ComplexMode& a, const ComplexMode& b) { return a.lambda.imag() < b.lambda.imag(); });
  std::sort(out.real.begin(), out.real.end(),
            [](const ComplexMode& a, const ComplexMode& b) { return a.lambda.real() > b.lambda.real(); });
  return out;
}

ComplexModes complex_modes(const Track& track, const ComplexModeOptions& options) {
  return complex_modes(track.mass(), track.damping(), track.stiffness(), options);
}

ComplexModes dense_complex_modes(const SpMat& Ms, const SpMat& Cs, const SpMat& Ks) {
  check_matrices(Ms, Cs, Ks);
  const Pencil p(Ms, Cs, Ks);
  const int n = p.n();
  const Eigen::MatrixXd M(Ms), C(Cs), K(Ks);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
  const double rho = p.nM > 0 ? std::sqrt(p.nK / p.nM) : (p.nC > 0 ? p.nK / p.nC : 1.0);
  Eigen::MatrixXd T(2 * n, 2 * n);
  T.topLeftCorner(n, n) = -lu.solve(C);
  T.topRightCorner(n, n) = -rho * lu.solve(M);
  T.bottomLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) / rho;
  T.bottomRightCorner(n, n).setZero();
  if (!T.allFinite()) throw NumericalError("complex modes: K is singular");
  const Eigen::EigenSolver<Eigen::MatrixXd> es(T, true);
  if (es.info() != Eigen::Success) throw NumericalError("complex modes: dense eigensolver failed");
  const VecC mu = es.eigenvalues();
  const double mu_max = mu.cwiseAbs().maxCoeff();
  ComplexModes out;
  out.decay_max = out.real_max = HUGE_VAL;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    if (std::abs(mu(i)) <= 1e-9 * mu_max) continue;  // infinite eigenvalue (singular M)
    cd l = 1.0 / mu(i);
    if (l.imag() < 0) continue;
    ComplexMode mode;
    mode.shape = es.eigenvectors().col(i).head(n);
    if (std::abs(l.imag()) <= real_threshold * std::abs(l)) {
      l = cd(l.real(), 0);
      Eigen::Index j = 0;
      mode.shape.cwiseAbs().maxCoeff(&j);
      mode.shape = (mode.shape * (std::conj(mode.shape(j)) / std::abs(mode.shape(j)))).real().cast<cd>();
    }
    mode.lambda = l;
    mode.backward_error = p.backward_error(l, mode.shape);
    if (!normalise(p, l, mode.shape)) throw NumericalError("complex modes: defective eigenvalue in the dense solution");
    out.max_backward_error = std::max(out.max_backward_error, mode.backward_error);
    (l.imag() == 0 ? out.real : out.pairs).push_back(std::move(mode));
  }
  std::sort(out.pairs.begin(), out.pairs.end(),
            [](const ComplexMode& a, const ComplexMode& b) { return a.lambda.imag() < b.lambda.imag(); });
  std::sort(out.real.begin(), out.real.end(),
            [](const ComplexMode& a, const ComplexMode& b) { return a.lambda.real() > b.lambda.real(); });
  return out;
}

Eigen::MatrixXcd modal_receptance(const ComplexModes& modes, double omega, const std::vector<int>& dofs) {
  const Eigen::Index k = static_cast<Eigen::Index>(dofs.size());
  MatC H = MatC::Zero(k, k);
  const cd s(0, omega);
  VecC v(k);
  for (const ComplexMode& m : modes.pairs) {
    for (Eigen::Index a = 0; a < k; ++a) v(a) = m.shape(dofs[static_cast<std::size_t>(a)]);
    H += (v * v.transpose()) / (s - m.lambda) + (v.conjugate() * v.adjoint()) / (s - std::conj(m.lambda));
  }
  for (const ComplexMode& m : modes.real) {
    for (Eigen::Index a = 0; a < k; ++a) v(a) = m.shape(dofs[static_cast<std::size_t>(a)]);
    H += (v * v.transpose()) / (s - m.lambda);
  }
  return H;
}

}  // namespace raildyn
