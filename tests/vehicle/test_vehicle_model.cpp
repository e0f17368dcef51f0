// The vehicle as bodies, wheelsets and connections (vehicle.hpp,
// docs/theory.md §4.3): the presets A–D and Zhai's half car through the
// generic builder give the matrices of the direct assembly; a rigid-axle
// wheelset on two rails against its closed forms (symmetric = the one-rail
// wheel of half the mass, antisymmetric = the roll inertia); static contact
// forces on rigid rails.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "raildyn/core/error.hpp"
#include "raildyn/vehicle/vehicle.hpp"

#include "../support/seed001_vehicle.hpp"

namespace raildyn {
namespace {

// --- The direct assembly of main at 6902713, kept here as the reference ---
Vehicle reference_one_rail(const std::vector<WheelSpec>& wheels) {
  VehicleBuilder b;
  for (const WheelSpec& w : wheels) {
    const bool spring =
        w.model == WheelModel::contact_spring || (w.model == WheelModel::modal && w.contact_stiffness > 0);
    const double carried = w.mass + (spring ? w.contact_mass : 0.0);
    const double suspended = w.static_load - carried * kGravity;
    const int body = b.add_mass(w.name + ".wheel", w.mass, suspended);
    std::vector<std::pair<int, double>> point{{body, 1.0}};
    for (std::size_t k = 0; k < w.modes.size(); ++k) {
      const WheelMode& m = w.modes[k];
      const int eta = b.add_modal_coordinate(w.name + ".mode" + std::to_string(k + 1),
                                             2 * std::numbers::pi * m.frequency, m.damping_ratio);
      point.emplace_back(eta, m.shape);
    }
    if (spring) {
      const int contact = b.add_mass(w.name + ".contact", w.contact_mass);
      point.emplace_back(contact, -1.0);
      b.add_kelvin(point, w.contact_stiffness, w.contact_damping);
      b.add_wheel(w.name, w.offset, contact, body);
    } else {
      b.add_wheel(w.name, w.offset, point, body);
    }
  }
  return b.build();
}

Vehicle reference_half_car(const HalfCarSpec& c) {
  const double lc = c.bogie_centre_distance / 2, lt = c.wheelbase / 2;
  VehicleBuilder b;
  const BodyDofs car = b.add_body("car", c.car_mass, c.car_inertia);
  const BodyDofs bogie[2] = {b.add_body("bogie1", c.bogie_mass, c.bogie_inertia),
                             b.add_body("bogie2", c.bogie_mass, c.bogie_inertia)};
  for (int i = 0; i < 2; ++i)
    b.add_kelvin(Attachment{car.bounce, car.pitch, i == 0 ? lc : -lc, -1, 0.0},
                 Attachment{bogie[i].bounce, bogie[i].pitch, 0.0, -1, 0.0}, c.secondary_stiffness, c.secondary_damping);
  const std::vector<WheelSpec> ws = half_car_wheels(c);
  for (int j = 0; j < 4; ++j) {
    const int w = b.add_mass(ws[j].name + ".wheel", c.wheel_mass);
    b.add_kelvin(Attachment{bogie[j / 2].bounce, bogie[j / 2].pitch, j % 2 == 0 ? lt : -lt, -1, 0.0},
                 Attachment{w, -1, 0.0, -1, 0.0}, c.primary_stiffness, c.primary_damping);
    b.add_wheel(ws[j].name, ws[j].offset, w, w);
  }
  return b.build();
}

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

/// M, C, K, load and the wheels agree to 1e-12 (relative to each matrix's largest entry).
void expect_same(const Vehicle& a, const Vehicle& b) {
  ASSERT_EQ(a.dofs(), b.dofs());
  EXPECT_EQ(a.dof_names, b.dof_names);
  EXPECT_LE(rel_diff(a.mass, b.mass), 1e-12);
  EXPECT_LE(rel_diff(a.damping, b.damping), 1e-12);
  EXPECT_LE(rel_diff(a.stiffness, b.stiffness), 1e-12);
  EXPECT_LE(rel_diff(a.load, b.load), 1e-12);
  ASSERT_EQ(a.wheels.size(), b.wheels.size());
  for (std::size_t j = 0; j < a.wheels.size(); ++j) {
    EXPECT_EQ(a.wheels[j].name, b.wheels[j].name);
    EXPECT_EQ(a.wheels[j].offset, b.wheels[j].offset);
    EXPECT_EQ(a.wheels[j].body_dof, b.wheels[j].body_dof);
    EXPECT_EQ(a.wheels[j].rail, b.wheels[j].rail);
    EXPECT_LE(rel_diff(a.wheels[j].contact, b.wheels[j].contact), 1e-12);
    EXPECT_EQ(a.wheels[j].body_point, b.wheels[j].body_point);
  }
}

WheelSpec wheel_a(double mass = 600, double load = 80e3) {
  WheelSpec w;
  w.name = "w1";
  w.mass = mass;
  w.static_load = load;
  return w;
}

WheelSpec wheel_b(double mass = 600, double load = 80e3) {
  WheelSpec w = wheel_a(mass, load);
  w.model = WheelModel::contact_spring;
  w.contact_mass = 3;
  w.contact_stiffness = 5e9;
  w.contact_damping = 2e3;
  return w;
}

WheelSpec wheel_c(bool spring) {
  WheelSpec w = wheel_a(500, 75e3);
  w.model = WheelModel::modal;
  w.modes = {{100, 0.02, 0.015}, {700, 0.01, 0.02}};
  if (spring) {
    w.contact_mass = 2;
    w.contact_stiffness = 4e9;
    w.contact_damping = 1e3;
  }
  return w;
}

TEST(VehicleModel, PresetsAThroughDGiveTheDirectAssembly) {
  for (const WheelSpec& w : {wheel_a(), wheel_b(), wheel_c(false), wheel_c(true)}) {
    VehicleSpec spec;
    spec.speed = 30;
    spec.wheels = {w};
    expect_same(assemble_vehicle(spec), reference_one_rail(spec.wheels));
  }
  // Model D: two wheelsets of model B, 2.5 m apart, different static loads.
  WheelSpec w2 = wheel_b(600, 90e3);
  w2.name = "w2";
  w2.offset = -2.5;
  VehicleSpec d;
  d.speed = 30;
  d.wheels = {wheel_b(), w2};
  expect_same(assemble_vehicle(d), reference_one_rail(d.wheels));
}

TEST(VehicleModel, HalfCarPresetGivesTheDirectAssembly) {
  expect_same(assemble_half_car(testing::seed001_half_car()), reference_half_car(testing::seed001_half_car()));
}

TEST(VehicleModel, StaticContactForcesOfTheHalfCarAreItsStatics) {
  const Vehicle v = assemble_half_car(testing::seed001_half_car());
  const std::vector<double> p = static_contact_forces(v);
  const double expected = (38500.0 / 4 + 2980.0 / 2 + 1350) * kGravity;
  ASSERT_EQ(p.size(), 4u);
  for (double pj : p) EXPECT_NEAR(pj, expected, 1e-9 * expected);
}

VehicleModelSpec two_rail_wheelset(WheelModel model, double mass, double roll_inertia, double wl, double wr) {
  VehicleModelSpec m;
  m.rails = 2;
  m.rail_seat_spacing = 1.5;
  WheelsetSpec w;
  w.name = "w1";
  w.model = model;
  w.mass = mass;
  w.roll_inertia = roll_inertia;
  if (model == WheelModel::contact_spring) {
    w.contact_mass = 3;
    w.contact_stiffness = 5e9;
    w.contact_damping = 2e3;
  }
  w.static_load = {wl, wr};
  m.wheelsets = {w};
  return m;
}

TEST(VehicleModel, TwoRailRigidAxleMatchesItsClosedForms) {
  const double mass = 1200, j = 600, half = 0.75;
  const Vehicle v = build_vehicle(two_rail_wheelset(WheelModel::rigid, mass, j, 80e3, 80e3));
  ASSERT_EQ(v.wheels.size(), 2u);
  EXPECT_EQ(v.wheels[0].name, "w1_left");
  EXPECT_EQ(v.wheels[1].name, "w1_right");
  EXPECT_EQ(v.wheels[0].rail, 0);
  EXPECT_EQ(v.wheels[1].rail, 1);
  EXPECT_EQ(v.dof_names, (std::vector<std::string>{"w1.wheel", "w1.roll"}));
  // z_c = z ∓ (s/2) φ.
  EXPECT_DOUBLE_EQ(v.wheels[0].contact[1], -half);
  EXPECT_DOUBLE_EQ(v.wheels[1].contact[1], half);
  // The wheel displacement reported per side: z ∓ (s/2) φ.
  EXPECT_EQ(v.wheels[0].body_point, (Eigen::VectorXd(2) << 1.0, -half).finished());
  EXPECT_EQ(v.wheels[1].body_point, (Eigen::VectorXd(2) << 1.0, half).finished());
  for (double f : {10.0, 100.0, 1000.0}) {
    const double w = 2 * std::numbers::pi * f;
    const Eigen::MatrixXcd g = wheel_receptance(v, w);
    const double sym = -1 / (w * w) * (1 / mass);                     // (G_LL + G_LR) / 2
    const double anti = -1 / (w * w) * (half * half / j);             // (G_LL − G_LR) / 2
    const double g_ll = -1 / (w * w) * (1 / mass + half * half / j);  // direct
    EXPECT_NEAR(g(0, 0).real(), g_ll, 1e-12 * std::abs(g_ll));
    EXPECT_NEAR(g(1, 1).real(), g_ll, 1e-12 * std::abs(g_ll));
    EXPECT_NEAR((g(0, 0) + g(0, 1)).real() / 2, sym, 1e-12 * std::abs(sym));
    EXPECT_NEAR((g(0, 0) - g(0, 1)).real() / 2, anti, 1e-12 * std::abs(anti));
    // The symmetric part is the one-rail wheel of mass M/2: G_LL + G_LR = −1/((M/2) ω²).
    VehicleSpec one;
    one.speed = 30;
    one.wheels = {wheel_a(mass / 2, 80e3)};
    const std::complex<double> g1 = wheel_receptance(assemble_vehicle(one), w)(0, 0);
    EXPECT_NEAR(std::abs(g(0, 0) + g(0, 1) - g1), 0.0, 1e-12 * std::abs(g1));
  }
}

TEST(VehicleModel, TwoRailModelBSymmetricPartIsTheOneRailWheelOfHalfTheMass) {
  const double mass = 1200;
  const Vehicle v = build_vehicle(two_rail_wheelset(WheelModel::contact_spring, mass, 600, 80e3, 80e3));
  EXPECT_EQ(v.dof_names, (std::vector<std::string>{"w1.wheel", "w1.roll", "w1_left.contact", "w1_right.contact"}));
  VehicleSpec one;
  one.speed = 30;
  one.wheels = {wheel_b(mass / 2, 80e3)};
  const Vehicle v1 = assemble_vehicle(one);
  for (double f : {20.0, 300.0, 2000.0, 6000.0}) {
    const double w = 2 * std::numbers::pi * f;
    const Eigen::MatrixXcd g = wheel_receptance(v, w);
    const std::complex<double> g1 = wheel_receptance(v1, w)(0, 0);
    EXPECT_LE(std::abs(g(0, 0) + g(0, 1) - g1), 1e-12 * std::abs(g1)) << f << " Hz";
    EXPECT_LE(std::abs(g(1, 1) + g(1, 0) - g1), 1e-12 * std::abs(g1)) << f << " Hz";
  }
}

TEST(VehicleModel, TwoRailModalWheelsetSymmetricDefaultIsTheOneRailWheelset) {
  // A one-rail modes file (half the wheelset, shape φ) on two rails: mass 2 m_r,
  // φ_L = φ_R = φ/√2; the symmetric part reproduces the one-rail model C.
  const WheelSpec c = wheel_c(true);
  VehicleModelSpec m = two_rail_wheelset(WheelModel::modal, 2 * c.mass, 300, 75e3, 75e3);
  m.wheelsets[0].modes = c.modes;
  m.wheelsets[0].contact_mass = c.contact_mass;
  m.wheelsets[0].contact_stiffness = c.contact_stiffness;
  m.wheelsets[0].contact_damping = c.contact_damping;
  const Vehicle v = build_vehicle(m);
  VehicleSpec one;
  one.speed = 30;
  one.wheels = {c};
  const Vehicle v1 = assemble_vehicle(one);
  for (double f : {30.0, 150.0, 705.0, 3000.0}) {
    const double w = 2 * std::numbers::pi * f;
    const Eigen::MatrixXcd g = wheel_receptance(v, w);
    const std::complex<double> g1 = wheel_receptance(v1, w)(0, 0);
    EXPECT_LE(std::abs(g(0, 0) + g(0, 1) - g1), 1e-12 * std::abs(g1)) << f << " Hz";
  }
}

TEST(VehicleModel, TwoRailSidedModesEnterTheirOwnSide) {
  // An antisymmetric mode (φ_L = −φ_R = a) is seen only by the antisymmetric
  // part: (G_LL − G_LR)/2 = −(s/2)²/(J ω²) + a²/(ω_k² − ω² + 2iζ ω_k ω), and
  // the symmetric part stays −1/(M ω²).
  const double mass = 1200, j = 600, half = 0.75, a = 0.02, fk = 300, zeta = 0.02;
  VehicleModelSpec m = two_rail_wheelset(WheelModel::modal, mass, j, 80e3, 80e3);
  WheelMode mode;
  mode.frequency = fk;
  mode.damping_ratio = zeta;
  mode.sided = true;
  mode.shape = a;
  mode.shape_right = -a;
  m.wheelsets[0].modes = {mode};
  const Vehicle v = build_vehicle(m);
  const double wk = 2 * std::numbers::pi * fk;
  for (double f : {50.0, 290.0, 1500.0}) {
    const double w = 2 * std::numbers::pi * f;
    const Eigen::MatrixXcd g = wheel_receptance(v, w);
    const std::complex<double> anti =
        -half * half / (j * w * w) + a * a / std::complex<double>(wk * wk - w * w, 2 * zeta * wk * w);
    const double sym = -1 / (mass * w * w);
    EXPECT_LE(std::abs((g(0, 0) - g(0, 1)) / 2.0 - anti), 1e-12 * std::abs(anti)) << f << " Hz";
    EXPECT_LE(std::abs((g(0, 0) + g(0, 1)) / 2.0 - sym), 1e-12 * std::abs(sym)) << f << " Hz";
  }
}

TEST(VehicleModel, TwoRailStaticLoadsPerWheelAreTheContactForces) {
  // W_L = 70 kN, W_R = 90 kN on a model B wheelset: the constant load makes
  // the static contact forces exactly W_L and W_R (bounce 160 kN in all).
  const Vehicle v = build_vehicle(two_rail_wheelset(WheelModel::contact_spring, 1200, 600, 70e3, 90e3));
  const std::vector<double> p = static_contact_forces(v);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], 70e3, 1e-9 * 70e3);
  EXPECT_NEAR(p[1], 90e3, 1e-9 * 90e3);
  // Symmetric: the wheelset carries 2W.
  const Vehicle s = build_vehicle(two_rail_wheelset(WheelModel::rigid, 1200, 600, 80e3, 80e3));
  const std::vector<double> ps = static_contact_forces(s);
  EXPECT_NEAR(ps[0] + ps[1], 160e3, 1e-9 * 160e3);
  EXPECT_NEAR(s.load[0], 160e3, 1e-9 * 160e3);  // M g + (2W − M g)
  EXPECT_EQ(s.load[1], 0.0);                    // no roll moment
}

