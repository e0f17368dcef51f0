#include "raildyn/vehicle/vehicle.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace raildyn {

int VehicleBuilder::add_mass(const std::string& name, double mass, double extra_force) {
  if (!(mass > 0)) throw InputError(fmt::format("vehicle mass '{}' = {} kg must be > 0", name, mass));
  names_.push_back(name);
  mass_.push_back(mass);
  force_.push_back(mass * kGravity + extra_force);
  return static_cast<int>(mass_.size()) - 1;
}

BodyDofs VehicleBuilder::add_body(const std::string& name, double mass, double inertia, double extra_force) {
  if (!(inertia > 0))
    throw InputError(fmt::format("vehicle body '{}': pitch inertia {} kg m^2 must be > 0", name, inertia));
  BodyDofs d;
  d.bounce = add_mass(name + ".z", mass, extra_force);
  names_.push_back(name + ".beta");
  mass_.push_back(inertia);
  force_.push_back(0.0);  // gravity acts at the centre of mass: no moment
  d.pitch = static_cast<int>(mass_.size()) - 1;
  return d;
}

int VehicleBuilder::add_rotation(const std::string& name, double inertia, double extra_moment) {
  if (!(inertia > 0 && std::isfinite(inertia)))
    throw InputError(fmt::format("vehicle rotation '{}': inertia {} kg m^2 must be > 0", name, inertia));
  names_.push_back(name);
  mass_.push_back(inertia);
  force_.push_back(extra_moment);
  return static_cast<int>(mass_.size()) - 1;
}

void VehicleBuilder::add_load(int dof, double load) {
  if (dof < 0 || dof >= static_cast<int>(mass_.size()) || !std::isfinite(load))
    throw std::logic_error("vehicle load: invalid DOF or value");
  force_[static_cast<std::size_t>(dof)] += load;
}

void VehicleBuilder::add_kelvin(int a, int b, double k, double c) {
  add_kelvin(Attachment{a, -1, 0.0, -1, 0.0}, Attachment{b, -1, 0.0, -1, 0.0}, k, c);
}

void VehicleBuilder::add_kelvin(const Attachment& a, const Attachment& b, double k, double c) {
  if (!(k >= 0 && c >= 0)) throw InputError("vehicle spring and damper values must be >= 0");
  if (a.bounce < 0) throw std::logic_error("vehicle suspension element: the first end must be a body, not ground");
  Spring s{{}, k, c};
  s.g.emplace_back(a.bounce, 1.0);
  if (a.pitch >= 0 && a.lever != 0) s.g.emplace_back(a.pitch, a.lever);
  if (a.roll >= 0 && a.lateral != 0) s.g.emplace_back(a.roll, a.lateral);
  if (b.bounce >= 0) {
    s.g.emplace_back(b.bounce, -1.0);
    if (b.pitch >= 0 && b.lever != 0) s.g.emplace_back(b.pitch, -b.lever);
    if (b.roll >= 0 && b.lateral != 0) s.g.emplace_back(b.roll, -b.lateral);
  }
  springs_.push_back(std::move(s));
}

void VehicleBuilder::add_kelvin(const std::vector<std::pair<int, double>>& deformation, double k, double c) {
  if (!(k >= 0 && c >= 0)) throw InputError("vehicle spring and damper values must be >= 0");
  for (const auto& [dof, coef] : deformation)
    if (dof < 0 || dof >= static_cast<int>(mass_.size()) || !std::isfinite(coef))
      throw std::logic_error("vehicle suspension element: invalid DOF or coefficient");
  springs_.push_back(Spring{deformation, k, c});
}

int VehicleBuilder::add_modal_coordinate(const std::string& name, double omega, double zeta) {
  if (!(omega > 0 && std::isfinite(omega)))
    throw InputError(fmt::format("modal coordinate '{}': angular frequency {} rad/s must be > 0", name, omega));
  if (!(zeta >= 0 && std::isfinite(zeta)))
    throw InputError(fmt::format("modal coordinate '{}': damping ratio {} must be >= 0", name, zeta));
  names_.push_back(name);
  mass_.push_back(1.0);   // unit modal mass
  force_.push_back(0.0);  // no gravity load on an elastic mode
  const int dof = static_cast<int>(mass_.size()) - 1;
  springs_.push_back(Spring{{{dof, 1.0}}, omega * omega, 2 * zeta * omega});
  return dof;
}

void VehicleBuilder::add_wheel(const std::string& name, double offset, int contact_dof, int body_dof) {
  wheels_.push_back({name, offset, {{contact_dof, 1.0}}, body_dof, 0, {}});
}

void VehicleBuilder::add_wheel(const std::string& name, double offset,
                               const std::vector<std::pair<int, double>>& contact, int body_dof, int rail) {
  for (const auto& [dof, coef] : contact)
    if (dof < 0 || dof >= static_cast<int>(mass_.size()) || !std::isfinite(coef))
      throw std::logic_error(fmt::format("wheel '{}': invalid contact DOF or coefficient", name));
  if (rail != 0 && rail != 1) throw std::logic_error(fmt::format("wheel '{}': rail must be 0 or 1", name));
  wheels_.push_back({name, offset, contact, body_dof, rail, {}});
}

void VehicleBuilder::set_wheel_body_point(const std::vector<std::pair<int, double>>& point) {
  if (wheels_.empty()) throw std::logic_error("set_wheel_body_point: no wheel");
  for (const auto& [dof, coef] : point)
    if (dof < 0 || dof >= static_cast<int>(mass_.size()) || !std::isfinite(coef))
      throw std::logic_error("set_wheel_body_point: invalid DOF or coefficient");
  wheels_.back().body_point = point;
}

