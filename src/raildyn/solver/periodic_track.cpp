#include "raildyn/solver/periodic_track.hpp"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "raildyn/core/error.hpp"

namespace raildyn {

using Complex = std::complex<double>;

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

void check_frequency(double f) {
  require(std::isfinite(f) && f >= 0, fmt::format("frequency {} Hz must be finite and >= 0", f));
}

/// Swaps the adjacent diagonal entries k, k+1 of the complex Schur form
/// T = Q U Qᴴ by one Givens rotation (U stays upper triangular).
template <int N>
void swap_schur(Eigen::Matrix<Complex, N, N>& U, Eigen::Matrix<Complex, N, N>& Q, int k) {
  const Complex a = U(k, k), b = U(k, k + 1), c = U(k + 1, k + 1);
  // Eigenvector of [[a, b], [0, c]] for c: v = (b, c − a); G = [v, v⊥]/|v|.
  const Complex v1 = b, v2 = c - a;
  const double nv = std::sqrt(std::norm(v1) + std::norm(v2));
  if (nv == 0) return;  // equal eigenvalues, diagonal block: nothing to swap
  Eigen::Matrix2cd G;
  G << v1 / nv, -std::conj(v2) / nv, v2 / nv, std::conj(v1) / nv;
  U.template middleRows<2>(k) = (G.adjoint() * U.template middleRows<2>(k)).eval();
  U.template middleCols<2>(k) = (U.template middleCols<2>(k) * G).eval();
  Q.template middleCols<2>(k) = (Q.template middleCols<2>(k) * G).eval();
  U(k + 1, k) = 0;
}

/// Orthonormal basis (N×N/2) of the invariant subspace of T = Q U Qᴴ that
/// belongs to the diagonal entries marked in `selected` (N/2 of them).
template <int N>
Eigen::Matrix<Complex, N, N / 2> invariant_subspace(Eigen::Matrix<Complex, N, N> U, Eigen::Matrix<Complex, N, N> Q,
                                                    std::array<bool, N> selected) {
  int target = 0;
  for (int k = 0; k < N; ++k) {
    if (!selected[k]) continue;
    for (int p = k; p > target; --p) {
      swap_schur<N>(U, Q, p - 1);
      std::swap(selected[p - 1], selected[p]);
    }
    ++target;
  }
  return Q.template leftCols<N / 2>();
}

/// All ways to split 0 … N−1 into N/2 pairs (each pairing lists its pairs in
/// order: (p[0], p[1]), (p[2], p[3]), …); for N = 4: {0,1|2,3}, {0,2|1,3}, {0,3|1,2}.
template <int N>
std::vector<std::array<int, N>> pairings() {
  std::vector<std::array<int, N>> out;
  std::array<int, N> cur{};
  std::array<bool, N> used{};
  auto rec = [&](auto&& self, int depth) -> void {
    if (depth == N) {
      out.push_back(cur);
      return;
    }
    int first = 0;
    while (used[first]) ++first;
    used[first] = true;
    cur[depth] = first;
    for (int b = first + 1; b < N; ++b) {
      if (used[b]) continue;
      used[b] = true;
      cur[depth + 1] = b;
      self(self, depth + 2);
      used[b] = false;
    }
    used[first] = false;
  };
  rec(rec, 0);
  return out;
}

}  // namespace

