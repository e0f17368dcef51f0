#include "raildyn/solver/modes.hpp"

#include <fmt/format.h>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "raildyn/core/error.hpp"

namespace raildyn {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr double two_pi = 2 * std::numbers::pi;

/// y = (K − σM)⁻¹ x by a sparse LDLᵀ (the OpType of Spectra's shift-invert
/// mode); also reports the inertia of K − σM.
class LdltShiftInvert {
 public:
  using Scalar = double;
  LdltShiftInvert(const SpMat& K, const SpMat& M) : K_(K), M_(M) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    const SpMat A = K_ - sigma * M_;
    if (first_) {
      ldlt_.analyzePattern(A);
      first_ = false;
    }
    ldlt_.factorize(A);
    const Eigen::VectorXd d = ldlt_.info() == Eigen::Success ? ldlt_.vectorD() : Eigen::VectorXd();
    const double scale = A.coeffs().cwiseAbs().maxCoeff();
    if (d.size() != A.rows() || !d.allFinite() || d.cwiseAbs().minCoeff() <= 1e-14 * scale)
      throw NumericalError(fmt::format("modes: K - sigma M is singular at the shift {:.6g} Hz",
                                       std::sqrt(std::max(sigma, 0.0)) / two_pi));
    negative_ = static_cast<int>((d.array() < 0).count());
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = ldlt_.solve(x);
  }
  int negative_pivots() const { return negative_; }

 private:
  const SpMat& K_;
  const SpMat& M_;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  bool first_ = true;
  int negative_ = 0;
};

double omega2(double f) { return (two_pi * f) * (two_pi * f); }

/// M-normalise each column, largest-magnitude entry positive.
void normalise(const SpMat& M, Eigen::MatrixXd& shapes) {
  for (Eigen::Index j = 0; j < shapes.cols(); ++j) {
    auto v = shapes.col(j);
    v /= std::sqrt(v.dot(M * v));
    Eigen::Index k = 0;
    v.cwiseAbs().maxCoeff(&k);
    if (v(k) < 0) v = -v;
  }
}

void check_pencil(const SpMat& M, const SpMat& K) {
  if (M.rows() != M.cols() || K.rows() != K.cols() || M.rows() != K.rows() || M.rows() < 1)
    throw std::logic_error("modes: M and K must be square, non-empty and of the same size");
}

/// The pencil with its massless DOFs (zero row and column of M, e.g. the
/// internal nodes of a three-parameter pad or a four-parameter ballast)
/// condensed statically (docs/theory.md §9): K_c = K_rr − K_rz K_zz⁻¹ K_zr,
/// M_c = M_rr. The eigenvalues of (K_c, M_c) are exactly the finite ones of
/// (K, M); the massless part of a mode is φ_z = −K_zz⁻¹ K_zr φ_r (the z rows of
/// K φ = ω² M φ), and φᵀ M φ = φ_rᵀ M_c φ_r. Sylvester: K − σM is congruent to
/// diag(K_zz, K_c − σ M_c) with K_zz positive definite, so both have the same
/// number of negative eigenvalues, the finite modes below σ.
struct Condensed {
  bool any = false;           // false: no massless DOF, M and K are used as they are
  SpMat M, K;                 // reduced pencil
  std::vector<int> kept;      // full index of reduced DOF r
  std::vector<int> massless;  // full index of condensed DOF z
  SpMat X;                    // K_zz⁻¹ K_zr (massless × kept)
};

