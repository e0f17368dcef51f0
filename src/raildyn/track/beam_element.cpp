#include "raildyn/track/beam_element.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace raildyn {

double shear_parameter(const RailSection& s, double length) {
  if (s.shear_stiffness <= 0) return 0.0;
  return 12.0 * s.bending_stiffness / (s.shear_stiffness * length * length);
}

BeamShape beam_shape(double xi, double l, double phi) {
  const double d = 1.0 / (1.0 + phi);
  const double x2 = xi * xi, x3 = x2 * xi;
  BeamShape n;
  n.w << d * (2 * x3 - 3 * x2 - phi * xi + 1 + phi), d * l * (x3 - (2 + phi / 2) * x2 + (1 + phi / 2) * xi),
      d * (-2 * x3 + 3 * x2 + phi * xi), d * l * (x3 - (1 - phi / 2) * x2 - (phi / 2) * xi);
  n.theta << d * 6.0 / l * (x2 - xi), d * (3 * x2 - (4 + phi) * xi + 1 + phi), -d * 6.0 / l * (x2 - xi),
      d * (3 * x2 - (2 - phi) * xi);
  return n;
}

BeamShape beam_shape_dx(double xi, double l, double phi) {
  const double d = 1.0 / (1.0 + phi);
  const double x2 = xi * xi;
  BeamShape n;  // d/dx = (1/l) d/dξ
  n.w << d / l * (6 * x2 - 6 * xi - phi), d * (3 * x2 - (4 + phi) * xi + 1 + phi / 2), d / l * (-6 * x2 + 6 * xi + phi),
      d * (3 * x2 - (2 - phi) * xi - phi / 2);
  n.theta << d * 6.0 / (l * l) * (2 * xi - 1), d / l * (6 * xi - (4 + phi)), -d * 6.0 / (l * l) * (2 * xi - 1),
      d / l * (6 * xi - (2 - phi));
  return n;
}

BeamElementMatrices beam_element_matrices(const RailSection& s, double l) {
  // 4-point Gauss–Legendre on [0, 1]: exact for polynomials of degree 7;
  // the integrands here are of degree ≤ 6.
  static constexpr std::array<double, 4> kPoint = {0.5 - 0.4305681557970263, 0.5 - 0.1699905217924281,
                                                   0.5 + 0.1699905217924281, 0.5 + 0.4305681557970263};
  static constexpr std::array<double, 4> kWeight = {0.1739274225337269, 0.3260725774662731, 0.3260725774662731,
                                                    0.1739274225337269};
  const double phi = shear_parameter(s, l);
  BeamElementMatrices e;
  e.stiffness.setZero();
  e.mass.setZero();
  for (int q = 0; q < 4; ++q) {
    const double wq = kWeight[q] * l;
    const BeamShape n = beam_shape(kPoint[q], l, phi);
    const BeamShape dn = beam_shape_dx(kPoint[q], l, phi);
    e.stiffness += wq * s.bending_stiffness * dn.theta * dn.theta.transpose();
    if (s.shear_stiffness > 0) {
      const Eigen::Vector4d gamma = dn.w - n.theta;  // shear strain w' − θ
      e.stiffness += wq * s.shear_stiffness * gamma * gamma.transpose();
    }
    e.mass += wq * (s.mass_per_length * n.w * n.w.transpose() + s.rotary_inertia * n.theta * n.theta.transpose());
  }
  return e;
}

Eigen::Matrix2d beam_node2_flexibility(const RailSection& s, double l) {
  const Eigen::Matrix4d k = beam_element_matrices(s, l).stiffness;
  return k.bottomRightCorner<2, 2>().inverse();
}

double beam_bubble_green(const RailSection& s, double l, double xi_r, double xi_f, const Eigen::Matrix2d& f22) {
  const double a = std::min(xi_r, xi_f) * l, b = std::max(xi_r, xi_f) * l;
  double cantilever = a * a * (3.0 * b - a) / (6.0 * s.bending_stiffness);
  if (s.shear_stiffness > 0) cantilever += a / s.shear_stiffness;
  const double phi = shear_parameter(s, l);
  const Eigen::Vector2d nr = beam_shape(xi_r, l, phi).w.tail<2>(), nf = beam_shape(xi_f, l, phi).w.tail<2>();
  const double g = cantilever - nr.dot(f22 * nf);
  // Exact zero at the nodes (the formula leaves round-off there).
  if (xi_r <= 0 || xi_r >= 1 || xi_f <= 0 || xi_f >= 1) return 0.0;
  return g;
}

double beam_bubble_compliance(const RailSection& s, double l, double xi) {
  const double c = beam_bubble_green(s, l, xi, xi, beam_node2_flexibility(s, l));
  return c > 0 ? c : 0.0;
}

BeamShape beam_shape_dx2(double xi, double l, double phi) {
  const double d = 1.0 / (1.0 + phi);
  BeamShape n;  // d²/dx² = (1/l²) d²/dξ²
  n.w << d / (l * l) * (12 * xi - 6), d / l * (6 * xi - (4 + phi)), d / (l * l) * (6 - 12 * xi),
      d / l * (6 * xi - (2 - phi));
  n.theta << d * 12.0 / (l * l * l), d * 6.0 / (l * l), -d * 12.0 / (l * l * l), d * 6.0 / (l * l);
  return n;
}

BeamSectionForces beam_bubble_section_forces(const RailSection& s, double l, double xi_r, double xi_f) {
  if (xi_f <= 0 || xi_f >= 1) return {};
  const double a = xi_f * l, b = l - a, x = xi_r * l;
  const double c = s.shear_stiffness > 0 ? s.bending_stiffness / s.shear_stiffness : 0.0;  // EI/κGA [m²]
  // [l, l²/2; l²/2, l³/3 + l c] [M1; Q1] = [b²/2; b³/3 + a b²/2 + b c]
  const double a11 = l, a12 = l * l / 2, a22 = l * l * l / 3 + l * c;
  const double r1 = b * b / 2, r2 = b * b * b / 3 + a * b * b / 2 + b * c;
  const double det = a11 * a22 - a12 * a12;
  const double m1 = (r1 * a22 - a12 * r2) / det, q1 = (a11 * r2 - a12 * r1) / det;
  const bool after = xi_r >= xi_f;
  return {m1 + q1 * x - (after ? x - a : 0.0), q1 - (after ? 1.0 : 0.0)};
}

}  // namespace raildyn