PeriodicCell periodic_cell(const TrackSpec& track) {
  if (!track.non_periodic.empty())  // a zone, a joint, a void or explicit sleeper positions (docs/input.md §4.2)
    throw InputError(fmt::format("the track is not periodic: {} breaks the periodicity", track.non_periodic.front()));
  const auto& s = track.supports;
  require(!s.empty(), "periodic cell: the track has no supports");
  const double spacing =
      s.size() > 1 ? (s.back().position - s.front().position) / static_cast<double>(s.size() - 1) : track.length;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double expected = s.front().position + static_cast<double>(i) * spacing;
    require(std::abs(s[i].position - expected) <= 1e-9 * spacing,
            fmt::format("periodic cell: support {} at x = {} m breaks the uniform spacing {} m (expected x = {} m)", i,
                        s[i].position, spacing, expected));
    require(s[i].model() == s.front().model() && s[i].right_seat == s.front().right_seat,
            fmt::format("periodic cell: support {} at x = {} m differs from support 0 (pad, sleeper, ballast, "
                        "ballast mass, subgrade, ballast shear or right rail seat)",
                        i, s[i].position));
  }
  if (track.rails == 2)
    for (const SupportModel* seat : {&s.front().seat_model(0), &s.front().seat_model(1)})
      if (seat->ballast_mass > 0 && (seat->ballast_shear.stiffness > 0 || seat->ballast_shear.damping > 0))
        throw InputError(
            "the infinite periodic track on two rails has no ballast shear (shear_stiffness, shear_damping "
            "between the ballast masses): use the finite track, or one rail");
  PeriodicCell c;
  c.rail_model = track.rail_model;
  c.section = track.section;
  c.spacing = spacing;
  c.support = s.front().model();
  c.elements_per_bay = track.elements_per_bay;
  c.rail_loss_factor = track.rail_loss_factor;
  c.rayleigh = track.rayleigh;
  c.rails = track.rails;
  if (track.rails == 2) {
    c.rail_seat_spacing = track.rail_seat_spacing;
    c.sleeper = track.sleeper;
    c.right_seat = s.front().right_seat;
  }
  return c;
}

PeriodicTrack::PeriodicTrack(const PeriodicCell& cell) : cell_(cell) {
  const double L = cell.spacing;
  const int n = cell.elements_per_bay;
  require(std::isfinite(L) && L > 0, fmt::format("periodic cell: spacing {} m must be > 0", L));
  require(n >= 2, fmt::format("periodic cell: {} elements per bay, must be >= 2 (the cell boundaries are rail "
                              "nodes between the sleepers)",
                              n));
  require(cell.rails == 1 || cell.rails == 2, fmt::format("periodic cell: {} rails, must be 1 or 2", cell.rails));
  // Cell boundaries k elements to the right of a sleeper. The results do not
  // depend on k. An asymmetric cut (k ≠ n/2 where possible) makes the modes of
  // the cell with clamped boundaries move the sleeper in general, so the pad
  // damps them and the condensation onto the boundaries (D_ii⁻¹) has no pole
  // on the real frequency axis; with the symmetric cut the modes that are
  // antisymmetric about the sleeper (w = 0 there) would stay undamped.
  const int k = n % 2 == 1 ? n / 2 : std::max(1, n / 2 - 1);
  cut_ = L * k / n;

  TrackSpec spec;
  spec.rail_model = cell.rail_model;
  spec.section = cell.section;
  spec.length = L;
  spec.supports = {SupportSpec{cell.support, L - cut_, cell.rails == 2 ? cell.right_seat : std::nullopt}};
  spec.elements_per_bay = n;
  spec.left_end = spec.right_end = RailEnd::free;
  spec.rail_loss_factor = cell.rail_loss_factor;
  spec.rayleigh = cell.rayleigh;
  if (cell.rails == 2) {
    spec.rails = 2;
    spec.rail_seat_spacing = cell.rail_seat_spacing;
    spec.sleeper = cell.sleeper;
  }
  const Track t(spec);  // validates rail, support and damping
  if (t.elements() != n) throw std::logic_error("periodic cell: unexpected cell mesh");

  // Zhai's shear coupling ties the ballast mass of this cell to the next
  // cell's: the ballast mass joins the boundary DOFs (m = 3 per side, below).
  shear_ = cell.support.ballast_mass > 0 &&
           (cell.support.ballast_shear.stiffness > 0 || cell.support.ballast_shear.damping > 0);
  if (shear_ && cell.rails == 2)
    throw InputError("periodic cell: ballast shear on two rails is not available on the infinite track");
  const int m = shear_ ? 3 : 2 * cell.rails;
  const int nt = t.dofs(), nd = nt + (shear_ ? 1 : 0);  // + the next cell's ballast mass
  interior_ = nd - 2 * m;
  const int own_ballast = t.ballast_dof(0), next_ballast = nt;
  // Boundary DOFs: (w, θ) of each rail at x = 0, [the ballast mass,] … at x = L.
  std::vector<int> first, last;
  for (int r = 0; r < cell.rails; ++r) {
    const RailInterpolation left = t.rail_at(0.0, r), right = t.rail_at(L, r);
    first.insert(first.end(), {left.dofs[0], left.dofs[1]});
    last.insert(last.end(), {right.dofs[2], right.dofs[3]});
  }
  if (shear_) {
    first.push_back(own_ballast);
    last.push_back(next_ballast);
  }
  std::vector<int> order = first;
  for (int d = 0; d < nt; ++d)
    if (std::find(first.begin(), first.end(), d) == first.end() && std::find(last.begin(), last.end(), d) == last.end())
      order.push_back(d);
  order.insert(order.end(), last.begin(), last.end());
  if (static_cast<int>(order.size()) != nd || static_cast<int>(first.size()) != m)
    throw std::logic_error("periodic cell: unexpected boundary DOFs");
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nd, nd), C = Eigen::MatrixXd::Zero(nd, nd),
                  M = Eigen::MatrixXd::Zero(nd, nd);
  K.topLeftCorner(nt, nt) = Eigen::MatrixXd(t.stiffness());
  C.topLeftCorner(nt, nt) = Eigen::MatrixXd(t.viscous_damping());
  M.topLeftCorner(nt, nt) = Eigen::MatrixXd(t.mass());
  if (shear_) {  // the shear Kelvin element between this ballast mass and the next one (massless here)
    const Kelvin& w = cell.support.ballast_shear;
    const double c = w.damping + cell.rayleigh.stiffness * w.stiffness;  // β K on the shear element too
    for (auto [mat, v] : {std::pair{&K, w.stiffness}, std::pair{&C, c}}) {
      (*mat)(own_ballast, own_ballast) += v;
      (*mat)(next_ballast, next_ballast) += v;
      (*mat)(own_ballast, next_ballast) -= v;
      (*mat)(next_ballast, own_ballast) -= v;
    }
  }
  K_.resize(nd, nd);
  C_.resize(nd, nd);
  M_.resize(nd, nd);
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < nd; ++j) {
      K_(i, j) = K(order[i], order[j]);
      C_(i, j) = C(order[i], order[j]);
      M_(i, j) = M(order[i], order[j]);
    }
  if (cell.rail_loss_factor > 0) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nd, nd);
    S.topLeftCorner(nt, nt) = Eigen::MatrixXd(t.structural_damping());
    S_.resize(nd, nd);
    for (int i = 0; i < nd; ++i)
      for (int j = 0; j < nd; ++j) S_(i, j) = S(order[i], order[j]);
  }
}

