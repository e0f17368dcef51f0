// Reading the seed-001 input: vehicle.model = "zhai_half_car", the ballast
// shear coupling and contact.model = "zhai" (examples/seed001_singular_defect.toml).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

std::string seed001_text() {
  std::ifstream in(std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_singular_defect.toml", std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string error_of(const std::string& text) {
  try {
    load_case_text(text, "case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(HalfCarReader, ReadsTheSeed001Example) {
  const CaseSpec c = load_case_text(seed001_text(), "case.toml").spec;
  ASSERT_TRUE(c.vehicle.half_car.has_value());
  const HalfCarSpec& h = *c.vehicle.half_car;
  EXPECT_DOUBLE_EQ(h.car_mass, 38500);
  EXPECT_DOUBLE_EQ(h.car_inertia, 2.446e6);
  EXPECT_DOUBLE_EQ(h.bogie_inertia, 3605);
  EXPECT_DOUBLE_EQ(h.primary_damping, 1.96e5);
  EXPECT_DOUBLE_EQ(h.secondary_stiffness, 2.14e6);
  EXPECT_DOUBLE_EQ(h.bogie_centre_distance, 18);
  EXPECT_DOUBLE_EQ(h.wheelbase, 2.4);
  ASSERT_EQ(c.vehicle.wheels.size(), 4u);
  EXPECT_DOUBLE_EQ(c.vehicle.wheels[3].offset, -20.4);
  EXPECT_DOUBLE_EQ(c.track.supports.front().ballast_shear.stiffness, 7.84e7);
  EXPECT_DOUBLE_EQ(c.track.supports.front().ballast_shear.damping, 8.0e4);
  EXPECT_DOUBLE_EQ(c.track.supports.front().subgrade.stiffness, 1.13e8);
  EXPECT_DOUBLE_EQ(c.contact.zhai_wheel_radius, 0.43);
  EXPECT_DOUBLE_EQ(c.contact.coefficient, zhai_hertz_coefficient(0.43));
}

TEST(HalfCarReader, RejectsStaticLoadBecauseItFollowsFromTheMasses) {
  const std::string e =
      error_of(replace(seed001_text(), "mass = \"1350 kg\"", "mass = \"1350 kg\"\nstatic_load = \"110 kN\""));
  EXPECT_NE(e.find("vehicle.wheel.static_load"), std::string::npos) << e;
  EXPECT_NE(e.find("zhai_half_car"), std::string::npos) << e;
}

TEST(HalfCarReader, RequiresTheBodyTables) {
  const std::string e = error_of(replace(seed001_text(), "[vehicle.bogie]", "[vehicle.bogey]"));
  EXPECT_NE(e.find("bog"), std::string::npos) << e;
}

TEST(HalfCarReader, HalfCarKeysAreRejectedForOtherModels) {
  const std::string e = error_of(replace(seed001_text(), "model = \"zhai_half_car\"", "model = \"A\""));
  EXPECT_NE(e.find("zhai_half_car"), std::string::npos) << e;
}

TEST(HalfCarReader, ShearCouplingNeedsABallastMass) {
  std::string t = replace(seed001_text(), "mass = \"623 kg\"\n", "");
  t = replace(t, "[track.subgrade]", "[unused_subgrade]");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("ballast mass"), std::string::npos) << e;
}

TEST(HalfCarReader, ZhaiContactRejectsGeometryKeys) {
  const std::string e =
      error_of(replace(seed001_text(), "model = \"zhai\"", "model = \"zhai\"\nrail_transverse_radius = \"0.3 m\""));
  EXPECT_NE(e.find("contact.rail_transverse_radius"), std::string::npos) << e;
}

}  // namespace
}  // namespace raildyn
