#pragma once
/// @file
/// The coupled vehicle–track model that the solvers integrate: a linear
/// track, a linear vehicle, and one nonlinear Hertz contact per wheel.
///
/// Contact (docs/theory.md §2): compression of wheel j
///   δ_j = bⱼᵀ q_v − w(x_j) − r_j(x_j, s_j)     [m], displacements downwards,
/// with x_j(t) = x0 + offset_j + v t the (global) contact position, s_j = v t the rolled
/// distance and r_j the irregularity depth. P_j = C_H,j max(δ_j, 0)^{3/2} acts
/// downwards on the rail at x_j (through the rail's shape functions) and
/// upwards on the vehicle (−P_j bⱼ).

#include <Eigen/Dense>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/excitation/irregularity.hpp"
#include "raildyn/excitation/wheel_envelope.hpp"
#include "raildyn/track/rail_load.hpp"
#include "raildyn/track/track.hpp"
#include "raildyn/vehicle/vehicle.hpp"

namespace raildyn {

struct CoupledModel {
  Track track;
  Vehicle vehicle;
  Excitation excitation;
  std::vector<double> hertz_coefficient;  ///< C_H per wheel [N/m^1.5]
  double speed = 0;                       ///< [m/s]
  double start = 0;                       ///< global x of the leading wheel at t = 0 [m]
  /// Global x of the track's x = 0 [m]: 0 for a fixed track; a moving track
  /// window (simulation/window.hpp, docs/theory.md §6.2) advances it by whole bays.
  double origin = 0;
  /// [contact] law other than Hertz: the spring per wheel (contact/hertz.hpp);
  /// empty = the Hertz law with hertz_coefficient. Last, so that the
  /// positional initialisations of the members above stay valid.
  std::vector<ContactSpring> contact_springs{};
  /// How the wheels load the rail ([track] wheel_load, track/rail_load.hpp):
  /// point loads unless made from the track (assemble() does).
  RailLoadRule load_rule{};
  /// [contact] contact_filter = "wheel" (docs/theory.md §3.11): per wheel (empty,
  /// or null for a wheel without), the envelope that says where the wheel
  /// touches the rail, s*(x); the rail is loaded and read at s*, the
  /// irregularity (the envelope's depth) is taken at the centre x.
  std::vector<std::shared_ptr<const WheelEnvelope>> contact_point{};

  int wheels() const { return static_cast<int>(vehicle.wheels.size()); }
  /// Global contact position of wheel j at time t [m] (where the rail irregularity is evaluated).
  double global_x(int j, double t) const { return start + vehicle.wheels[j].offset + speed * t; }
  /// Contact position of wheel j at time t on the track, x = global x − origin [m]
  /// (with the wheel filter, where the wheel touches).
  double wheel_x(int j, double t) const { return contact_x(j, global_x(j, t)) - origin; }
  /// Global x where wheel j with its centre at global x touches the rail [m]
  /// (x itself without the wheel filter).
  double contact_x(int j, double x) const {
    return j < static_cast<int>(contact_point.size()) && contact_point[j] ? contact_point[j]->contact(x).point : x;
  }
  /// The rail wheel j runs on (VehicleWheel::rail: 0 = left or the only rail, 1 = right).
  int wheel_rail(int j) const { return vehicle.wheels[j].rail; }
  /// The rail interpolation under wheel j at time t.
  RailInterpolation wheel_point(int j, double t) const { return track.rail_at(wheel_x(j, t), wheel_rail(j)); }
  /// Wheel j's load on the rail at time t (load_rule; the point interpolation
  /// wheel_point by default).
  RailLoad wheel_load(int j, double t) const { return load_rule.at(track, wheel_x(j, t), wheel_rail(j)); }
  /// Irregularity depth under wheel j at time t [m] (rail irregularities at the global x).
  double irregularity(int j, double t) const { return excitation.depth(j, global_x(j, t), speed * t); }
};

/// Displacement, velocity and acceleration of track and vehicle, and the
/// contact state, at one time.
struct CoupledState {
  double time = 0;  ///< [s]
  Eigen::VectorXd track_u, track_v, track_a;
  Eigen::VectorXd vehicle_u, vehicle_v, vehicle_a;
  Eigen::VectorXd force;        ///< P_j [N]
  Eigen::VectorXd compression;  ///< δ_j [m] (negative: separated)
};

/// Checks that `s` has the sizes of model `m` (the start of every time
/// integrator). @throws std::logic_error naming `who` otherwise: a state of
/// another model is the calling code's mistake.
inline void check_state_sizes(const CoupledModel& m, const CoupledState& s, const char* who) {
  const Eigen::Index nt = m.track.dofs(), nv = m.vehicle.dofs(), nw = m.wheels();
  if (s.track_u.size() != nt || s.track_v.size() != nt || s.track_a.size() != nt || s.vehicle_u.size() != nv ||
      s.vehicle_v.size() != nv || s.vehicle_a.size() != nv || s.force.size() != nw || s.compression.size() != nw)
    throw std::logic_error(std::string(who) + ": the initial state does not match the model's sizes");
}

}  // namespace raildyn