TEST(VehicleModel, TwoRailHalfCarSymmetricPartIsTheOneRailHalfCar) {
  // Whole bodies (twice the one-rail masses and inertias) on two rails with
  // one primary element per axle box and one secondary per bogie side: the
  // symmetric receptances (G_iL,jL + G_iL,jR) are those of the one-rail car.
  HalfCarSpec one = testing::seed001_half_car();
  HalfCarSpec two = one;
  two.car_mass *= 2;
  two.car_inertia *= 2;
  two.bogie_mass *= 2;
  two.bogie_inertia *= 2;
  two.wheel_mass *= 2;
  two.car_roll_inertia = 1e5;
  two.bogie_roll_inertia = 2e3;
  two.wheelset_roll_inertia = 900;
  two.primary_spacing = 2.0;
  two.secondary_spacing = 2.2;
  const Vehicle v1 = assemble_half_car(one);
  const Vehicle v2 = build_vehicle(half_car_model(two, 2, 1.5));
  ASSERT_EQ(v2.wheels.size(), 8u);
  EXPECT_EQ(v2.wheels[0].name, "w1_left");
  EXPECT_EQ(v2.wheels[7].name, "w4_right");
  for (double f : {0.8, 5.0, 60.0, 500.0}) {
    const double w = 2 * std::numbers::pi * f;
    const Eigen::MatrixXcd g1 = wheel_receptance(v1, w);
    const Eigen::MatrixXcd g2 = wheel_receptance(v2, w);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const std::complex<double> sym = g2(2 * i, 2 * j) + g2(2 * i, 2 * j + 1);
        EXPECT_LE(std::abs(sym - g1(i, j)), 1e-9 * std::abs(g1(i, i))) << f << " Hz, " << i << j;
      }
  }
  const std::vector<double> p = static_contact_forces(v2);
  const double expected = (38500.0 / 4 + 2980.0 / 2 + 1350) * kGravity;
  for (double pj : p) EXPECT_NEAR(pj, expected, 1e-9 * expected);
}

