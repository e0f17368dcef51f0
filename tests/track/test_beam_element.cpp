// Rail beam element: closed forms for Euler–Bernoulli and IIE Timoshenko.
#include <gtest/gtest.h>

#include "raildyn/track/beam_element.hpp"

namespace raildyn {
namespace {

const RailSection kTim{6.4e6, 60.0, 250e6, 0.24};
const RailSection kEuler{6.4e6, 60.0, 0.0, 0.0};

TEST(BeamElement, TimoshenkoStiffnessMatchesClosedForm) {
  const double l = 0.1083, ei = kTim.bending_stiffness;
  const double phi = 12 * ei / (kTim.shear_stiffness * l * l);
  Eigen::Matrix4d k;
  k << 12, 6 * l, -12, 6 * l, 6 * l, (4 + phi) * l * l, -6 * l, (2 - phi) * l * l, -12, -6 * l, 12, -6 * l, 6 * l,
      (2 - phi) * l * l, -6 * l, (4 + phi) * l * l;
  k *= ei / ((1 + phi) * l * l * l);
  const Eigen::Matrix4d got = beam_element_matrices(kTim, l).stiffness;
  EXPECT_LT((got - k).norm(), 1e-10 * k.norm());
}

TEST(BeamElement, CantileverTipDeflectionIsExactWithOneElement) {
  // Clamp node 1, tip load P at node 2: w = PL³/3EI + PL/κGA, θ = PL²/2EI.
  for (const RailSection& s : {kTim, kEuler}) {
    const double l = 0.65, p = 1e4;
    const Eigen::Matrix2d k22 = beam_element_matrices(s, l).stiffness.bottomRightCorner<2, 2>();
    const Eigen::Vector2d u = k22.ldlt().solve(Eigen::Vector2d(p, 0));
    double w = p * l * l * l / (3 * s.bending_stiffness);
    if (s.shear_stiffness > 0) w += p * l / s.shear_stiffness;
    EXPECT_NEAR(u[0], w, 1e-10 * w);
    EXPECT_NEAR(u[1], p * l * l / (2 * s.bending_stiffness), 1e-10 * std::abs(u[1]));
  }
}

TEST(BeamElement, ShearStrainIsConstantAlongTheElement) {
  const double l = 0.2, phi = shear_parameter(kTim, l);
  const Eigen::Vector4d u(1e-3, 2e-3, -5e-4, 4e-3);
  const double g0 = (beam_shape_dx(0.0, l, phi).w - beam_shape(0.0, l, phi).theta).dot(u);
  for (double xi : {0.2, 0.5, 0.9, 1.0}) {
    const double g = (beam_shape_dx(xi, l, phi).w - beam_shape(xi, l, phi).theta).dot(u);
    EXPECT_NEAR(g, g0, 1e-12);
  }
}

TEST(BeamElement, EulerRotationIsTheSlope) {
  const double l = 0.3;
  for (double xi : {0.0, 0.3, 0.7, 1.0})
    EXPECT_LT((beam_shape(xi, l, 0.0).theta - beam_shape_dx(xi, l, 0.0).w).norm(), 1e-12);
}

TEST(BeamElement, MassMatrixCarriesTheElementMass) {
  const double l = 0.25;
  const Eigen::Matrix4d m = beam_element_matrices(kTim, l).mass;
  const Eigen::Vector4d rigid(1, 0, 1, 0);  // rigid translation
  EXPECT_NEAR(rigid.dot(m * rigid), kTim.mass_per_length * l, 1e-12);
  EXPECT_LT((m - m.transpose()).norm(), 1e-14);
}

TEST(BeamElement, BubbleComplianceGivesClampedClampedCentreDeflection) {
  const double l = 0.65;
  // Euler: PL³/192EI; Timoshenko adds PL/(4κGA).
  EXPECT_NEAR(beam_bubble_compliance(kEuler, l, 0.5), l * l * l / (192 * kEuler.bending_stiffness), 1e-18);
  const double tim = l * l * l / (192 * kTim.bending_stiffness) + l / (4 * kTim.shear_stiffness);
  EXPECT_NEAR(beam_bubble_compliance(kTim, l, 0.5), tim, 1e-9 * tim);
  EXPECT_EQ(beam_bubble_compliance(kTim, l, 0.0), 0.0);
  EXPECT_NEAR(beam_bubble_compliance(kTim, l, 1.0), 0.0, 1e-20);
  // Off centre, Euler: P a³ b³ / (3 EI L³).
  const double a = 0.3 * l, b = 0.7 * l;
  EXPECT_NEAR(beam_bubble_compliance(kEuler, l, 0.3),
              a * a * a * b * b * b / (3 * kEuler.bending_stiffness * l * l * l),
              1e-9 * a * a * a * b * b * b / (3 * kEuler.bending_stiffness * l * l * l));
}

}  // namespace
}  // namespace raildyn
