// Static equilibrium of the coupled model before the run.
#include <gtest/gtest.h>

#include "../support/cases.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace raildyn {
namespace {

TEST(StaticEquilibrium, ContactForceIsTheStaticLoadAndCompressionIsHertz) {
  CaseSpec c = testing::diff_case(27.0, 0.1);
  for (WheelModel m : {WheelModel::rigid, WheelModel::contact_spring}) {
    c.vehicle.wheels[0].model = m;
    const CoupledModel model = assemble(c);
    const CoupledState s = static_equilibrium(model);
    EXPECT_NEAR(s.force[0], 66.2e3, 1e-9 * 66.2e3);
    EXPECT_NEAR(s.compression[0], std::pow(66.2e3 / 9.3e10, 2.0 / 3.0), 1e-12);
    // The vehicle is in equilibrium: K q + B P = f.
    const Eigen::VectorXd r =
        model.vehicle.stiffness * s.vehicle_u + model.vehicle.wheels[0].contact * s.force[0] - model.vehicle.load;
    EXPECT_LT(r.norm(), 1e-6);
  }
}

TEST(StaticEquilibrium, BogieWheelsCarryTheirOwnLoads) {
  CaseSpec c = testing::diff_case(27.0, 0.1);
  c.vehicle.position = 25.0;
  c.vehicle.wheels = {testing::diff_wheel_b("w1", 0.0), testing::diff_wheel_b("w2", -2.9)};
  c.vehicle.wheels[1].static_load = 70e3;
  const CoupledState s = static_equilibrium(assemble(c));
  EXPECT_NEAR(s.force[0], 66.2e3, 1e-6);
  EXPECT_NEAR(s.force[1], 70e3, 1e-6);
}

TEST(StaticEquilibrium, IncludesTheIrregularityUnderTheWheel) {
  // A wheel starting inside a dip still carries its load; the rail/wheel
  // settle by the dip depth (the contact compression is unchanged).
  CaseSpec c = testing::diff_case(27.0, 0.1);
  const CoupledState flat = static_equilibrium(assemble(c));
  c.irregularities = {CosineDipSpec{0.2e-3, 0.1, 19.95}};  // x = 20 m is the dip bottom
  const CoupledState dip = static_equilibrium(assemble(c));
  EXPECT_NEAR(dip.force[0], 66.2e3, 1e-6);
  EXPECT_NEAR(dip.vehicle_u[0] - flat.vehicle_u[0], 0.2e-3, 1e-12);
}

}  // namespace
}  // namespace raildyn