Condensed condense(const SpMat& M, const SpMat& K) {
  const int n = static_cast<int>(M.rows());
  std::vector<char> zero_row(static_cast<std::size_t>(n), 1);
  std::vector<double> diagonal(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < M.outerSize(); ++j)
    for (SpMat::InnerIterator it(M, j); it; ++it) {
      if (it.value() != 0) zero_row[static_cast<std::size_t>(it.row())] = 0;
      if (it.row() == j) diagonal[static_cast<std::size_t>(j)] = it.value();
    }
  Condensed c;
  std::vector<int> slot(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (!zero_row[static_cast<std::size_t>(i)] && !(diagonal[static_cast<std::size_t>(i)] > 0))
      throw InputError(
          fmt::format("modes: M is not positive semi-definite (M({0}, {0}) = {1} with a "
                      "non-zero row)",
                      i, diagonal[static_cast<std::size_t>(i)]));
    auto& list = zero_row[static_cast<std::size_t>(i)] ? c.massless : c.kept;
    slot[static_cast<std::size_t>(i)] = static_cast<int>(list.size());
    list.push_back(i);
  }
  if (c.massless.empty()) return c;
  if (c.kept.empty()) throw InputError("modes: M is zero (no DOF has mass)");
  c.any = true;
  const int nr = static_cast<int>(c.kept.size()), nz = static_cast<int>(c.massless.size());
  std::vector<Eigen::Triplet<double>> rr, rz, zz, mr;
  for (int j = 0; j < K.outerSize(); ++j)
    for (SpMat::InnerIterator it(K, j); it; ++it) {
      const auto i = static_cast<std::size_t>(it.row()), k = static_cast<std::size_t>(j);
      const bool zi = zero_row[i], zk = zero_row[k];
      if (!zi && !zk) rr.emplace_back(slot[i], slot[k], it.value());
      if (zi && !zk) rz.emplace_back(slot[i], slot[k], it.value());  // K_zr
      if (zi && zk) zz.emplace_back(slot[i], slot[k], it.value());
    }
  for (int j = 0; j < M.outerSize(); ++j)
    for (SpMat::InnerIterator it(M, j); it; ++it)
      if (!zero_row[static_cast<std::size_t>(it.row())] && !zero_row[static_cast<std::size_t>(j)])
        mr.emplace_back(slot[static_cast<std::size_t>(it.row())], slot[static_cast<std::size_t>(j)], it.value());
  SpMat Krr(nr, nr), Kzr(nz, nr), Kzz(nz, nz);
  Krr.setFromTriplets(rr.begin(), rr.end());
  Kzr.setFromTriplets(rz.begin(), rz.end());
  Kzz.setFromTriplets(zz.begin(), zz.end());
  c.M.resize(nr, nr);
  c.M.setFromTriplets(mr.begin(), mr.end());
  Eigen::SimplicialLDLT<SpMat> kzz(Kzz);
  if (kzz.info() != Eigen::Success || !(kzz.vectorD().minCoeff() > 0))
    throw NumericalError(
        "modes: the stiffness of the massless DOFs is not positive definite (a massless node "
        "without a spring?)");
  c.X = kzz.solve(Kzr);
  c.X.prune(0.0);
  c.K = Krr - SpMat(Kzr.transpose()) * c.X;
  c.K = 0.5 * (c.K + SpMat(c.K.transpose()));  // symmetric to round-off
  return c;
}

/// Full mode shapes from reduced ones (massless part φ_z = −X φ_r).
Eigen::MatrixXd expand(const Condensed& c, const Eigen::MatrixXd& reduced) {
  const auto n = static_cast<Eigen::Index>(c.kept.size() + c.massless.size());
  Eigen::MatrixXd full(n, reduced.cols());
  const Eigen::MatrixXd z = -(c.X * reduced);
  for (std::size_t r = 0; r < c.kept.size(); ++r) full.row(c.kept[r]) = reduced.row(static_cast<Eigen::Index>(r));
  for (std::size_t k = 0; k < c.massless.size(); ++k) full.row(c.massless[k]) = z.row(static_cast<Eigen::Index>(k));
  return full;
}

Modes pencil_modes(const SpMat& M, const SpMat& K, const ModeOptions& o);

}  // namespace

Eigen::VectorXd Modes::frequencies() const { return omega / two_pi; }

int modes_below(const SpMat& M, const SpMat& K, double f) {
  check_pencil(M, K);
  if (f <= 0) return 0;
  const Condensed c = condense(M, K);
  LdltShiftInvert op(c.any ? c.K : K, c.any ? c.M : M);
  op.set_shift(omega2(f));
  return op.negative_pivots();
}