Vehicle VehicleBuilder::build() const {
  const int n = static_cast<int>(mass_.size());
  Vehicle v;
  v.mass = Eigen::MatrixXd::Zero(n, n);
  v.damping = Eigen::MatrixXd::Zero(n, n);
  v.stiffness = Eigen::MatrixXd::Zero(n, n);
  v.load = Eigen::VectorXd::Zero(n);
  v.dof_names = names_;
  for (int i = 0; i < n; ++i) {
    v.mass(i, i) = mass_[i];
    v.load[i] = force_[i];
  }
  for (const Spring& s : springs_)  // K += k g gᵀ, C += c g gᵀ
    for (const auto& [i, gi] : s.g)
      for (const auto& [j, gj] : s.g) {
        v.stiffness(i, j) += s.k * gi * gj;
        v.damping(i, j) += s.c * gi * gj;
      }
  for (const Wheel& w : wheels_) {
    VehicleWheel vw;
    vw.name = w.name;
    vw.offset = w.offset;
    vw.contact = Eigen::VectorXd::Zero(n);
    for (const auto& [dof, coef] : w.contact) vw.contact[dof] += coef;
    vw.body_dof = w.body;
    vw.rail = w.rail;
    vw.body_point = Eigen::VectorXd::Zero(n);
    if (w.body_point.empty()) {
      if (w.body >= 0 && w.body < n) vw.body_point[w.body] = 1.0;
    } else {
      for (const auto& [dof, coef] : w.body_point) vw.body_point[dof] += coef;
    }
    v.wheels.push_back(std::move(vw));
  }
  return v;
}

namespace {

void check_half_car(const HalfCarSpec& c) {
  auto positive = [](double v, const char* what, const char* unit) {
    if (!(v > 0)) throw InputError(fmt::format("half car: {} = {} {} must be > 0", what, v, unit));
  };
  positive(c.car_mass, "car body mass", "kg");
  positive(c.car_inertia, "car body pitch inertia", "kg m^2");
  positive(c.bogie_mass, "bogie mass", "kg");
  positive(c.bogie_inertia, "bogie pitch inertia", "kg m^2");
  positive(c.wheel_mass, "wheel mass", "kg");
  positive(c.primary_stiffness, "primary suspension stiffness", "N/m");
  positive(c.secondary_stiffness, "secondary suspension stiffness", "N/m");
  positive(c.wheelbase, "wheelbase", "m");
  if (!(c.primary_damping >= 0 && c.secondary_damping >= 0))
    throw InputError("half car: suspension damping must be >= 0");
  if (!(c.bogie_centre_distance > c.wheelbase))
    throw InputError(fmt::format("half car: bogie centre distance {} m must exceed the wheelbase {} m",
                                 c.bogie_centre_distance, c.wheelbase));
}

}  // namespace

std::vector<WheelSpec> half_car_wheels(const HalfCarSpec& c) {
  const double lc = c.bogie_centre_distance / 2, lt = c.wheelbase / 2;
  const double load = (c.car_mass / 4 + c.bogie_mass / 2 + c.wheel_mass) * kGravity;
  std::vector<WheelSpec> w(4);
  const double offset[4] = {0.0, -2 * lt, -2 * lc, -2 * lc - 2 * lt};
  for (int j = 0; j < 4; ++j) {
    w[j].name = fmt::format("w{}", j + 1);
    w[j].offset = offset[j];
    w[j].mass = c.wheel_mass;
    w[j].static_load = load;
  }
  return w;
}

Vehicle assemble_half_car(const HalfCarSpec& c) {
  check_half_car(c);
  return build_vehicle(half_car_model(c));
}

Vehicle assemble_vehicle(const VehicleSpec& spec) {
  if (!(spec.speed > 0)) throw InputError("vehicle speed must be > 0");
  if (spec.model) return build_vehicle(*spec.model);
  if (spec.half_car) {
    const std::vector<WheelSpec> expected = half_car_wheels(*spec.half_car);
    bool same = spec.wheels.size() == expected.size();
    for (std::size_t j = 0; same && j < expected.size(); ++j)
      same = spec.wheels[j].name == expected[j].name && spec.wheels[j].offset == expected[j].offset;
    if (!same) throw std::logic_error("half car: VehicleSpec::wheels must be half_car_wheels(*half_car)");
    return assemble_half_car(*spec.half_car);
  }
  if (spec.wheels.empty()) throw InputError("the vehicle needs at least one wheel");
  return build_vehicle(preset_model(spec.wheels));
}

Eigen::MatrixXcd wheel_receptance(const Vehicle& v, double omega) {
  if (!(omega > 0 && std::isfinite(omega)))
    throw InputError(fmt::format("wheel_receptance: angular frequency {} rad/s must be > 0", omega));
  const int n = v.dofs(), nw = static_cast<int>(v.wheels.size());
  const std::complex<double> i(0.0, 1.0);
  const Eigen::MatrixXcd d = v.stiffness.cast<std::complex<double>>() -
                             omega * omega * v.mass.cast<std::complex<double>>() +
                             i * omega * v.damping.cast<std::complex<double>>();
  Eigen::MatrixXcd b(n, nw);
  for (int j = 0; j < nw; ++j) b.col(j) = v.wheels[j].contact.cast<std::complex<double>>();
  const Eigen::MatrixXcd g = b.transpose() * d.partialPivLu().solve(b);
  if (!g.allFinite())
    throw InputError(
        fmt::format("wheel_receptance: the vehicle's dynamic stiffness is singular at {} rad/s (an undamped "
                    "resonance)",
                    omega));
  return 0.5 * (g + g.transpose());  // symmetric up to round-off
}

}  // namespace raildyn
