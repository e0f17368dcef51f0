// The vehicle given as bodies, wheelsets and connections (VehicleModelSpec),
// and models A–D and Zhai's half car as presets of it (vehicle.hpp,
// docs/theory.md §4.3).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/vehicle/vehicle.hpp"

namespace raildyn {

namespace {

/// The DOFs of a connection end (a body or a wheelset).
struct End {
  int bounce = -1, pitch = -1, roll = -1;
};

Attachment attach(const End& e, double lever, double y) { return Attachment{e.bounce, e.pitch, lever, e.roll, y}; }

bool uses_spring(const WheelsetSpec& w) {
  return w.model == WheelModel::contact_spring || (w.model == WheelModel::modal && w.contact_stiffness > 0);
}

void check_spring(const WheelsetSpec& w) {
  if (!(w.contact_stiffness > 0))
    throw InputError(fmt::format("wheel '{}': contact spring stiffness must be > 0", w.name));
  if (!(w.contact_damping >= 0)) throw InputError(fmt::format("wheel '{}': contact damping must be >= 0", w.name));
}

/// One wheel on one rail: the DOFs and order of the direct assembly of models A–C.
End add_one_rail_wheelset(VehicleBuilder& b, const WheelsetSpec& w, double offset) {
  const bool spring = uses_spring(w);
  const double carried = w.mass + (spring ? w.contact_mass : 0.0);
  double suspended = 0;
  if (!w.static_load.empty()) {
    suspended = w.static_load[0] - carried * kGravity;
    if (!(suspended >= 0))
      throw InputError(fmt::format("wheel '{}': static load {} N is less than the weight of its own masses {} N",
                                   w.name, w.static_load[0], carried * kGravity));
  }
  const int body = b.add_mass(w.name + ".wheel", w.mass, suspended);
  // The wheelset's own contact point: z = z_body (A, B) or z_r + Σ φ_k η_k (C).
  std::vector<std::pair<int, double>> point{{body, 1.0}};
  for (std::size_t k = 0; k < w.modes.size(); ++k) {
    const WheelMode& m = w.modes[k];
    if (!std::isfinite(m.shape))
      throw InputError(fmt::format("wheel '{}': mode {} shape value must be finite", w.name, k + 1));
    const int eta = b.add_modal_coordinate(fmt::format("{}.mode{}", w.name, k + 1), 2 * std::numbers::pi * m.frequency,
                                           m.damping_ratio);
    point.emplace_back(eta, m.shape);
  }
  if (spring) {
    check_spring(w);
    const int contact = b.add_mass(w.name + ".contact", w.contact_mass);
    point.emplace_back(contact, -1.0);  // d = z_point − z_contact
    b.add_kelvin(point, w.contact_stiffness, w.contact_damping);
    b.add_wheel(w.name, offset, contact, body);
  } else {
    b.add_wheel(w.name, offset, point, body);
  }
  return End{body, -1, -1};
}

/// A rigid axle on two rails: bounce z, roll φ, wheels at y = ∓s/2.
End add_two_rail_wheelset(VehicleBuilder& b, const WheelsetSpec& w, double offset, double spacing) {
  if (!(w.roll_inertia > 0 && std::isfinite(w.roll_inertia)))
    throw InputError(
        fmt::format("wheelset '{}' on two rails: roll inertia {} kg m^2 must be > 0 (the rigid axle "
                    "rolls)",
                    w.name, w.roll_inertia));
  const bool spring = uses_spring(w);
  const double cm = spring ? w.contact_mass : 0.0;
  const double y[2] = {-spacing / 2, spacing / 2};
  double force = 0, moment = 0;
  if (!w.static_load.empty()) {
    if (w.static_load.size() != 2) throw std::logic_error("two-rail wheelset: static_load needs two values");
    for (int j = 0; j < 2; ++j) {
      const double own = (w.mass / 2 + cm) * kGravity;
      if (!(w.static_load[j] >= own))
        throw InputError(
            fmt::format("wheelset '{}': static load {} N of the {} wheel is less than the weight of "
                        "its own masses {} N (half the wheelset and the contact mass)",
                        w.name, w.static_load[j], j == 0 ? "left" : "right", own));
      force += w.static_load[j] - cm * kGravity;  // carried by the axle from the suspension (+ its weight)
      moment += (w.static_load[j] - cm * kGravity) * y[j];
    }
    force -= w.mass * kGravity;
  }
  const int z = b.add_mass(w.name + ".wheel", w.mass, force);
  const int phi = b.add_rotation(w.name + ".roll", w.roll_inertia, moment);
  std::vector<std::pair<int, double>> point[2] = {{{z, 1.0}, {phi, y[0]}}, {{z, 1.0}, {phi, y[1]}}};
  for (std::size_t k = 0; k < w.modes.size(); ++k) {
    const WheelMode& m = w.modes[k];
    const double left = m.sided ? m.shape : m.shape / std::numbers::sqrt2;
    const double right = m.sided ? m.shape_right : m.shape / std::numbers::sqrt2;
    if (!std::isfinite(left) || !std::isfinite(right))
      throw InputError(fmt::format("wheelset '{}': mode {} shape values must be finite", w.name, k + 1));
    const int eta = b.add_modal_coordinate(fmt::format("{}.mode{}", w.name, k + 1), 2 * std::numbers::pi * m.frequency,
                                           m.damping_ratio);
    point[0].emplace_back(eta, left);
    point[1].emplace_back(eta, right);
  }
  if (spring) check_spring(w);
  for (int j = 0; j < 2; ++j) {
    const std::string name = w.name + (j == 0 ? "_left" : "_right");
    if (spring) {
      const int contact = b.add_mass(name + ".contact", w.contact_mass);
      point[j].emplace_back(contact, -1.0);
      b.add_kelvin(point[j], w.contact_stiffness, w.contact_damping);
      b.add_wheel(name, offset, {{contact, 1.0}}, z, j);
    } else {
      b.add_wheel(name, offset, point[j], z, j);
    }
    b.set_wheel_body_point({{z, 1.0}, {phi, y[j]}});
  }
  return End{z, -1, phi};
}

}  // namespace

Vehicle build_vehicle(const VehicleModelSpec& m) {
  if (m.rails != 1 && m.rails != 2) throw InputError(fmt::format("vehicle: rails = {} must be 1 or 2", m.rails));
  const bool two = m.rails == 2;
  if (two && !(m.rail_seat_spacing > 0 && std::isfinite(m.rail_seat_spacing)))
    throw InputError(fmt::format("vehicle on two rails: the rail seat spacing {} m must be > 0", m.rail_seat_spacing));
  if (m.wheelsets.empty()) throw InputError("the vehicle needs at least one wheel");
  VehicleBuilder b;
  std::map<std::string, End> ends;
  auto add_name = [&](const std::string& name, const End& e) {
    if (name.empty() || name == "ground") throw InputError(fmt::format("vehicle: invalid body name '{}'", name));
    if (!ends.emplace(name, e).second) throw InputError(fmt::format("vehicle: the name '{}' is used twice", name));
  };
  for (const BodySpec& body : m.bodies) {
    if (!(body.pitch_inertia >= 0) || !(body.roll_inertia >= 0))
      throw InputError(fmt::format("vehicle body '{}': inertias must be >= 0 (0: no such DOF)", body.name));
    End e;
    if (body.pitch_inertia > 0) {
      const BodyDofs d = b.add_body(body.name, body.mass, body.pitch_inertia);
      e.bounce = d.bounce;
      e.pitch = d.pitch;
    } else {
      e.bounce = b.add_mass(body.name + ".z", body.mass);
    }
    if (body.roll_inertia > 0) {
      if (!two) throw InputError(fmt::format("vehicle body '{}': a roll inertia is only used on two rails", body.name));
      e.roll = b.add_rotation(body.name + ".phi", body.roll_inertia);
    }
    add_name(body.name, e);
  }
  double lead = m.wheelsets.front().x;
  for (const WheelsetSpec& w : m.wheelsets) lead = std::max(lead, w.x);
  const double ref = m.reference_x ? *m.reference_x : lead;
  for (const WheelsetSpec& w : m.wheelsets) {
    if (w.model != WheelModel::modal && !w.modes.empty())
      throw InputError(fmt::format("wheel '{}': modes are only used by wheel model C (modal)", w.name));
    const double offset = w.x - ref;
    if (offset > 0)
      throw InputError(fmt::format("wheel '{}': offset {} m must be <= 0 (behind the leading wheel)", w.name, offset));
    if (!w.static_load.empty() && w.static_load.size() != static_cast<std::size_t>(m.rails))
      throw std::logic_error("wheelset: static_load needs one value per rail");
    add_name(w.name,
             two ? add_two_rail_wheelset(b, w, offset, m.rail_seat_spacing) : add_one_rail_wheelset(b, w, offset));
  }
  for (const ConnectionSpec& c : m.connections) {
    const auto from = ends.find(c.from);
    if (from == ends.end()) throw InputError(fmt::format("vehicle connection: unknown body or wheelset '{}'", c.from));
    End to;
    if (!c.to.empty() && c.to != "ground") {
      const auto it = ends.find(c.to);
      if (it == ends.end()) throw InputError(fmt::format("vehicle connection: unknown body or wheelset '{}'", c.to));
      if (c.to == c.from) throw InputError(fmt::format("vehicle connection: '{}' connected to itself", c.from));
      to = it->second;
    }
    if (!two && c.y != 0) throw InputError("vehicle connection: a lateral position y is only used on two rails");
    b.add_kelvin(attach(from->second, c.lever_from, c.y), attach(to, c.lever_to, c.y), c.stiffness, c.damping);
  }
  return b.build();
}

VehicleModelSpec preset_model(const std::vector<WheelSpec>& wheels, int rails, double spacing, double roll_inertia) {
  VehicleModelSpec m;
  m.rails = rails;
  m.rail_seat_spacing = spacing;
  m.reference_x = 0.0;
  for (const WheelSpec& w : wheels) {
    WheelsetSpec s;
    s.name = w.name;
    s.x = w.offset;
    s.model = w.model;
    s.mass = w.mass;
    s.roll_inertia = roll_inertia;
    s.modes = w.modes;
    s.contact_mass = w.contact_mass;
    s.contact_stiffness = w.contact_stiffness;
    s.contact_damping = w.contact_damping;
    s.static_load.assign(static_cast<std::size_t>(rails), w.static_load);
    m.wheelsets.push_back(std::move(s));
  }
  return m;
}

std::vector<WheelSpec> model_wheels(const VehicleModelSpec& m, const std::vector<double>& loads) {
  std::vector<WheelSpec> out;
  double lead = m.wheelsets.empty() ? 0.0 : m.wheelsets.front().x;
  for (const WheelsetSpec& w : m.wheelsets) lead = std::max(lead, w.x);
  const double ref = m.reference_x ? *m.reference_x : lead;
  for (const WheelsetSpec& w : m.wheelsets)
    for (int j = 0; j < m.rails; ++j) {
      WheelSpec s;
      s.name = m.rails == 1 ? w.name : w.name + (j == 0 ? "_left" : "_right");
      s.offset = w.x - ref;
      s.model = w.model;
      s.mass = w.mass;
      s.contact_mass = w.contact_mass;
      s.contact_stiffness = w.contact_stiffness;
      s.contact_damping = w.contact_damping;
      s.modes = w.modes;
      s.rail = j;
      s.static_load = out.size() < loads.size() ? loads[out.size()] : 0.0;
      out.push_back(std::move(s));
    }
  if (loads.size() != out.size()) throw std::logic_error("model_wheels: one load per wheel expected");
  return out;
}

std::vector<double> static_contact_forces(const Vehicle& v) {
  const int n = v.dofs(), nw = static_cast<int>(v.wheels.size());
  // [K sB; sBᵀ 0] [q; P/s] = [f; 0], scaled by s = max |K_ii| so that the
  // pivots of both blocks are of the same order.
  double s = 0;
  for (int i = 0; i < n; ++i) s = std::max(s, std::abs(v.stiffness(i, i)));
  if (!(s > 0)) s = 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + nw, n + nw);
  a.topLeftCorner(n, n) = v.stiffness;
  for (int j = 0; j < nw; ++j) {
    a.block(0, n + j, n, 1) = s * v.wheels[j].contact;
    a.block(n + j, 0, 1, n) = s * v.wheels[j].contact.transpose();
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + nw);
  rhs.head(n) = v.load;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (lu.rank() < n + nw)
    throw InputError(
        "vehicle: the static equilibrium on rigid rails is not determined (a body is not connected to a wheelset "
        "or the ground, or two wheels are rigidly tied)");
  const Eigen::VectorXd x = lu.solve(rhs);
  std::vector<double> p(static_cast<std::size_t>(nw));
  for (int j = 0; j < nw; ++j) {
    p[static_cast<std::size_t>(j)] = s * x[n + j];
    if (!(p[static_cast<std::size_t>(j)] > 0))
      throw InputError(fmt::format("vehicle: wheel '{}' would lift off the rail at rest (static contact force {} N)",
                                   v.wheels[j].name, p[static_cast<std::size_t>(j)]));
  }
  return p;
}