Modes sparse_modes(const SpMat& M, const SpMat& K, const ModeOptions& o) {
  check_pencil(M, K);
  const Condensed c = condense(M, K);
  if (!c.any) return pencil_modes(M, K, o);
  Modes m = pencil_modes(c.M, c.K, o);
  m.shapes = expand(c, m.shapes);
  normalise(M, m.shapes);  // the M-norm is unchanged; the sign rule now sees the massless entries too
  return m;
}

namespace {

/// sparse_modes for a pencil with M positive definite.
Modes pencil_modes(const SpMat& M, const SpMat& K, const ModeOptions& o) {
  if (!(o.f_min >= 0) || !std::isfinite(o.f_min)) throw InputError("modes: f_min must be >= 0 and finite");
  if (!(o.f_max > o.f_min)) throw InputError("modes: f_max must be > f_min");
  if (o.count < 0) throw InputError("modes: count must be >= 0");
  if (!std::isfinite(o.f_max) && o.count == 0) throw InputError("modes: give a finite f_max or a count");
  if (o.block < 1) throw InputError("modes: block must be >= 1");
  const int n = static_cast<int>(M.rows());

  LdltShiftInvert op(K, M);
  Spectra::SparseSymMatProd<double> bop(M);
  const double lam_min = omega2(o.f_min), lam_max = std::isfinite(o.f_max) ? omega2(o.f_max) : HUGE_VAL;
  // Modes below f_min and below f_max (inertia): how many the range holds.
  int below_min = 0;
  if (lam_min > 0) {
    op.set_shift(lam_min);
    below_min = op.negative_pivots();
  }
  int wanted = n - below_min;
  if (std::isfinite(lam_max)) {
    op.set_shift(lam_max);
    wanted = op.negative_pivots() - below_min;
  }
  if (o.count > 0) wanted = std::min(wanted, o.count);

  std::vector<double> lam;
  std::vector<Eigen::VectorXd> vec;
  Modes out;
  out.shifts = (lam_min > 0) + std::isfinite(lam_max);
  double sigma = lam_min, last = -1;  // accepted: lam >= lam_min (first) / > last
  int block = o.block;
  while (static_cast<int>(lam.size()) < wanted) {
    const int remaining = wanted - static_cast<int>(lam.size());
    int nev = std::min({block, n - 1, remaining + std::min(block, 8)});
    nev = std::max(nev, 1);
    const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    if (nev >= n || ncv <= nev) {
      // Tiny system: Spectra cannot run; take the dense solution.
      Modes d = dense_modes(M, K);
      lam.clear();
      vec.clear();
      for (Eigen::Index j = 0; j < d.omega.size(); ++j) {
        const double l = d.omega(j) * d.omega(j);
        if (l >= lam_min && l <= lam_max && static_cast<int>(lam.size()) < wanted) {
          lam.push_back(l);
          vec.push_back(d.shapes.col(j));
        }
      }
      break;
    }
    Spectra::SymGEigsShiftSolver<LdltShiftInvert, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert>
        solver(op, bop, nev, ncv, sigma);
    ++out.shifts;
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (solver.info() != Spectra::CompInfo::Successful)
      throw NumericalError(fmt::format("modes: Spectra did not converge at the shift {:.6g} Hz",
                                       std::sqrt(std::max(sigma, 0.0)) / two_pi));
    const Eigen::VectorXd values = solver.eigenvalues();  // ascending (SmallestAlge)
    const Eigen::MatrixXd vectors = solver.eigenvectors();
    bool progress = false;
    double top = last;
    for (Eigen::Index j = 0; j < values.size(); ++j) {
      const double l = values(j);
      const bool fresh = last < 0 ? l >= lam_min : l > last * (1 - 1e-6);
      if (!fresh || l > lam_max || static_cast<int>(lam.size()) >= wanted) continue;
      // A mode near the previous shift's highest may be found again (its
      // eigenvalue then differs in the last digits): skip it if it is not
      // M-orthogonal to an accepted mode of about the same frequency.
      const Eigen::VectorXd Mv = M * vectors.col(j);
      bool repeat = false;
      for (std::size_t k = 0; k < lam.size() && !repeat; ++k)
        repeat = std::abs(lam[k] - l) <= 1e-5 * l && std::abs(vec[k].dot(Mv)) > 0.5;
      if (repeat) continue;
      lam.push_back(l);
      vec.push_back(vectors.col(j));
      top = std::max(top, l);
      progress = true;
    }
    if (!progress) {
      // The nev eigenvalues nearest σ were all known already. If none lies
      // above σ, there is no eigenvalue in (σ, σ + r), r = the largest
      // distance found (they are the nearest ones): move the shift past that
      // gap instead of widening the block (a dense, already found cluster just
      // below σ would otherwise fill every block).
      double reach = 0;
      bool above = false;
      for (Eigen::Index j = 0; j < values.size(); ++j) {
        reach = std::max(reach, std::abs(values(j) - sigma));
        above = above || values(j) > sigma;
      }
      if (!above && reach > 0 && values.size() == nev) {
        last = std::max(last, sigma + 0.999 * reach);
        sigma = last * (1 + 1e-6) + 1e-12;
        continue;
      }
      if (block >= n - 1) throw NumericalError("modes: shift-invert iteration made no progress");
      block = std::min(2 * block, n - 1);
      continue;
    }
    last = top;
    sigma = last * (1 + 1e-6) + 1e-12;
  }

  // Sort, then prove completeness by the inertia just above the highest mode.
  std::vector<std::size_t> idx(lam.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return lam[a] < lam[b]; });
  out.omega.resize(static_cast<Eigen::Index>(lam.size()));
  out.shapes.resize(n, static_cast<Eigen::Index>(lam.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) {
    out.omega(static_cast<Eigen::Index>(i)) = std::sqrt(std::max(lam[idx[i]], 0.0));
    out.shapes.col(static_cast<Eigen::Index>(i)) = vec[idx[i]];
  }
  normalise(M, out.shapes);
  if (!lam.empty() && n > 1) {
    const double top = lam[idx.back()];
    op.set_shift(top * (1 + 1e-9));  // just above the highest mode
    ++out.shifts;
    const int in_range = op.negative_pivots() - below_min;
    if (in_range != static_cast<int>(lam.size()))
      throw NumericalError(fmt::format("modes: found {} modes up to {:.6g} Hz but the inertia count is {}", lam.size(),
                                       std::sqrt(top) / two_pi, in_range));
  }
  return out;
}

}  // namespace

