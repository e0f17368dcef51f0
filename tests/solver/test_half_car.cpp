// Zhai's half car (seed 001) assembled from rigid bodies and lever-arm
// suspension elements: statics, lever arms, symmetry.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <stdexcept>

#include "../support/seed001_track.hpp"
#include "../support/seed001_vehicle.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace raildyn {
namespace {

using testing::seed001_half_car;

int dof(const Vehicle& v, const std::string& name) {
  for (int i = 0; i < v.dofs(); ++i)
    if (v.dof_names[i] == name) return i;
  ADD_FAILURE() << "no DOF " << name;
  return 0;
}

TEST(VehicleBuilder, LeverArmSpringsCarryWeightByStatics) {
  // A rigid beam (m, J) on two ground springs at x = +a and x = −b, its weight
  // at the reference point: the front spring carries W b/(a+b), the rear W a/(a+b).
  const double m = 1000, a = 1.0, b = 3.0, k = 1e6;
  VehicleBuilder vb;
  const BodyDofs body = vb.add_body("beam", m, 500.0);
  vb.add_kelvin(Attachment{body.bounce, body.pitch, a}, Attachment{}, k, 0);
  vb.add_kelvin(Attachment{body.bounce, body.pitch, -b}, Attachment{}, k, 0);
  const Vehicle v = vb.build();
  const Eigen::VectorXd q = v.stiffness.ldlt().solve(v.load);
  const double front = k * (q[body.bounce] + a * q[body.pitch]);
  const double rear = k * (q[body.bounce] - b * q[body.pitch]);
  const double w = m * kGravity;
  EXPECT_NEAR(front, w * b / (a + b), 1e-9 * w);
  EXPECT_NEAR(rear, w * a / (a + b), 1e-9 * w);
  EXPECT_GT(q[body.pitch], 0.0);  // the front spring carries more and sinks more: nose-down, β > 0
}

TEST(HalfCar, HasTenDofsAndFourWheelsWithLeadingWheelFirst) {
  const Vehicle v = assemble_half_car(seed001_half_car());
  ASSERT_EQ(v.dofs(), 10);
  ASSERT_EQ(v.wheels.size(), 4u);
  const double off[4] = {0.0, -2.4, -18.0, -20.4};
  for (int j = 0; j < 4; ++j) {
    EXPECT_DOUBLE_EQ(v.wheels[j].offset, off[j]);
    EXPECT_EQ(v.wheels[j].contact[v.wheels[j].body_dof], 1.0);
  }
  EXPECT_DOUBLE_EQ(v.mass(dof(v, "car.beta"), dof(v, "car.beta")), 2.446e6);
  EXPECT_DOUBLE_EQ(v.mass(dof(v, "bogie2.beta"), dof(v, "bogie2.beta")), 3605);
  // Gravity on every mass, no moment.
  EXPECT_DOUBLE_EQ(v.load.sum(), (38500 + 2 * 2980 + 4 * 1350) * kGravity);
  EXPECT_EQ(v.load[dof(v, "car.beta")], 0.0);
}

TEST(HalfCar, UnitCarPitchMovesFrontSecondarySuspensionByPlusLeverArm) {
  // Deformation of the secondary element of bogie i: d = z_c + x_i β_c − z_ti,
  // x_1 = +9 m (front), x_2 = −9 m. K = Ks2 g gᵀ ⇒ K(z_t1, β_c) = −Ks2·9,
  // K(z_t2, β_c) = +Ks2·9, K(β_c, β_c) = 2·Ks2·81.
  const HalfCarSpec h = seed001_half_car();
  const Vehicle v = assemble_half_car(h);
  const int bc = dof(v, "car.beta"), t1 = dof(v, "bogie1.z"), t2 = dof(v, "bogie2.z");
  EXPECT_DOUBLE_EQ(v.stiffness(t1, bc), -h.secondary_stiffness * 9.0);
  EXPECT_DOUBLE_EQ(v.stiffness(t2, bc), h.secondary_stiffness * 9.0);
  EXPECT_DOUBLE_EQ(v.stiffness(bc, bc), 2 * h.secondary_stiffness * 81.0);
  EXPECT_DOUBLE_EQ(v.damping(t1, bc), -h.secondary_damping * 9.0);
  // Bogie pitch → primary elements at ±1.2 m: K(z_w1, β_t1) = −Ks1·1.2, K(z_w2, β_t1) = +Ks1·1.2.
  const int bt1 = dof(v, "bogie1.beta");
  EXPECT_DOUBLE_EQ(v.stiffness(dof(v, "w1.wheel"), bt1), -h.primary_stiffness * 1.2);
  EXPECT_DOUBLE_EQ(v.stiffness(dof(v, "w2.wheel"), bt1), h.primary_stiffness * 1.2);
  EXPECT_DOUBLE_EQ(v.stiffness(bt1, bt1), 2 * h.primary_stiffness * 1.44);
  // Displacement view: a unit β_c with everything else at rest compresses the
  // front secondary element by +9 (front of the car moves down) and the rear by −9.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
  q[bc] = 1.0;
  const Eigen::VectorXd f = v.stiffness * q;              // elastic forces
  EXPECT_DOUBLE_EQ(-f[t1], h.secondary_stiffness * 9.0);  // pushes the front bogie down
  EXPECT_DOUBLE_EQ(-f[t2], -h.secondary_stiffness * 9.0);
  EXPECT_TRUE(v.stiffness.isApprox(v.stiffness.transpose()));
}

TEST(HalfCar, SymmetricCarLoadsEveryWheelWithItsShareOfTheWeight) {
  // Static equilibrium on the seed-001 track: by statics each wheel carries
  // (Mc/4 + Mt/2 + Mw) g = 122.28 kN (not the paper's 110 kN, see docs/validation.md).
  CoupledModel m{
      Track(testing::seed001_track()), assemble_vehicle(testing::seed001_vehicle()), {}, {}, 100 / 3.6, 44.0};
  m.excitation.wheel.resize(4);
  m.hertz_coefficient.assign(4, zhai_hertz_coefficient(0.43));
  const CoupledState s = static_equilibrium(m, 0.0);
  const double share = (38500.0 / 4 + 2980.0 / 2 + 1350.0) * kGravity;
  EXPECT_NEAR(share, 122281.65, 0.01);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(s.force[j], share, 1e-6 * share) << "wheel " << j + 1;
  EXPECT_NEAR(s.force.sum(), (38500 + 2 * 2980 + 4 * 1350) * kGravity, 1e-6 * share);
  // Symmetric: no pitch of the car body, equal bogie deflections.
  const Vehicle& v = m.vehicle;
  EXPECT_NEAR(s.vehicle_u[dof(v, "car.beta")], 0.0, 1e-9);
  EXPECT_NEAR(s.vehicle_u[dof(v, "bogie1.z")], s.vehicle_u[dof(v, "bogie2.z")], 1e-9);
  // Primary deflection = (Mc/4 + Mt/2) g / Ks1 above the wheel's own displacement.
  const double primary =
      s.vehicle_u[dof(v, "bogie1.z")] + 1.2 * s.vehicle_u[dof(v, "bogie1.beta")] - s.vehicle_u[dof(v, "w1.wheel")];
  EXPECT_NEAR(primary, (38500.0 / 4 + 2980.0 / 2) * kGravity / 2.53e6, 1e-6);
}

TEST(HalfCar, RejectsNonPhysicalValues) {
  HalfCarSpec h = seed001_half_car();
  h.car_inertia = 0;
  EXPECT_THROW(assemble_half_car(h), raildyn::InputError);
  h = seed001_half_car();
  h.bogie_centre_distance = 2.0;
  EXPECT_THROW(assemble_half_car(h), raildyn::InputError);
  VehicleSpec v = testing::seed001_vehicle();
  v.wheels.pop_back();  // wheels that are not half_car_wheels(): the calling code's mistake
  EXPECT_THROW(assemble_vehicle(v), std::logic_error);
}

}  // namespace
}  // namespace raildyn
