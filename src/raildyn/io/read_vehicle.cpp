#include "raildyn/io/case_sections.hpp"

#include <filesystem>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/io/csv.hpp"

namespace raildyn::reader {

namespace {

/// Model C: the modal data file named by `modes`, relative to the case file's folder.
void read_modes(Table& w, WheelSpec& s) {
  const auto name = w.string_opt("modes");
  if (!name)
    w.missing("modes",
              "the modal data file of the flexible wheelset (CSV, docs/input.md §4.4.1), relative to the "
              "case file, e.g. \"data/wheelset_modes.csv\"");
  if (name->empty()) w.fail("modes", "must name a file");
  namespace fs = std::filesystem;
  fs::path path(*name);
  if (path.is_relative()) path = fs::path(w.file()).parent_path() / path;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    w.fail("modes", fmt::format("cannot open the modal data file {} (a path relative to the case file's folder)",
                                path.string()));
  const ModalWheelset m = read_modal_wheelset(path.string());
  s.mass = m.rigid_mass;
  s.modes = m.modes;
}

WheelSpec read_wheel(Table& w, const std::string& model, std::optional<double> load_override,
                     const std::string& which = "") {
  WheelSpec s;
  s.model = model == "A" ? WheelModel::rigid : model == "B" ? WheelModel::contact_spring : WheelModel::modal;
  if (s.model == WheelModel::modal) {
    if (w.has("mass"))
      w.fail("mass", "not used by wheel model C: the rigid-body mass is the row rigid_mass_kg of the modes file");
    read_modes(w, s);
  } else {
    if (w.has("modes")) w.fail("modes", "only used by wheel model C (flexible wheelset from modal data)");
    s.mass = w.quantity("mass", dim::mass);
  }
  s.static_load = load_override ? *load_override : w.quantity("static_load", dim::force);
  const bool modal_spring =
      s.model == WheelModel::modal && (w.has("contact_mass") || w.has("contact_stiffness") || w.has("contact_damping"));
  if (s.model == WheelModel::contact_spring || modal_spring) {
    s.contact_mass = w.quantity("contact_mass", dim::mass);
    s.contact_stiffness = w.quantity("contact_stiffness", dim::stiffness);
    s.contact_damping = w.quantity_or("contact_damping", dim::damping, 0.0, Check::non_negative);
  } else if (s.model == WheelModel::rigid) {
    for (const char* k : {"contact_mass", "contact_stiffness", "contact_damping"})
      if (w.has(k)) w.fail(k, "only used by wheel model B (contact spring) and model C; this wheel is model A (rigid)");
  }
  const double carried = s.mass + s.contact_mass;
  if (s.static_load < carried * kGravity)
    w.fail("static_load", fmt::format("{}the static wheel load must be at least the weight of the wheel's own "
                                      "masses, {:.6g} N",
                                      which, carried * kGravity));
  return s;
}

/// Zhai's half car (vehicle.model = "zhai_half_car", seed 001): car body,
/// bogie, primary and secondary sub-tables; [vehicle.wheel] gives mass (and
/// radius); the static wheel loads follow from the masses and gravity.
void read_half_car(Table& t, Table& w, VehicleSpec& v) {
  HalfCarSpec h;
  auto body = [&](const char* name, double& mass, double& inertia) {
    Table b = t.table(name);
    b.keys({"mass", "pitch_inertia"});
    mass = b.quantity("mass", dim::mass);
    inertia = b.quantity("pitch_inertia", dim::inertia);
    b.finish();
  };
  body("car_body", h.car_mass, h.car_inertia);
  body("bogie", h.bogie_mass, h.bogie_inertia);
  auto suspension = [&](const char* name, double& k, double& cd) {
    Table b = t.table(name);
    b.keys({"stiffness", "damping"});
    const Kelvin e = read_kelvin(b);
    k = e.stiffness;
    cd = e.damping;
    b.finish();
  };
  suspension("primary", h.primary_stiffness, h.primary_damping);
  suspension("secondary", h.secondary_stiffness, h.secondary_damping);
  h.bogie_centre_distance = t.quantity("bogie_centre_distance", dim::length);
  h.wheelbase = t.quantity("wheelbase", dim::length);
  if (!(h.bogie_centre_distance > h.wheelbase))
    t.fail("bogie_centre_distance", fmt::format("must exceed vehicle.wheelbase = {:.6g} m", h.wheelbase));
  h.wheel_mass = w.quantity("mass", dim::mass);
  if (t.has("wheelset")) t.fail("wheelset", "only used by vehicle model D (two wheelsets)");
  for (const char* k : {"static_load", "contact_mass", "contact_stiffness", "contact_damping", "modes"})
    if (w.has(k))
      w.fail(k,
             "not used by vehicle model zhai_half_car (rigid wheels; the static loads follow from the masses "
             "and gravity)");
  v.half_car = h;
  v.wheels = half_car_wheels(h);
}

}  // namespace

double read_vehicle(Table& t, CaseSpec& c) {
  t.keys({"model", "wheelset", "speed", "position", "wheelbase", "wheel", "bogie_centre_distance", "car_body", "bogie",
          "primary", "secondary"});
  VehicleSpec& v = c.vehicle;
  const std::string model = t.choice("model", {"A", "B", "C", "D", "zhai_half_car"});
  v.speed = t.quantity("speed", dim::velocity);
  v.position = t.quantity("position", dim::length, Check::non_negative);
  Table w = t.table("wheel");
  w.keys({"mass", "static_load", "radius", "contact_mass", "contact_stiffness", "contact_damping", "modes"});
  const double radius = w.quantity_or("radius", dim::length, 0.0, Check::positive);
  if (model != "zhai_half_car")
    for (const char* k : {"bogie_centre_distance", "car_body", "bogie", "primary", "secondary"})
      if (t.has(k)) t.fail(k, "only used by vehicle model zhai_half_car");
  if (model == "zhai_half_car") {
    read_half_car(t, w, v);
  } else if (model == "D") {
    const std::string ws = t.choice("wheelset", {"A", "B", "C"});
    const double base = t.quantity("wheelbase", dim::length);
    // static_load: one value for both wheels or [W1, W2].
    std::vector<double> loads = w.quantities("static_load", dim::force);
    if (loads.size() > 2) w.fail("static_load", "expected one value or two [leading, trailing wheel]");
    if (loads.size() == 1) loads.push_back(loads[0]);
    WheelSpec first = read_wheel(w, ws, loads[0], "leading wheel: ");
    WheelSpec second = read_wheel(w, ws, loads[1], "trailing wheel: ");
    first.name = "w1";
    second.name = "w2";
    second.offset = -base;
    v.wheels = {first, second};
  } else {
    if (t.has("wheelset")) t.fail("wheelset", "only used by vehicle model D (two wheelsets)");
    if (t.has("wheelbase")) t.fail("wheelbase", "only used by vehicle model D (two wheelsets)");
    WheelSpec s = read_wheel(w, model, std::nullopt, "");
    s.name = "w1";
    v.wheels = {s};
  }
  w.finish();
  t.finish();
  return radius;
}

void read_contact(Table& t, CaseSpec& c, double wheel_radius, Table& vehicle_wheel_where) {
  t.keys({"model", "coefficient", "wheel_transverse_radius", "rail_radius", "rail_transverse_radius", "youngs_modulus",
          "poisson_ratio"});
  ContactSpec& k = c.contact;
  // model = "zhai": Zhai's empirical constant G = 4.57 R^-0.149 × 1e-8 m/N^(2/3)
  // from the wheel radius (seed 001 Eq. 1), C_H = G^(-3/2).
  if (t.choice("model", {"hertz", "zhai"}, "hertz") == "zhai") {
    for (const char* key : {"coefficient", "wheel_transverse_radius", "rail_radius", "rail_transverse_radius",
                            "youngs_modulus", "poisson_ratio"})
      if (t.has(key)) t.fail(key, "not used by contact.model = \"zhai\" (C_H follows from the wheel radius)");
    if (!(wheel_radius > 0))
      throw InputError(
          fmt::format("{}[vehicle.wheel]: missing key 'radius' (the wheel rolling radius [m], e.g. "
                      "\"0.43 m\"), needed by contact.model = \"zhai\"",
                      vehicle_wheel_where.where()));
    k.zhai_wheel_radius = wheel_radius;
    k.coefficient = zhai_hertz_coefficient(wheel_radius);
    t.finish();
    return;
  }
  if (auto ch = t.quantity_opt("coefficient", dim::hertz_coefficient)) {
    k.coefficient = *ch;
    for (const char* key :
         {"wheel_transverse_radius", "rail_radius", "rail_transverse_radius", "youngs_modulus", "poisson_ratio"})
      if (t.has(key))
        t.fail(key, "not used when contact.coefficient is given; give either the coefficient or the geometry");
    t.finish();
    return;
  }
  auto curvature = [&](const std::string& key, std::optional<double> fallback_radius) {
    auto r = t.quantity_opt(key, dim::length, Check::any, true);
    if (!r) {
      if (!fallback_radius)
        t.missing(key, "a radius [m] such as \"0.3 m\", or contact.coefficient [N/m^1.5] instead of the geometry");
      t.echo(key, "inf");
      return 1.0 / *fallback_radius;
    }
    if (*r == 0) t.fail(key, "a radius must not be 0 (use \"inf\" for a flat surface)");
    return std::isinf(*r) ? 0.0 : 1.0 / *r;
  };
  if (!(wheel_radius > 0))
    throw InputError(
        fmt::format("{}[vehicle.wheel]: missing key 'radius' (the wheel rolling radius [m], e.g. "
                    "\"0.44 m\"), needed to compute the Hertz coefficient from the curvatures; "
                    "or give contact.coefficient",
                    vehicle_wheel_where.where()));
  k.geometry.wheel_curvature_x = 1.0 / wheel_radius;
  k.geometry.wheel_curvature_y = curvature("wheel_transverse_radius", std::numeric_limits<double>::infinity());
  k.geometry.rail_curvature_x = curvature("rail_radius", std::numeric_limits<double>::infinity());
  k.geometry.rail_curvature_y = curvature("rail_transverse_radius", std::nullopt);
  const double e = t.quantity_or("youngs_modulus", dim::pressure, 210e9);
  const double nu = t.quantity_or("poisson_ratio", dim::dimensionless, 0.3, Check::any);
  if (!(nu > -1 && nu < 0.5)) t.fail("poisson_ratio", "must be in (-1, 0.5)");
  k.wheel_material = k.rail_material = ElasticMaterial{e, nu};
  try {
    k.coefficient = hertz_coefficient(k.geometry, k.wheel_material, k.rail_material);
  } catch (const InputError& ex) {
    throw InputError(fmt::format("{}[contact]: {}", t.where(), ex.what()));
  }
  t.finish();
}

double read_track_vehicle_contact(Table& top, CaseSpec& c) {
  TrackReadChecks checks;
  {
    Table t = top.table("track");
    read_track(t, c, &checks);
  }
  double radius = 0;
  std::optional<Table> vehicle;
  {
    Table t = top.table("vehicle");
    radius = read_vehicle(t, c);
    vehicle.emplace(t);
  }
  Table wheel_where = vehicle->table("wheel");
  Table t = top.table("contact");
  read_contact(t, c, radius, wheel_where);
  check_joint_gaps(checks, c);  // needs the wheel loads and the contact
  return radius;
}

}  // namespace raildyn::reader