Modes dense_modes(const SpMat& M, const SpMat& K) {
  check_pencil(M, K);
  const Condensed c = condense(M, K);
  if (c.any) {
    Modes m = dense_modes(c.M, c.K);
    m.shapes = expand(c, m.shapes);
    normalise(M, m.shapes);
    return m;
  }
  const Eigen::MatrixXd Md(M), Kd(K);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(Kd, Md, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (ges.info() != Eigen::Success) throw NumericalError("modes: dense generalized eigensolver failed");
  Modes out;
  out.omega = ges.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  out.shapes = ges.eigenvectors();
  normalise(M, out.shapes);
  return out;
}

ModeParticipation mode_participation(const Track& track, const Eigen::VectorXd& phi) {
  const SpMat& M = track.mass();
  ModeParticipation p;
  Eigen::VectorXd rail = phi;
  double sleeper = 0, ballast = 0;
  double bending = 0, beam_energy = 0, largest = -1;
  for (int i = 0; i < track.supports(); ++i) {
    const int s = track.sleeper_dof(i);
    if (track.rails() == 1 && s >= 0) {
      sleeper += M.coeff(s, s) * phi(s) * phi(s);
      rail(s) = 0;
    }
    if (const int q = track.sleeper_roll_dof(i); q >= 0) {  // rigid two-rail sleeper: z_s, φ_s
      sleeper += M.coeff(s, s) * phi(s) * phi(s) + M.coeff(q, q) * phi(q) * phi(q);
      rail(s) = rail(q) = 0;
    }
    if (const std::vector<int>& d = track.sleeper_beam_dofs(i); !d.empty()) {  // beam sleeper
      Eigen::VectorXd v = Eigen::VectorXd::Zero(phi.size());
      for (int k : d) v(k) = phi(k);
      const double e = v.dot(M * v);
      sleeper += e;
      for (int k : d) rail(k) = 0;
      // Bending: w minus its rigid-body fit a + b y (mass-weighted least squares over the nodes).
      const std::vector<double>& y = track.sleeper_nodes();
      const int n = static_cast<int>(y.size());
      Eigen::VectorXd q(static_cast<Eigen::Index>(d.size()));
      for (std::size_t k = 0; k < d.size(); ++k) q(static_cast<Eigen::Index>(k)) = phi(d[k]);
      const Eigen::VectorXd nodes = track.sleeper_basis() * q;  // w, θ of the sleeper's nodes
      Eigen::MatrixXd A(n, 2);
      Eigen::VectorXd w(n), m(n);
      for (int k = 0; k < n; ++k) {
        A(k, 0) = 1.0;
        A(k, 1) = y[static_cast<std::size_t>(k)];
        w(k) = nodes(2 * k);
        m(k) = track.sleeper_node_mass()(2 * k);
      }
      const Eigen::MatrixXd Am = m.asDiagonal() * A;
      const Eigen::Vector2d ab = (A.transpose() * Am).ldlt().solve(Am.transpose() * w);
      const Eigen::VectorXd res = w - A * ab;
      const double fit = w.dot(m.asDiagonal() * w);
      bending += res.dot(m.asDiagonal() * res);
      beam_energy += fit;
      if (e > largest) {
        largest = e;
        int changes = 0;
        for (int k = 0; k + 1 < n; ++k)
          if ((w(k) > 0) != (w(k + 1) > 0) && std::abs(w(k) - w(k + 1)) > 1e-9 * w.cwiseAbs().maxCoeff()) ++changes;
        p.sleeper_nodes = changes;
      }
    }
    for (int r = 0; r < track.rails(); ++r) {
      const int b = track.ballast_dof(i, r);
      if (b >= 0) {
        ballast += M.coeff(b, b) * phi(b) * phi(b);
        rail(b) = 0;
      }
    }
  }
  if (beam_energy > 0) p.sleeper_bending = bending / beam_energy;
  if (track.rails() == 2) {
    double diff = 0, sum = 0;
    for (double x : track.nodes()) {
      const double wl = track.rail_value(phi, track.rail_at(x, 0)), wr = track.rail_value(phi, track.rail_at(x, 1));
      diff += (wl - wr) * (wl - wr);
      sum += 2 * (wl * wl + wr * wr);
    }
    if (sum > 0) p.antisymmetry = diff / sum;
  }
  const double r = rail.dot(M * rail), total = r + sleeper + ballast;
  if (total > 0) {
    p.rail_energy = r / total;
    p.sleeper_energy = sleeper / total;
    p.ballast_energy = ballast / total;
  }
  const auto& sup = track.spec().supports;
  double mid2 = 0, sup2 = 0, ws = 0, zz = 0;
  for (std::size_t i = 0; i < sup.size(); ++i) {
    const double w = track.rail_value(phi, track.rail_at(sup[i].position));
    sup2 += w * w;
    const SeatDofs& seat = track.seat(static_cast<int>(i));
    const double z = seat.dof[0] < 0
                         ? 0.0
                         : seat.coef[0] * phi(seat.dof[0]) + (seat.dof[1] < 0 ? 0.0 : seat.coef[1] * phi(seat.dof[1]));
    ws += w * z;
    zz += z * z;
    if (i + 1 < sup.size()) {
      const double wm = track.rail_value(phi, track.rail_at(0.5 * (sup[i].position + sup[i + 1].position)));
      mid2 += wm * wm;
    }
  }
  if (mid2 + sup2 > 0) p.midspan_share = mid2 / (mid2 + sup2);
  if (sup2 > 0 && zz > 0) p.rail_sleeper_correlation = ws / std::sqrt(sup2 * zz);
  return p;
}

std::vector<ClassicResonance> classic_resonances(const Eigen::VectorXd& f, const std::vector<ModeParticipation>& p) {
  std::vector<ClassicResonance> out;
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(f.size()), p.size()));
  int ballast = -1, full = -1, pads = -1, pp = -1;
  // With ballast masses: the lowest band, in which the ballast blocks carry most of the energy.
  for (int j = 0; j < n && ballast < 0; ++j)
    if (p[j].rail_sleeper_correlation > 0.5 && p[j].ballast_energy >= 0.5) ballast = j;
  if (ballast >= 0)
    out.push_back({"ballast_on_subgrade", ballast, f(ballast),
                   fmt::format("lowest mode with rail and sleepers in phase (correlation {:.2f}) and most of the "
                               "kinetic energy in the ballast masses ({:.0f} %): rail, sleepers and ballast bounce "
                               "together on the subgrade",
                               p[ballast].rail_sleeper_correlation, 100 * p[ballast].ballast_energy)});
  for (int j = ballast + 1; j < n && full < 0; ++j)
    if (p[j].rail_sleeper_correlation > 0.5 && p[j].sleeper_energy >= 0.3 && p[j].sleeper_energy > p[j].ballast_energy)
      full = j;
  if (full >= 0) {
    if (p[full].ballast_energy >= kBallastShareNamed)
      out.push_back({"sleeper_on_ballast", full, f(full),
                     fmt::format("lowest mode{} with rail and sleepers in phase (correlation {:.2f}), a high sleeper "
                                 "share of the kinetic energy ({:.0f} %) above the ballast share ({:.0f} %): rail and "
                                 "sleepers bounce together on the ballast, the ballast masses against them",
                                 ballast >= 0 ? " above the ballast band" : "", p[full].rail_sleeper_correlation,
                                 100 * p[full].sleeper_energy, 100 * p[full].ballast_energy)});
    else
      out.push_back({"full_track_on_ballast", full, f(full),
                     fmt::format("lowest mode with rail and sleepers in phase (correlation {:.2f}) and a high "
                                 "sleeper share of the kinetic energy ({:.0f} %): rail and sleepers bounce together "
                                 "on the ballast",
                                 p[full].rail_sleeper_correlation, 100 * p[full].sleeper_energy)});
  }
  for (int j = std::max(ballast, full) + 1; j < n && pads < 0; ++j)
    if (p[j].rail_sleeper_correlation < -0.5 && p[j].rail_energy >= 0.5) pads = j;
  if (pads >= 0)
    out.push_back({"rail_on_pads", pads, f(pads),
                   fmt::format("lowest mode above the {} mode with the rail in anti-phase with the "
                               "sleepers (correlation {:.2f}), rail energy share {:.0f} %: the rail bounces on "
                               "the pads",
                               full >= 0 && p[full].ballast_energy >= kBallastShareNamed ? "sleeper" : "full-track",
                               p[pads].rail_sleeper_correlation, 100 * p[pads].rail_energy)});
  double best = 0.9;
  for (int j = std::max(pads, full) + 1; j < n; ++j)
    if (p[j].rail_energy >= 0.9 && p[j].midspan_share > best) {
      best = p[j].midspan_share;
      pp = j;
    }
  if (pp >= 0)
    out.push_back({"pinned_pinned", pp, f(pp),
                   fmt::format("rail mode ({:.0f} % rail energy) with the largest mid-span share of the rail "
                               "motion ({:.4f}): nodes above the sleepers, bending wavelength twice the sleeper "
                               "spacing",
                               100 * p[pp].rail_energy, p[pp].midspan_share)});
  // Beam sleepers (two rails): the lowest mode of each free–free bending
  // shape, told by the sign changes of the sleeper's w (2, 3, 4 nodes).
  for (int shape = 1; shape <= 3; ++shape)
    for (int j = 0; j < n; ++j)
      if (p[j].sleeper_energy >= 0.3 && p[j].sleeper_bending >= 0.5 && p[j].sleeper_nodes == shape + 1) {
        out.push_back({fmt::format("sleeper_bending_{}", shape), j, f(j),
                       fmt::format("lowest mode with most of the sleepers' kinetic energy in bending ({:.0f} %, "
                                   "sleeper share {:.0f} %) and {} nodes along the sleeper: its free-free bending "
                                   "mode {} on the pads and ballast",
                                   100 * p[j].sleeper_bending, 100 * p[j].sleeper_energy, shape + 1, shape)});
        break;
      }
  return out;
}

}  // namespace raildyn