namespace {

/// The cell's dynamic stiffness D = K + σS + sC + s²M condensed onto its N
/// boundary DOFs (the first and last N/2 of K, C, M; S empty: no structural
/// damping): s = iω, σ = i at the real frequency ω; any s (and σ = 0) for the
/// Laplace domain (waves_laplace).
template <int N>
Eigen::Matrix<Complex, N, N> condensed_stiffness(const Eigen::MatrixXd& K_, const Eigen::MatrixXd& C_,
                                                 const Eigen::MatrixXd& M_, const Eigen::MatrixXd& S_, int interior,
                                                 Complex s, Complex sigma) {
  constexpr int m = N / 2;
  const int nd = static_cast<int>(K_.rows()), ni = interior;
  Eigen::MatrixXcd D = K_.cast<Complex>() + s * C_.cast<Complex>() + (s * s) * M_.cast<Complex>();
  if (S_.size() > 0 && sigma != Complex(0)) D += sigma * S_.cast<Complex>();
  std::array<int, N> b{};
  for (int r = 0; r < m; ++r) {
    b[r] = r;
    b[m + r] = nd - m + r;
  }
  Eigen::Matrix<Complex, N, N> Dbb;
  Eigen::MatrixXcd Dbi(N, ni);
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c) Dbb(r, c) = D(b[r], b[c]);
    Dbi.row(r) = D.block(b[r], m, 1, ni);
  }
  const Eigen::MatrixXcd Dii = D.block(m, m, ni, ni);
  // D is symmetric: D_ib = D_biᵀ.
  const Eigen::MatrixXcd X = Dii.partialPivLu().solve(Dbi.transpose());
  return Dbb - Dbi * X;
}

