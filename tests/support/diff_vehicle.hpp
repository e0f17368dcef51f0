#pragma once
// The seed-002 (Nielsen 2008, DIFF) vehicle B's wheel built in code (vehicle layer only).

#include <string>

#include "raildyn/vehicle/vehicle.hpp"

namespace raildyn::testing {

inline WheelSpec diff_wheel_b(const std::string& name = "w1", double offset = 0) {
  WheelSpec w;
  w.name = name;
  w.offset = offset;
  w.model = WheelModel::contact_spring;
  w.mass = 1135.0 / 2;
  w.static_load = 66.2e3;
  w.contact_mass = 3.0;
  w.contact_stiffness = 3500e6;
  w.contact_damping = 155e3;
  return w;
}

}  // namespace raildyn::testing
