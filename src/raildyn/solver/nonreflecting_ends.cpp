#include "raildyn/solver/nonreflecting_ends.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <string>

#include "raildyn/analysis/fft.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn {

using Complex = std::complex<double>;

namespace {

/// The end bay of `spec` at `side` (0 left, 1 right): the end support, the
/// spacing L of the two end supports and the rail overhang d ∈ [0, L) beyond
/// the end support; InputError where the continuation is not defined.
struct EndBay {
  SupportModel support;
  std::optional<SupportModel> right_seat;  // two rails: the end sleeper's right seat, when it differs
  double spacing = 0, overhang = 0;
};

EndBay end_bay(const TrackSpec& spec, int side) {
  const char* name = side == 0 ? "left" : "right";
  if (spec.elements_per_bay < 2)
    throw InputError(
        fmt::format("non-reflecting rail ends need track.elements_per_bay >= 2 (the periodic cell's "
                    "boundaries are rail nodes between sleepers); it is {}",
                    spec.elements_per_bay));
  const auto& s = spec.supports;
  if (s.size() < 2)
    throw InputError(
        fmt::format("non-reflecting rail ends need at least two supports (the end bays' spacing); "
                    "the track has {}",
                    s.size()));
  const SupportSpec& end = side == 0 ? s.front() : s.back();
  const SupportSpec& next = side == 0 ? s[1] : s[s.size() - 2];
  EndBay b;
  b.support = end.model();
  b.right_seat = end.right_seat;
  if (spec.rails == 2)
    for (int r = 0; r < 2; ++r) {
      const SupportModel& seat = end.seat_model(r);
      if (seat.ballast_mass > 0 && (seat.ballast_shear.stiffness > 0 || seat.ballast_shear.damping > 0))
        throw InputError(
            "non-reflecting rail ends on two rails: the infinite periodic two-rail track that continues the "
            "track has no ballast shear (shear_stiffness, shear_damping between the ballast masses); use "
            "clamped, pinned, free or absorbing ends, or one rail");
    }
  b.spacing = std::abs(end.position - next.position);
  b.overhang = side == 0 ? end.position : spec.length - end.position;
  if (!(b.overhang >= 0 && b.overhang < b.spacing * (1 - 1e-9)))
    throw InputError(fmt::format(
        "non-reflecting rail ends: the rail overhangs the {} end support by {:.6g} m, at least the end bay's "
        "spacing {:.6g} m; the track beyond the end continues that bay, so the rail must end within it",
        name, b.overhang, b.spacing));
  const double lo = side == 0 ? 0.0 : end.position, hi = side == 0 ? end.position : spec.length;
  for (const RailSectionZone& z : spec.rail_zones)
    if (z.to > lo + 1e-9 && z.from < hi - 1e-9)
      throw InputError(fmt::format(
          "non-reflecting rail ends: a rail section zone ({:.6g} … {:.6g} m) reaches into the {} end bay "
          "(x = {:.6g} … {:.6g} m); the track beyond the end continues that bay with the track's rail section",
          z.from, z.to, name, lo, hi));
  for (const JointSpec& j : spec.joints)
    if (j.position >= lo && j.position <= hi)
      throw InputError(fmt::format(
          "non-reflecting rail ends: a rail joint at x = {:.6g} m lies between the {} end support and the rail "
          "end; the track beyond the end continues that bay",
          j.position, name));
  return b;
}

void add_kelvin(Eigen::MatrixXd& K, Eigen::MatrixXd& C, int a, int b, double k, double c) {
  K(a, a) += k;
  K(b, b) += k;
  K(a, b) -= k;
  K(b, a) -= k;
  C(a, a) += c;
  C(b, b) += c;
  C(a, b) -= c;
  C(b, a) -= c;
}

PeriodicCell end_cell(const TrackSpec& spec, const EndBay& bay) {
  PeriodicCell cell;
  cell.rail_model = spec.rail_model;
  cell.section = spec.section;
  cell.spacing = bay.spacing;
  cell.support = bay.support;
  cell.elements_per_bay = spec.elements_per_bay;
  cell.rail_loss_factor = spec.rail_loss_factor;
  cell.rayleigh = spec.rayleigh;
  if (spec.rails == 2) {  // both rails on the end sleeper, continued (docs/theory.md §7.4)
    cell.rails = 2;
    cell.rail_seat_spacing = spec.rail_seat_spacing;
    cell.sleeper = spec.sleeper;
    cell.right_seat = bay.right_seat;
  }
  return cell;
}

}  // namespace