/// Floquet waves from the condensed cell stiffness B (N×N, boundary DOFs
/// [left (w, θ[, z_b]) | right (w, θ[, z_b])]), docs/theory.md §7.1.
template <int N>
FloquetWaves floquet_waves(const Eigen::Matrix<Complex, N, N>& B, double f, double L, bool with_stiffness) {
  constexpr int m = N / 2;
  using MatN = Eigen::Matrix<Complex, N, N>;
  using Matm = Eigen::Matrix<Complex, m, m>;
  using VecN = Eigen::Matrix<Complex, N, 1>;
  // Scaled boundary variables (w, θL[, z_b]) and forces (F, M/L[, F_b])/s,
  // s = |S_ww|, so that the transfer matrix has entries of order one.
  // Boundary DOFs: (w, θ) [, z_b] for m = 2, 3; (w, θ) of both rails for m = 4.
  Eigen::Matrix<Complex, m, 1> half;
  half[0] = 1.0;
  half[1] = 1.0 / L;
  if constexpr (m == 3) half[2] = 1.0;
  if constexpr (m == 4) {
    half[2] = 1.0;
    half[3] = 1.0 / L;
  }
  VecN p;
  p << half, half;
  MatN S = p.asDiagonal() * B * p.asDiagonal();
  double s = std::abs(S(0, 0));
  if (!(s > 0) || !std::isfinite(s)) s = 1;
  S /= s;
  const Matm SLL = S.template topLeftCorner<m, m>(), SLR = S.template topRightCorner<m, m>(),
             SRL = S.template bottomLeftCorner<m, m>(), SRR = S.template bottomRightCorner<m, m>();
  const Eigen::FullPivLU<Matm> lu(SLR);
  if (!lu.isInvertible())
    throw NumericalError(fmt::format("periodic track at f = {} Hz: the cell does not couple its two ends", f));
  const Matm A = lu.inverse();
  // State (u, f) at a boundary → the next boundary (f: force of the left part on the right part).
  MatN T;
  T.template topLeftCorner<m, m>() = -A * SLL;
  T.template topRightCorner<m, m>() = A;
  T.template bottomLeftCorner<m, m>() = -SRL + SRR * A * SLL;
  T.template bottomRightCorner<m, m>() = -SRR * A;

  const Eigen::ComplexSchur<MatN> schur(T);
  if (schur.info() != Eigen::Success || !T.allFinite())
    throw NumericalError(fmt::format("periodic track at f = {} Hz: no Schur form of the cell transfer matrix", f));
  const MatN& U = schur.matrixT();
  const MatN& Q = schur.matrixU();
  std::array<Complex, N> lam;
  for (int k = 0; k < N; ++k) lam[k] = U(k, k);

  // Normalised power flow to +x of each wave, Im(uᴴ f)/(|u| |f|) (the power is
  // (ω/2) Im(uᴴ f)); the eigenvector from the triangular factor by back substitution.
  std::array<double, N> power{};
  for (int k = 0; k < N; ++k) {
    VecN y = VecN::Zero();
    y[k] = 1;
    for (int mm = k - 1; mm >= 0; --mm) {
      Complex sum = 0;
      for (int j = mm + 1; j <= k; ++j) sum += U(mm, j) * y[j];
      Complex d = U(mm, mm) - lam[k];
      if (std::abs(d) < 1e-14) d = 1e-14;
      y[mm] = -sum / d;
    }
    const VecN x = Q * y;
    power[k] = (x.template head<m>().adjoint() * x.template tail<m>())(0, 0).imag() /
               (x.template head<m>().norm() * x.template tail<m>().norm());
  }

  // Pairs (λ, 1/λ): the pairing of the multipliers with the smallest
  // Σ |λ_a λ_b − 1|. Of each pair, the wave going to +x decays towards +x
  // (|λ| < 1); without attenuation (|ln|λ|| < 1e-6) it is the one carrying
  // power to +x (limiting absorption: the choice a vanishing damping makes).
  static const std::vector<std::array<int, N>> kPairings = pairings<N>();
  std::size_t best = 0;
  double best_err = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < kPairings.size(); ++q) {
    const auto& pq = kPairings[q];
    double err = 0;
    for (int pair = 0; pair < m; ++pair) err += std::abs(lam[pq[2 * pair]] * lam[pq[2 * pair + 1]] - 1.0);
    if (err < best_err) {
      best_err = err;
      best = q;
    }
  }
  std::array<int, m> fwd{}, bwd{};
  for (int pair = 0; pair < m; ++pair) {
    int a = kPairings[best][2 * pair], b = kPairings[best][2 * pair + 1];
    const double r = std::log(std::abs(lam[a]));
    bool a_forward = r < 0;
    if (std::abs(r) < 1e-6 && std::abs(power[a] - power[b]) > 1e-8) a_forward = power[a] > power[b];
    if (!a_forward) std::swap(a, b);
    fwd[pair] = a;
    bwd[pair] = b;
  }
  // Least attenuated first (insertion sort: stable, and for two waves the one swap).
  for (int i = 1; i < m; ++i)
    for (int j = i; j > 0 && std::abs(lam[fwd[j]]) > std::abs(lam[fwd[j - 1]]); --j) {
      std::swap(fwd[j], fwd[j - 1]);
      std::swap(bwd[j], bwd[j - 1]);
    }

  FloquetWaves w;
  w.f = f;
  w.lambda.resize(N);
  for (int k = 0; k < m; ++k) {
    w.lambda[k] = lam[fwd[k]];
    w.lambda[m + k] = lam[bwd[k]];
  }
  if (!with_stiffness) return w;

  Eigen::Matrix<Complex, m, 1> unscale;
  unscale[0] = 1.0;
  unscale[1] = L;
  if constexpr (m == 3) unscale[2] = 1.0;
  if constexpr (m == 4) {
    unscale[2] = 1.0;
    unscale[3] = L;
  }
  auto stiffness = [&](const std::array<int, m>& chosen, double sign) {
    std::array<bool, N> sel{};
    for (int k : chosen) sel[k] = true;
    const Eigen::Matrix<Complex, N, m> V = invariant_subspace<N>(U, Q, sel);
    const Matm Vu = V.template topRows<m>(), Vf = V.template bottomRows<m>();
    const Matm Z = sign * s * unscale.asDiagonal() * (Vf * Vu.inverse()) * unscale.asDiagonal();
    if (!Z.allFinite())
      throw NumericalError(
          fmt::format("periodic track at f = {} Hz: the Floquet waves cannot be split into the two "
                      "directions (band edge of an undamped cell?)",
                      f));
    return Z;
  };
  w.right_stiffness = stiffness(fwd, 1.0);  // f = Z_R u on the track to the right
  w.left_stiffness = stiffness(bwd, -1.0);  // the left part pushes on the right: −f on the left track
  return w;
}

}  // namespace

