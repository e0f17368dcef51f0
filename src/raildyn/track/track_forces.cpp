#include "raildyn/track/track_forces.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "raildyn/core/error.hpp"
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

const RailSection& rail_section_at(const TrackSpec& spec, double x) {
  for (const RailSectionZone& z : spec.rail_zones)
    if (z.from <= x && (x < z.to || (x == z.to && z.to >= spec.length))) return z.section;
  return spec.section;
}

double pad_force(const Track& t, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  const SupportSpec& s = t.spec().supports.at(static_cast<std::size_t>(i));
  const int rail = t.support_rail_dof(i), sleeper = t.sleeper_dof(i);
  if (s.pad_model == PadModel::three_parameter)
    return s.pad_series_stiffness * (at_dof(u, rail) - u[t.pad_node_dof(i)]);
  const double d = at_dof(u, rail) - u[sleeper], r = at_dof(v, rail) - v[sleeper];
  return pad_force_law(s, d, r).force;
}

double ballast_force(const Track& t, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  const SupportSpec& s = t.spec().supports.at(static_cast<std::size_t>(i));
  const int sleeper = t.sleeper_dof(i);
  if (s.ballast_model == BallastModel::four_parameter) {
    const int node = t.ballast_node_dof(i);
    return s.ballast.stiffness * (u[sleeper] - u[node]) + s.ballast.damping * (v[sleeper] - v[node]);
  }
  const int below = t.ballast_dof(i);  // the ballast mass, or −1: the ground
  return ballast_force_law(s, u[sleeper] - at_dof(u, below), v[sleeper] - at_dof(v, below)).force;
}

double ballast_pressure(const Track& t, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  const double area = t.spec().supports.at(static_cast<std::size_t>(i)).bearing_area;
  if (!(area > 0))
    throw InputError(
        fmt::format("sleeper {} (x = {:.6g} m): the ballast pressure needs the sleeper's bearing area "
                    "(track.sleeper.bearing_area, m^2 per rail seat)",
                    i + 1, t.spec().supports[static_cast<std::size_t>(i)].position));
  return ballast_force(t, i, u, v) / area;
}

std::vector<int> support_force_dofs(const Track& t, int i) {
  std::vector<int> d;
  for (int k : {t.support_rail_dof(i), t.pad_node_dof(i), t.sleeper_dof(i), t.ballast_node_dof(i), t.ballast_dof(i)})
    if (k >= 0) d.push_back(k);
  return d;
}

BeamSectionForces rail_section_forces(const Track& t, const RailInterpolation& at, const Eigen::VectorXd& u,
                                      const std::vector<RailPointForce>& forces) {
  const int e = at.element;
  if (e < 0) throw std::logic_error("rail_section_forces: no element");
  const double l = t.element_length(e), phi = t.element_phi(e);
  // The element's own section; κGA as the element uses it (from Φ, so that an
  // Euler–Bernoulli element, Φ = 0, has no shear term whatever the section says).
  RailSection sec = t.element_section(e);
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
    if (p.at.element != e) continue;
    const BeamSectionForces b = beam_bubble_section_forces(sec, l, at.xi, p.at.xi);
    f.moment += b.moment * p.force;
    f.shear += b.shear * p.force;
  }
  return f;
}

double bending_stress(const Track& t, const RailInterpolation& at, const Eigen::VectorXd& u,
                      const std::vector<RailPointForce>& forces) {
  const double w = t.element_section(at.element).section_modulus;
  if (!(w > 0))
    throw InputError(
        fmt::format("the rail at x = {:.6g} m: the bending stress needs the rail's section modulus "
                    "(track.rail.section_modulus, m^3)",
                    t.nodes()[static_cast<std::size_t>(at.element)] + at.xi * t.element_length(at.element)));
  return rail_section_forces(t, at, u, forces).moment / w;
}

}  // namespace raildyn
