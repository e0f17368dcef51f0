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

void VehicleBuilder::add_kelvin(int a, int b, double k, double c) {
  add_kelvin(Attachment{a, -1, 0.0}, Attachment{b, -1, 0.0}, k, c);
}

void VehicleBuilder::add_kelvin(const Attachment& a, const Attachment& b, double k, double c) {
  if (!(k >= 0 && c >= 0)) throw InputError("vehicle spring and damper values must be >= 0");
  if (a.bounce < 0) throw std::logic_error("vehicle suspension element: the first end must be a body, not ground");
  Spring s{{}, k, c};
  s.g.emplace_back(a.bounce, 1.0);
  if (a.pitch >= 0 && a.lever != 0) s.g.emplace_back(a.pitch, a.lever);
  if (b.bounce >= 0) {
    s.g.emplace_back(b.bounce, -1.0);
    if (b.pitch >= 0 && b.lever != 0) s.g.emplace_back(b.pitch, -b.lever);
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
  wheels_.push_back({name, offset, {{contact_dof, 1.0}}, body_dof});
}

void VehicleBuilder::add_wheel(const std::string& name, double offset,
                               const std::vector<std::pair<int, double>>& contact, int body_dof) {
  for (const auto& [dof, coef] : contact)
    if (dof < 0 || dof >= static_cast<int>(mass_.size()) || !std::isfinite(coef))
      throw std::logic_error(fmt::format("wheel '{}': invalid contact DOF or coefficient", name));
  wheels_.push_back({name, offset, contact, body_dof});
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
  const double lc = c.bogie_centre_distance / 2, lt = c.wheelbase / 2;
  VehicleBuilder b;
  const BodyDofs car = b.add_body("car", c.car_mass, c.car_inertia);
  const BodyDofs bogie[2] = {b.add_body("bogie1", c.bogie_mass, c.bogie_inertia),
                             b.add_body("bogie2", c.bogie_mass, c.bogie_inertia)};
  // Lever arms: bogie 1 ahead of the car centre (+lc), bogie 2 behind (−lc);
  // in each bogie the leading wheel at +lt, the trailing one at −lt.
  for (int i = 0; i < 2; ++i) {
    const double xb = i == 0 ? lc : -lc;
    b.add_kelvin(Attachment{car.bounce, car.pitch, xb}, Attachment{bogie[i].bounce, bogie[i].pitch, 0.0},
                 c.secondary_stiffness, c.secondary_damping);
  }
  const std::vector<WheelSpec> ws = half_car_wheels(c);
  for (int j = 0; j < 4; ++j) {
    const int i = j / 2;
    const double xw = j % 2 == 0 ? lt : -lt;
    const int w = b.add_mass(ws[j].name + ".wheel", c.wheel_mass);
    b.add_kelvin(Attachment{bogie[i].bounce, bogie[i].pitch, xw}, Attachment{w, -1, 0.0}, c.primary_stiffness,
                 c.primary_damping);
    b.add_wheel(ws[j].name, ws[j].offset, w, w);
  }
  return b.build();
}

Vehicle assemble_vehicle(const VehicleSpec& spec) {
  if (!(spec.speed > 0)) throw InputError("vehicle speed must be > 0");
  if (spec.half_car) {
    const std::vector<WheelSpec> expected = half_car_wheels(*spec.half_car);
    bool same = spec.wheels.size() == expected.size();
    for (std::size_t j = 0; same && j < expected.size(); ++j)
      same = spec.wheels[j].name == expected[j].name && spec.wheels[j].offset == expected[j].offset;
    if (!same) throw std::logic_error("half car: VehicleSpec::wheels must be half_car_wheels(*half_car)");
    return assemble_half_car(*spec.half_car);
  }
  if (spec.wheels.empty()) throw InputError("the vehicle needs at least one wheel");
  VehicleBuilder b;
  for (const WheelSpec& w : spec.wheels) {
    if (w.offset > 0)
      throw InputError(
          fmt::format("wheel '{}': offset {} m must be <= 0 (behind the leading wheel)", w.name, w.offset));
    const bool spring =
        w.model == WheelModel::contact_spring || (w.model == WheelModel::modal && w.contact_stiffness > 0);
    const double carried = w.mass + (spring ? w.contact_mass : 0.0);
    const double suspended = w.static_load - carried * kGravity;
    if (!(suspended >= 0))
      throw InputError(fmt::format("wheel '{}': static load {} N is less than the weight of its own masses {} N",
                                   w.name, w.static_load, carried * kGravity));
    if (w.model != WheelModel::modal && !w.modes.empty())
      throw InputError(fmt::format("wheel '{}': modes are only used by wheel model C (modal)", w.name));
    const int body = b.add_mass(w.name + ".wheel", w.mass, suspended);
    // The wheelset's own contact point: z = z_body (A, B) or z_r + Σ φ_k η_k (C).
    std::vector<std::pair<int, double>> point{{body, 1.0}};
    for (std::size_t k = 0; k < w.modes.size(); ++k) {
      const WheelMode& m = w.modes[k];
      if (!std::isfinite(m.shape))
        throw InputError(fmt::format("wheel '{}': mode {} shape value must be finite", w.name, k + 1));
      const int eta = b.add_modal_coordinate(fmt::format("{}.mode{}", w.name, k + 1),
                                             2 * std::numbers::pi * m.frequency, m.damping_ratio);
      point.emplace_back(eta, m.shape);
    }
    if (spring) {
      if (!(w.contact_stiffness > 0))
        throw InputError(fmt::format("wheel '{}': contact spring stiffness must be > 0", w.name));
      if (!(w.contact_damping >= 0)) throw InputError(fmt::format("wheel '{}': contact damping must be >= 0", w.name));
      const int contact = b.add_mass(w.name + ".contact", w.contact_mass);
      point.emplace_back(contact, -1.0);  // d = z_point − z_contact
      b.add_kelvin(point, w.contact_stiffness, w.contact_damping);
      b.add_wheel(w.name, w.offset, contact, body);
    } else {
      b.add_wheel(w.name, w.offset, point, body);
    }
  }
  return b.build();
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