void check_nonreflecting_ends(const TrackSpec& spec) {
  for (int side = 0; side < 2; ++side) {
    const EndBay bay = end_bay(spec, side);
    const PeriodicTrack periodic(end_cell(spec, bay));  // validates the cell
  }
}

void refuse_nonreflecting_ends(const TrackSpec& spec, const std::string& what) {
  if (spec.nonreflecting_ends.empty()) return;
  throw InputError(
      fmt::format("{} = \"nonreflecting\": the non-reflecting rail ends exist in the frequency domain (raildyn "
                  "receptance with rail = \"finite\", freq, calibrate) and in raildyn run on a fixed track with "
                  "scheme newmark (docs/input.md §4.2.9); {} needs \"clamped\", \"pinned\", \"free\" or "
                  "\"absorbing\" ends",
                  spec.nonreflecting_ends, what));
}

NonreflectingEnds::NonreflectingEnds(const Track& track) {
  const TrackSpec& spec = track.spec();
  for (int side = 0; side < 2; ++side) {
    const EndBay bay = end_bay(spec, side);
    PeriodicTrack periodic(end_cell(spec, bay));
    const double L = bay.spacing, c = periodic.boundary_offset(), d = bay.overhang;
    const bool left = side == 0;

    // The piece: two bays from the rail end to the next cell boundary beyond
    // it (a cell boundary lies c to the right of a sleeper), in its own
    // coordinate from 0; its two supports continue the end support at ±L, ±2L.
    TrackSpec p;
    p.rail_model = spec.rail_model;
    p.section = spec.section;
    p.elements_per_bay = spec.elements_per_bay;
    p.left_end = p.right_end = RailEnd::free;
    p.rail_loss_factor = spec.rail_loss_factor;
    p.rayleigh = spec.rayleigh;
    if (spec.rails == 2) {
      p.rails = 2;
      p.rail_seat_spacing = spec.rail_seat_spacing;
      p.sleeper = spec.sleeper;
    }
    const double first = left ? L - c : L - d;  // the piece's first support
    p.length = left ? (L - c) + L + (L - d) : (L - d) + L + c;
    for (int k = 0; k < 2; ++k) p.supports.push_back(SupportSpec{bay.support, first + k * L, bay.right_seat});
    const Track piece(p);

    const bool shear = bay.support.ballast_mass > 0 &&
                       (bay.support.ballast_shear.stiffness > 0 || bay.support.ballast_shear.damping > 0);
    const int nt = piece.dofs(), n = nt + (shear ? (left ? 1 : 2) : 0);
    Continuation e{std::move(periodic), left, {}, {}, {}, {}, {}, {}, {}};
    e.K = Eigen::MatrixXd::Zero(n, n);
    e.C = Eigen::MatrixXd::Zero(n, n);
    e.M = Eigen::MatrixXd::Zero(n, n);
    e.K.topLeftCorner(nt, nt) = Eigen::MatrixXd(piece.stiffness());
    e.C.topLeftCorner(nt, nt) = Eigen::MatrixXd(piece.viscous_damping());
    e.M.topLeftCorner(nt, nt) = Eigen::MatrixXd(piece.mass());
    if (spec.rail_loss_factor > 0) {
      e.S = Eigen::MatrixXd::Zero(n, n);
      e.S.topLeftCorner(nt, nt) = Eigen::MatrixXd(piece.structural_damping());
    }
    // (w, θ) of each rail in rail order, as PeriodicTrack's Z_L, Z_R (4×4 on two rails).
    std::vector<int> at_start, at_stop;
    for (int r = 0; r < spec.rails; ++r) {
      const RailInterpolation start = piece.rail_at(0.0, r), stop = piece.rail_at(p.length, r);
      at_start.insert(at_start.end(), {start.dofs[0], start.dofs[1]});
      at_stop.insert(at_stop.end(), {stop.dofs[2], stop.dofs[3]});
      const RailInterpolation end = left ? track.rail_at(0.0, r) : track.rail_at(spec.length, r);
      e.finite_dofs.insert(e.finite_dofs.end(), left ? std::initializer_list<int>{end.dofs[0], end.dofs[1]}
                                                     : std::initializer_list<int>{end.dofs[2], end.dofs[3]});
    }
    e.interface = left ? at_stop : at_start;
    e.boundary = left ? at_start : at_stop;
    if (shear) {
      // Shear elements (with β K) from the end support's ballast mass (a DOF of
      // the finite track, its mass there) to the piece's nearer one, and on the
      // right from the piece's last one to the first beyond (Z_R's, with its mass).
      const Kelvin& w = bay.support.ballast_shear;
      const double cw = w.damping + spec.rayleigh.stiffness * w.stiffness;
      const int own = nt;
      add_kelvin(e.K, e.C, own, piece.ballast_dof(left ? 1 : 0), w.stiffness, cw);
      e.interface.push_back(own);
      e.finite_dofs.push_back(track.ballast_dof(left ? 0 : track.supports() - 1));
      if (left) {
        e.boundary.push_back(piece.ballast_dof(0));
      } else {
        add_kelvin(e.K, e.C, piece.ballast_dof(1), nt + 1, w.stiffness, cw);
        e.boundary.push_back(nt + 1);
      }
    }
    for (int dof : e.finite_dofs)
      if (dof < 0)
        throw InputError(fmt::format("non-reflecting rail ends need a free {} rail end in the finite track",
                                     left ? "left" : "right"));
    ends_.push_back(std::move(e));
  }
}