FloquetWaves PeriodicTrack::waves(double f) const { return floquet(f, true); }

FloquetWaves PeriodicTrack::floquet(double f, bool with_stiffness) const {
  check_frequency(f);
  const Complex s(0, 2 * std::numbers::pi * f), i(0, 1);
  const double L = cell_.spacing;
  if (shear_) return floquet_waves<6>(condensed_stiffness<6>(K_, C_, M_, S_, interior_, s, i), f, L, with_stiffness);
  if (cell_.rails == 2)
    return floquet_waves<8>(condensed_stiffness<8>(K_, C_, M_, S_, interior_, s, i), f, L, with_stiffness);
  return floquet_waves<4>(condensed_stiffness<4>(K_, C_, M_, S_, interior_, s, i), f, L, with_stiffness);
}

FloquetWaves PeriodicTrack::waves_laplace(std::complex<double> s) const {
  require(std::isfinite(s.real()) && std::isfinite(s.imag()) && s.real() > 0,
          fmt::format("periodic track: the Laplace variable s = {} + {}i 1/s needs Re s > 0", s.real(), s.imag()));
  require(S_.size() == 0, "periodic track: the Laplace-domain waves take no rail loss factor (eta = 0)");
  const double L = cell_.spacing, f = std::abs(s) / (2 * std::numbers::pi);  // f: for the messages only
  if (shear_) return floquet_waves<6>(condensed_stiffness<6>(K_, C_, M_, S_, interior_, s, 0.0), f, L, true);
  if (cell_.rails == 2) return floquet_waves<8>(condensed_stiffness<8>(K_, C_, M_, S_, interior_, s, 0.0), f, L, true);
  return floquet_waves<4>(condensed_stiffness<4>(K_, C_, M_, S_, interior_, s, 0.0), f, L, true);
}

