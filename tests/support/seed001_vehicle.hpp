#pragma once
// Seed 001 (Tao & Zhang 2022, Table 1): Zhai's half car built in code (vehicle
// layer only); SPEC §2 assumptions as in seed001.hpp.

#include "raildyn/vehicle/vehicle.hpp"

namespace raildyn::testing {

inline HalfCarSpec seed001_half_car() {
  HalfCarSpec h;
  h.car_mass = 38500;
  h.car_inertia = 2.446e6;
  h.bogie_mass = 2980;
  h.bogie_inertia = 3605;
  h.wheel_mass = 1350;
  h.primary_stiffness = 2.53e6;
  h.primary_damping = 1.96e5;
  h.secondary_stiffness = 2.14e6;
  h.secondary_damping = 4.9e4;
  h.bogie_centre_distance = 18.0;
  h.wheelbase = 2.4;
  return h;
}

inline VehicleSpec seed001_vehicle(double position = 44.0) {
  VehicleSpec v;
  v.speed = 100 / 3.6;
  v.position = position;
  v.half_car = seed001_half_car();
  v.wheels = half_car_wheels(*v.half_car);
  return v;
}

}  // namespace raildyn::testing