Eigen::MatrixXcd NonreflectingEnds::condensed(const Continuation& e, Complex s, Complex sigma,
                                              const Eigen::MatrixXcd* closing) {
  const Eigen::Index n = e.K.rows();
  Eigen::MatrixXcd A = e.K.cast<Complex>() + s * e.C.cast<Complex>() + (s * s) * e.M.cast<Complex>();
  if (e.S.size() > 0 && sigma != Complex(0)) A += sigma * e.S.cast<Complex>();
  const int m = static_cast<int>(e.boundary.size());
  if (closing)
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) A(e.boundary[a], e.boundary[b]) += 0.5 * ((*closing)(a, b) + (*closing)(b, a));

  // Condense onto the interface: Z_end = A_II − A_IE A_EE⁻¹ A_EI.
  const int ni = static_cast<int>(e.interface.size());
  std::vector<int> rest;
  for (int k = 0; k < n; ++k)
    if (std::find(e.interface.begin(), e.interface.end(), k) == e.interface.end()) rest.push_back(k);
  const int ne = static_cast<int>(rest.size());
  Eigen::MatrixXcd AII(ni, ni), AIE(ni, ne), AEE(ne, ne);
  for (int a = 0; a < ni; ++a) {
    for (int b = 0; b < ni; ++b) AII(a, b) = A(e.interface[a], e.interface[b]);
    for (int b = 0; b < ne; ++b) AIE(a, b) = A(e.interface[a], rest[b]);
  }
  for (int a = 0; a < ne; ++a)
    for (int b = 0; b < ne; ++b) AEE(a, b) = A(rest[a], rest[b]);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(AEE);
  const Eigen::MatrixXcd Z = AII - AIE * lu.solve(AIE.transpose());  // A symmetric: A_EI = A_IEᵀ
  if (!Z.allFinite())
    throw NumericalError(
        fmt::format("non-reflecting rail end at s = {} + {}i 1/s: singular continuation", s.real(), s.imag()));
  return 0.5 * (Z + Z.transpose());
}

Eigen::MatrixXcd NonreflectingEnds::stiffness(int side, double f) const {
  const Continuation& e = ends_[side];
  const FloquetWaves waves = e.periodic.waves(f);
  return condensed(e, Complex(0, 2 * std::numbers::pi * f), Complex(0, 1),
                   e.left ? &waves.left_stiffness : &waves.right_stiffness);
}

Eigen::MatrixXcd NonreflectingEnds::laplace_stiffness(int side, Complex s, double far) const {
  const Continuation& e = ends_[side];
  if (std::abs(s) > far) return condensed(e, s, 0.0, nullptr);  // the waves die within the piece
  const FloquetWaves waves = e.periodic.waves_laplace(s);
  return condensed(e, s, 0.0, e.left ? &waves.left_stiffness : &waves.right_stiffness);
}