PropagationConstants PeriodicTrack::propagation_constants(const std::vector<double>& f) const {
  PropagationConstants p;
  p.f = f;
  p.mu.reserve(f.size());
  for (double fi : f) {
    const FloquetWaves w = floquet(fi, false);
    // μ from the partner with |λ| ≥ 1: it is known to full relative precision.
    const std::size_t m = w.lambda.size() / 2;
    std::vector<Complex> mu(m);
    for (std::size_t k = 0; k < m; ++k) mu[k] = std::log(w.lambda[m + k]);
    p.mu.push_back(std::move(mu));
  }
  return p;
}

Eigen::MatrixXcd PeriodicTrack::receptances(double x_force, const std::vector<double>& x_response,
                                            const std::vector<double>& f) const {
  std::vector<RailPosition> responses;
  for (double x : x_response) responses.push_back({x, 0});
  return receptances(RailPosition{x_force, 0}, responses, f);
}

Eigen::MatrixXcd PeriodicTrack::receptances(RailPosition force, const std::vector<RailPosition>& responses,
                                            const std::vector<double>& f) const {
  const double x_force = force.x;
  require(std::isfinite(x_force), "periodic track: force position must be finite");
  auto check_rail = [&](int rail) {
    require(rail >= 0 && rail < cell_.rails,
            fmt::format("periodic track: rail {} does not exist (the track has {} rail{})", rail, cell_.rails,
                        cell_.rails == 1 ? "" : "s"));
  };
  check_rail(force.rail);
  double lo_x = x_force, hi_x = x_force;
  for (const RailPosition& p : responses) {
    require(std::isfinite(p.x), "periodic track: response positions must be finite");
    check_rail(p.rail);
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
  }
  for (double fi : f) check_frequency(fi);
  const double L = cell_.spacing;

  // Finite region: the cells between the boundaries B_lo … B_hi (B_j = c + jL),
  // one spare cell beyond the outermost points, as an ordinary Track with free
  // ends; the rest of the infinite track enters through Z_L and Z_R.
  const long lo = static_cast<long>(std::floor((lo_x - cut_) / L)) - 1;
  const long hi = static_cast<long>(std::floor((hi_x - cut_) / L)) + 2;
  const double origin = cut_ + static_cast<double>(lo) * L;
  TrackSpec spec;
  spec.rail_model = cell_.rail_model;
  spec.section = cell_.section;
  spec.length = static_cast<double>(hi - lo) * L;
  for (long j = 0; j < hi - lo; ++j) {
    spec.supports.push_back(SupportSpec{cell_.support, static_cast<double>(j) * L + (L - cut_),
                                        cell_.rails == 2 ? cell_.right_seat : std::nullopt});
  }
  spec.elements_per_bay = cell_.elements_per_bay;
  spec.left_end = spec.right_end = RailEnd::free;
  spec.rail_loss_factor = cell_.rail_loss_factor;
  spec.rayleigh = cell_.rayleigh;
  if (cell_.rails == 2) {
    spec.rails = 2;
    spec.rail_seat_spacing = cell_.rail_seat_spacing;
    spec.sleeper = cell_.sleeper;
  }
  const Track region(spec);

  const RailInterpolation pf = region.rail_at(x_force - origin, force.rail);
  std::vector<RailInterpolation> pr;
  for (const RailPosition& p : responses) pr.push_back(region.rail_at(p.x - origin, p.rail));
  // Boundary DOFs of the region, as those of the cell: the rail node (w, θ)
  // and, with ballast shear, the ballast mass of the region's first support
  // (left) and of the first support beyond the region (right), an extra DOF
  // coupled to the region's last ballast mass by the shear element.
  std::vector<int> left, right;  // as the cell's: (w, θ) of each rail
  for (int r = 0; r < cell_.rails; ++r) {
    const RailInterpolation a = region.rail_at(0.0, r), b = region.rail_at(spec.length, r);
    left.insert(left.end(), {a.dofs[0], a.dofs[1]});
    right.insert(right.end(), {b.dofs[2], b.dofs[3]});
  }
  const int nt = region.dofs();
  const int n = nt + (shear_ ? 1 : 0);
  if (shear_) {
    left.push_back(region.ballast_dof(0));
    right.push_back(nt);
  }

  // K, C, M on one common sparsity pattern, so that D = K + iωC − ω²M is
  // formed on the values and the symbolic LU analysis is done once.
  Eigen::SparseMatrix<double> Kt = region.stiffness(), Ct = region.viscous_damping(), Mt = region.mass();
  Eigen::SparseMatrix<double> St = region.structural_damping();  // η K_rail (empty for η = 0)
  if (shear_) {
    Kt.conservativeResize(n, n);
    Ct.conservativeResize(n, n);
    Mt.conservativeResize(n, n);
    St.conservativeResize(n, n);
    const int last = region.ballast_dof(region.supports() - 1);
    const Kelvin& w = cell_.support.ballast_shear;
    std::vector<Eigen::Triplet<double>> tk, tc;
    for (auto [a, b, sign] : {std::tuple{last, last, 1.0}, std::tuple{nt, nt, 1.0}, std::tuple{last, nt, -1.0},
                              std::tuple{nt, last, -1.0}}) {
      tk.emplace_back(a, b, sign * w.stiffness);
      tc.emplace_back(a, b, sign * (w.damping + cell_.rayleigh.stiffness * w.stiffness));
    }
    Eigen::SparseMatrix<double> Ks(n, n), Cs(n, n);
    Ks.setFromTriplets(tk.begin(), tk.end());
    Cs.setFromTriplets(tc.begin(), tc.end());
    Kt = Kt + Ks;
    Ct = Ct + Cs;
  }
  {  // room for Z_L, Z_R in the common pattern (they couple the ballast mass, or the two rails, at the ends)
    std::vector<Eigen::Triplet<double>> tp;
    for (const std::vector<int>* side : {&left, &right})
      for (int a : *side)
        for (int b : *side) tp.emplace_back(a, b, 0.0);
    Eigen::SparseMatrix<double> Zs(n, n);
    Zs.setFromTriplets(tp.begin(), tp.end());
    Kt = Kt + Zs;
  }
  const Eigen::SparseMatrix<double> pattern = Kt + Ct + Mt;
  const Eigen::SparseMatrix<double> K = Kt + 0.0 * pattern, C = Ct + 0.0 * pattern, M = Mt + 0.0 * pattern;
  const bool structural = St.nonZeros() > 0;
  const Eigen::SparseMatrix<double> S = structural ? Eigen::SparseMatrix<double>(St + 0.0 * pattern) : M;
  Eigen::SparseMatrix<Complex> D = pattern.cast<Complex>();
  D.makeCompressed();
  for (const Eigen::SparseMatrix<double>* mat : {&K, &C, &M, &S})
    if (mat->nonZeros() != D.nonZeros() ||
        !std::equal(mat->innerIndexPtr(), mat->innerIndexPtr() + mat->nonZeros(), D.innerIndexPtr()))
      throw std::logic_error("periodic track: K, C, M do not share one sparsity pattern");
  Eigen::VectorXcd load = Eigen::VectorXcd::Zero(n);
  for (int k = 0; k < 4; ++k)
    if (pf.dofs[k] >= 0) load[pf.dofs[k]] += pf.w[k];

  const int m = static_cast<int>(left.size());
  Eigen::MatrixXcd out(static_cast<Eigen::Index>(f.size()), static_cast<Eigen::Index>(responses.size()));
  Eigen::SparseLU<Eigen::SparseMatrix<Complex>> lu;
  lu.analyzePattern(D);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double omega = 2 * std::numbers::pi * f[i];
    const FloquetWaves w = waves(f[i]);
    for (Eigen::Index v = 0; v < D.nonZeros(); ++v)
      D.valuePtr()[v] = Complex(K.valuePtr()[v] - omega * omega * M.valuePtr()[v],
                                structural ? S.valuePtr()[v] + omega * C.valuePtr()[v] : omega * C.valuePtr()[v]);
    const Eigen::MatrixXcd ZL = 0.5 * (w.left_stiffness + w.left_stiffness.transpose());
    const Eigen::MatrixXcd ZR = 0.5 * (w.right_stiffness + w.right_stiffness.transpose());
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {  // entries of the pattern (above): no insertion, the values stay aligned
        D.coeffRef(left[a], left[b]) += ZL(a, b);
        D.coeffRef(right[a], right[b]) += ZR(a, b);
      }
    if (D.nonZeros() != K.nonZeros()) throw std::logic_error("periodic track: Z_L, Z_R outside the pattern");
    lu.factorize(D);
    if (lu.info() != Eigen::Success)
      throw NumericalError(fmt::format("periodic track at f = {} Hz: singular dynamic stiffness", f[i]));
    const Eigen::VectorXcd u = lu.solve(load);
    for (std::size_t j = 0; j < pr.size(); ++j) {
      Complex r = 0;
      for (int k = 0; k < 4; ++k)
        if (pr[j].dofs[k] >= 0) r += pr[j].w[k] * u[pr[j].dofs[k]];
      r += region.bubble(pr[j], pf);  // exact static deflection inside the loaded element
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = r;
    }
  }
  return out;
}