VehicleModelSpec half_car_model(const HalfCarSpec& c, int rails, double spacing) {
  const double lc = c.bogie_centre_distance / 2, lt = c.wheelbase / 2;
  const bool two = rails == 2;
  VehicleModelSpec m;
  m.rails = rails;
  m.rail_seat_spacing = spacing;
  m.reference_x = 0.0;
  m.bodies = {BodySpec{"car", c.car_mass, c.car_inertia, two ? c.car_roll_inertia : 0.0, -lc - lt},
              BodySpec{"bogie1", c.bogie_mass, c.bogie_inertia, two ? c.bogie_roll_inertia : 0.0, -lt},
              BodySpec{"bogie2", c.bogie_mass, c.bogie_inertia, two ? c.bogie_roll_inertia : 0.0, -2 * lc - lt}};
  const std::vector<WheelSpec> ws = half_car_wheels(c);
  for (const WheelSpec& w : ws) {
    WheelsetSpec s;
    s.name = w.name;
    s.x = w.offset;
    s.mass = c.wheel_mass;
    s.roll_inertia = two ? c.wheelset_roll_inertia : 0.0;
    m.wheelsets.push_back(std::move(s));
  }
  // Lever arms: bogie 1 ahead of the car centre (+lc), bogie 2 behind (−lc);
  // in each bogie the leading wheel at +lt, the trailing one at −lt. Two
  // rails: one element on each side (left first).
  const std::vector<double> ys =
      two ? std::vector<double>{-c.secondary_spacing / 2, c.secondary_spacing / 2} : std::vector<double>{0.0};
  const std::vector<double> yp =
      two ? std::vector<double>{-c.primary_spacing / 2, c.primary_spacing / 2} : std::vector<double>{0.0};
  for (int i = 0; i < 2; ++i)
    for (double y : ys)
      m.connections.push_back(ConnectionSpec{"car", i == 0 ? "bogie1" : "bogie2", i == 0 ? lc : -lc, 0.0, y,
                                             c.secondary_stiffness, c.secondary_damping});
  for (int j = 0; j < 4; ++j)
    for (double y : yp)
      m.connections.push_back(ConnectionSpec{j / 2 == 0 ? "bogie1" : "bogie2", ws[static_cast<std::size_t>(j)].name,
                                             j % 2 == 0 ? lt : -lt, 0.0, y, c.primary_stiffness, c.primary_damping});
  return m;
}

}  // namespace raildyn