Eigen::MatrixXd NonreflectingEnds::static_stiffness(int side, double far) const {
  // Z(s) = Z(0) + s Z'(0) + O(s²) on the real axis (the dampers' s C): two
  // small s, extrapolated to 0, leave O(s²) ≈ 10⁻¹² of Z (s C / K ≈ 10⁻⁵ at s = 0.01).
  const double s = 0.01;
  return 2 * laplace_stiffness(side, s, far).real() - laplace_stiffness(side, 2 * s, far).real();
}

NewmarkBoundary NonreflectingEnds::newmark_boundary(int side, double dt, int terms, int points, double far) const {
  if (!(dt > 0) || terms < 1 || points < 2 * terms || !(far > 0))
    throw InputError(
        fmt::format("newmark_boundary: need dt > 0, terms >= 1, points >= 2 terms, far > 0 (dt = {} s, "
                    "terms = {}, points = {})",
                    dt, terms, points));
  NewmarkBoundary b;
  b.dt = dt;
  // The part of Z(s) that grows at s → ∞, Z ≈ s² M∞ + s C∞ + K∞ (the waves
  // die within the piece there): the quadratic through three large real s.
  const double s0 = 64 * far;
  std::array<Eigen::MatrixXd, 3> z;
  const std::array<double, 3> sj = {s0, 2 * s0, 4 * s0};
  for (int j = 0; j < 3; ++j)
    z[static_cast<std::size_t>(j)] = laplace_stiffness(side, sj[static_cast<std::size_t>(j)], far).real();
  // Lagrange: Z(s) = Σ z_j ℓ_j(s); the s², s and 1 coefficients.
  const Eigen::Index m = z[0].rows();
  b.mass = b.damping = b.stiffness = Eigen::MatrixXd::Zero(m, m);
  for (int j = 0; j < 3; ++j) {
    const double a = sj[static_cast<std::size_t>((j + 1) % 3)], c = sj[static_cast<std::size_t>((j + 2) % 3)];
    const double den = (sj[static_cast<std::size_t>(j)] - a) * (sj[static_cast<std::size_t>(j)] - c);
    b.mass += z[static_cast<std::size_t>(j)] / den;
    b.damping -= (a + c) / den * z[static_cast<std::size_t>(j)];
    b.stiffness += a * c / den * z[static_cast<std::size_t>(j)];
  }
  // The rest R(s) = Z − s²M∞ − sC∞ − K∞ at s(z) = (2/Δt)(z − 1)/(z + 1) (the
  // trapezoidal rule of Newmark's average acceleration), on |z| = r, r^−points = 1e−8:
  // R(z) = Σ h_k z^−k, h_k = r^k (1/points) Σ_j R(z_j) z_j'^k with z_j' = e^{2πij/points}.
  const double r = std::pow(1e8, 1.0 / points);
  std::vector<Eigen::MatrixXcd> values(static_cast<std::size_t>(points));
  for (int j = 0; j < points; ++j) {
    const double th = 2 * std::numbers::pi * j / points;
    if (j > points / 2) {  // R(conj z) = conj R(z)
      values[static_cast<std::size_t>(j)] = values[static_cast<std::size_t>(points - j)].conjugate();
      continue;
    }
    const Complex zj = std::polar(r, th), sj_ = (2 / dt) * (zj - 1.0) / (zj + 1.0);
    values[static_cast<std::size_t>(j)] = laplace_stiffness(side, sj_, far) - (sj_ * sj_) * b.mass.cast<Complex>() -
                                          sj_ * b.damping.cast<Complex>() - b.stiffness.cast<Complex>();
  }
  // The inverse DFT of each entry's samples (analysis::fft, e^{+2πijk/N}, not divided by N).
  b.kernel.assign(static_cast<std::size_t>(terms), Eigen::MatrixXd::Zero(m, m));
  std::vector<Complex> series(static_cast<std::size_t>(points));
  for (Eigen::Index row = 0; row < m; ++row)
    for (Eigen::Index col = 0; col < m; ++col) {
      for (int j = 0; j < points; ++j)
        series[static_cast<std::size_t>(j)] = values[static_cast<std::size_t>(j)](row, col);
      analysis::fft(series, true);
      for (int k = 0; k < terms; ++k)
        b.kernel[static_cast<std::size_t>(k)](row, col) =
            std::pow(r, k) / points * series[static_cast<std::size_t>(k)].real();
    }
  b.static_stiffness = static_stiffness(side, far);
  return b;
}

}  // namespace raildyn