std::vector<Complex> PeriodicTrack::receptance(double x_force, double x_response, const std::vector<double>& f) const {
  const Eigen::MatrixXcd r = receptances(x_force, {x_response}, f);
  return std::vector<Complex>(r.data(), r.data() + r.size());
}

std::vector<std::pair<double, double>> stop_zones(const PropagationConstants& p, double threshold) {
  require(std::isfinite(threshold) && threshold > 0,
          fmt::format("stop zones: threshold {} Np per cell must be > 0", threshold));
  require(p.f.size() == p.mu.size(),
          fmt::format("stop zones: {} frequencies but {} propagation constants", p.f.size(), p.mu.size()));
  for (std::size_t i = 1; i < p.f.size(); ++i)
    require(p.f[i] > p.f[i - 1], fmt::format("stop zones: frequencies must increase (f[{}] = {} Hz)", i, p.f[i]));
  std::vector<std::pair<double, double>> zones;
  for (std::size_t i = 0; i < p.mu.size(); ++i)
    require(!p.mu[i].empty(), fmt::format("stop zones: no propagation constants at f[{}]", i));
  auto excess = [&](std::size_t i) {
    double least = p.mu[i][0].real();
    for (const Complex& mu : p.mu[i]) least = std::min(least, mu.real());
    return least - threshold;
  };
  auto crossing = [&](std::size_t i) {  // between i − 1 and i
    const double a = excess(i - 1), b = excess(i);
    return p.f[i - 1] + (p.f[i] - p.f[i - 1]) * a / (a - b);
  };
  double start = 0;
  bool inside = false;
  for (std::size_t i = 0; i < p.f.size(); ++i) {
    const bool stop = excess(i) > 0;
    if (stop && !inside) start = i == 0 ? p.f[0] : crossing(i);
    if (!stop && inside) zones.emplace_back(start, crossing(i));
    inside = stop;
  }
  if (inside) zones.emplace_back(start, p.f.back());
  return zones;
}

std::vector<Complex> infinite_track_receptance(const TrackSpec& track, double x_force, double x_response,
                                               const std::vector<double>& f) {
  const PeriodicCell cell = periodic_cell(track);
  const double x0 = track.supports.front().position;
  return PeriodicTrack(cell).receptance(x_force - x0, x_response - x0, f);
}

}  // namespace raildyn
