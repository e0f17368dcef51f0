#include "raildyn/track/track_forces.hpp"

#include <fmt/format.h>
#include <algorithm>

#include <cmath>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/track/sleeper_void.hpp"
#include "raildyn/track/support_law.hpp"

namespace raildyn {

namespace {

double at_dof(const Eigen::VectorXd& x, int dof) { return dof >= 0 ? x[dof] : 0.0; }

}  // namespace

int nearest_support_index(const std::vector<SupportSpec>& s, double x) {
  if (s.empty()) throw std::logic_error("nearest_support_index: no supports");
  int best = 0;
  for (int i = 1; i < static_cast<int>(s.size()); ++i)
    if (std::abs(s[i].position - x) < std::abs(s[best].position - x)) best = i;
  return best;
}

const RailSection& rail_section_at(const TrackSpec& spec, double x, int rail) {
  for (const RailSectionZone& z : spec.rail_zones)
    if ((z.rail < 0 || z.rail == rail) && z.from <= x && (x < z.to || (x == z.to && z.to >= spec.length)))
      return z.section;
  return spec.section;
}

namespace {

/// z_seat for a state vector (Track::seat).
double seat_value(const Eigen::VectorXd& u, const SeatDofs& seat) {
  double z = 0;
  for (int k = 0; k < 2; ++k)
    if (seat.dof[k] >= 0) z += seat.coef[k] * u[seat.dof[k]];
  return z;
}

/// ∫ w dy over the half of beam sleeper i on rail `rail`'s side (y < 0 left,
/// y > 0 right) [m²], with the elements' own shape functions: Σ eᵀ M₁ u_e,
/// M₁ the consistent mass matrix of unit mass per length, e = [1 0 1 0] the
/// rigid translation.
double sleeper_half_integral(const Track& t, int i, int rail, const Eigen::VectorXd& u) {
  const SleeperSpec& sl = t.spec().sleeper;
  const std::vector<double>& y = t.sleeper_nodes();
  const std::vector<int>& d = t.sleeper_beam_dofs(i);
  Eigen::VectorXd q(static_cast<Eigen::Index>(d.size()));
  for (std::size_t k = 0; k < d.size(); ++k) q(static_cast<Eigen::Index>(k)) = u[d[k]];
  const Eigen::VectorXd n = t.sleeper_basis() * q;  // the nodes' w, θ (identity unless reduced)
  double sum = 0;
  for (std::size_t e = 0; e + 1 < y.size(); ++e) {
    const double mid = 0.5 * (y[e] + y[e + 1]);
    if ((rail == 0) != (mid < 0)) continue;
    const RailSection section = sl.section_at(mid);
    const BeamElementMatrices m = beam_element_matrices(
        RailSection{section.bending_stiffness, 1.0, section.shear_stiffness, 0.0}, y[e + 1] - y[e]);
    const Eigen::Vector4d ue = n.segment<4>(static_cast<Eigen::Index>(2 * e));
    sum += Eigen::Vector4d(1.0, 0.0, 1.0, 0.0).dot(m.mass * ue);
  }
  return sum;
}

}  // namespace

double pad_force(const Track& t, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v, int rail_index) {
  const SupportModel& s = t.spec().supports.at(static_cast<std::size_t>(i)).seat_model(rail_index);
  const int rail = t.support_rail_dof(i, rail_index);
  if (s.pad_model == PadModel::three_parameter)
    return s.pad_series_stiffness * (at_dof(u, rail) - u[t.pad_node_dof(i, rail_index)]);
  const SeatDofs& seat = t.seat(i, rail_index);
  const double d = at_dof(u, rail) - seat_value(u, seat), r = at_dof(v, rail) - seat_value(v, seat);
  return pad_force_law(s, d, r).force;
}

double ballast_force(const Track& t, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v, int rail) {
  const SupportModel& s = t.spec().supports.at(static_cast<std::size_t>(i)).seat_model(rail);
  const SleeperSpec& sl = t.spec().sleeper;
  if (t.rails() == 2 && sl.model == SleeperModel::beam && sl.distributed_ballast) {
    // k_f ∫ (w − z_b) dy ‖ c_f over the half, z_b the ballast block under it (0: the ground).
    const int below = t.ballast_dof(i, rail);
    const double half = 0.5 * sl.length;
    double force = sl.foundation.stiffness * (sleeper_half_integral(t, i, rail, u) - half * at_dof(u, below)) +
                   sl.foundation.damping * (sleeper_half_integral(t, i, rail, v) - half * at_dof(v, below));
    if (distributed_void(t.spec(), s)) {
      // Over the void's span the bonded layer is not there
      // (track/sleeper_void.hpp): its force (the exact integral, at the Gauss
      // points) out, and with a gap the lumped one-sided springs' forces in.
      const std::vector<int>& d = t.sleeper_beam_dofs(i);
      const VoidSpan span = void_span(t.spec(), s, rail);
      for (const LayerPoint& q : layer_points(sl, t.sleeper_nodes(), span)) {
        double du = -at_dof(u, below), dv = -at_dof(v, below);
        for (int k = 0; k < 4; ++k) {
          du += q.shape[k] * u[d[static_cast<std::size_t>(2 * q.element + k)]];
          dv += q.shape[k] * v[d[static_cast<std::size_t>(2 * q.element + k)]];
        }
        force -= q.length * (sl.foundation.stiffness * du + sl.foundation.damping * dv);
      }
      if (s.ballast_gap)
        for (const LayerNode& q : layer_nodes(t.sleeper_nodes(), span)) {
          SupportModel law;
          law.ballast = Kelvin{sl.foundation.stiffness * q.length, sl.foundation.damping * q.length};
          law.ballast_gap = s.ballast_gap;
          const int w = d[static_cast<std::size_t>(2 * q.node)];
          force += ballast_force_law(law, u[w] - at_dof(u, below), v[w] - at_dof(v, below)).force;
        }
    }
    return force;
  }
  const SeatDofs& seat = t.seat(i, rail);
  const double zs = seat_value(u, seat), vs = seat_value(v, seat);
  if (s.ballast_model == BallastModel::four_parameter) {
    const int node = t.ballast_node_dof(i, rail);
    return s.ballast.stiffness * (zs - u[node]) + s.ballast.damping * (vs - v[node]);
  }
  const int below = t.ballast_dof(i, rail);  // the ballast mass, or −1: the ground
  return ballast_force_law(s, zs - at_dof(u, below), vs - at_dof(v, below)).force;
}

double ballast_pressure(const Track& t, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v, int rail) {
  const double area = t.spec().supports.at(static_cast<std::size_t>(i)).seat_model(rail).bearing_area;
  if (!(area > 0))
    throw InputError(
        fmt::format("sleeper {} (x = {:.6g} m): the ballast pressure needs the sleeper's bearing area "
                    "(track.sleeper.bearing_area, m^2 per rail seat)",
                    i + 1, t.spec().supports[static_cast<std::size_t>(i)].position));
  return ballast_force(t, i, u, v, rail) / area;
}

std::vector<int> support_force_dofs(const Track& t, int i) {
  std::vector<int> d;
  for (int r = 0; r < t.rails(); ++r)
    for (int k : {t.support_rail_dof(i, r), t.pad_node_dof(i, r), t.ballast_node_dof(i, r), t.ballast_dof(i, r)})
      if (k >= 0) d.push_back(k);
  for (int k : {t.sleeper_dof(i), t.sleeper_roll_dof(i)})
    if (k >= 0) d.push_back(k);
  for (int k : t.sleeper_beam_dofs(i)) d.push_back(k);
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

BeamSectionForces rail_section_forces(const Track& t, const RailInterpolation& at, const Eigen::VectorXd& u,
                                      const std::vector<RailPointForce>& forces) {
  const int e = at.element;
  if (e < 0) throw std::logic_error("rail_section_forces: no element");
  const double l = t.element_length(e), phi = t.element_phi(e, at.rail);
  // The element's own section; κGA as the element uses it (from Φ, so that an
  // Euler–Bernoulli element, Φ = 0, has no shear term whatever the section says).
  RailSection sec = t.element_section(e, at.rail);
  const double ei = sec.bending_stiffness;
  sec.shear_stiffness = phi > 0 ? 12.0 * ei / (phi * l * l) : 0.0;
  const BeamShape d1 = beam_shape_dx(at.xi, l, phi);
  const BeamShape d2 = beam_shape_dx2(at.xi, l, phi);
  const BeamShape n = beam_shape(at.xi, l, phi);
  double dtheta = 0, ddtheta = 0, gamma = 0;
  for (int k = 0; k < 4; ++k) {
    if (at.dofs[k] < 0) continue;
    const double q = u[at.dofs[k]];
    dtheta += d1.theta[k] * q;
    ddtheta += d2.theta[k] * q;
    gamma += (d1.w[k] - n.theta[k]) * q;
  }
  BeamSectionForces f{-ei * dtheta, phi > 0 ? sec.shear_stiffness * gamma : -ei * ddtheta};
  for (const RailPointForce& p : forces) {
    if (p.at.element != e || p.at.rail != at.rail) continue;
    const BeamSectionForces b = beam_bubble_section_forces(sec, l, at.xi, p.at.xi);
    f.moment += b.moment * p.force;
    f.shear += b.shear * p.force;
  }
  return f;
}

double bending_stress(const Track& t, const RailInterpolation& at, const Eigen::VectorXd& u,
                      const std::vector<RailPointForce>& forces) {
  const double w = t.element_section(at.element, at.rail).section_modulus;
  if (!(w > 0))
    throw InputError(fmt::format(
        "the rail at x = {:.6g} m: the bending stress needs the rail's section modulus "
        "(track.rail.section_modulus, m^3)",
        t.nodes()[static_cast<std::size_t>(t.element_node(at.element))] + at.xi * t.element_length(at.element)));
  return rail_section_forces(t, at, u, forces).moment / w;
}

}  // namespace raildyn