TEST(VehicleModel, QuarterCarUnderABodyCarriesTheBodyWeight) {
  // ROSE/TRACK-style: one wheel under a body of 10 t through a primary spring.
  VehicleModelSpec m;
  m.bodies = {BodySpec{"bogie", 10000, 0, 0, 0}};
  WheelsetSpec w;
  w.name = "w1";
  w.mass = 800;
  m.wheelsets = {w};
  m.connections = {ConnectionSpec{"bogie", "w1", 0, 0, 0, 1e6, 1e4}};
  const Vehicle v = build_vehicle(m);
  const std::vector<double> p = static_contact_forces(v);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0], 10800 * kGravity, 1e-9 * 10800 * kGravity);
  // The two-mass receptance G = (k* − ω² M_b) / [(k* − ω² M_b)(k* − ω² m_w) − k*²], k* = k + iωc.
  const double k = 1e6, mb = 10000, mw = 800, om = 2 * std::numbers::pi * 50;
  const std::complex<double> kc(k, om * 1e4);
  const std::complex<double> ref = (kc - om * om * mb) / ((kc - om * om * mw) * (kc - om * om * mb) - kc * kc);
  EXPECT_LE(std::abs(wheel_receptance(v, om)(0, 0) - ref), 1e-12 * std::abs(ref));
}

TEST(VehicleModel, BadDescriptionsThrowInputError) {
  // A two-rail wheelset without its roll inertia.
  try {
    build_vehicle(two_rail_wheelset(WheelModel::rigid, 1200, 0, 80e3, 80e3));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("roll inertia"), std::string::npos) << e.what();
  }
  // A connection to an unknown body.
  VehicleModelSpec m;
  m.bodies = {BodySpec{"bogie", 10000, 0, 0, 0}};
  WheelsetSpec w;
  w.name = "w1";
  w.mass = 800;
  m.wheelsets = {w};
  m.connections = {ConnectionSpec{"bogie", "w2", 0, 0, 0, 1e6, 0}};
  try {
    build_vehicle(m);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown body or wheelset 'w2'"), std::string::npos) << e.what();
  }
  // A body not connected to anything: the statics on rigid rails are undetermined.
  m.connections.clear();
  m.wheelsets[0].static_load = {};
  EXPECT_THROW(static_contact_forces(build_vehicle(m)), InputError);
  // A roll inertia on one rail.
  m.bodies[0].roll_inertia = 100;
  EXPECT_THROW(build_vehicle(m), InputError);
}

}  // namespace
}  // namespace raildyn
