#include "raildyn/io/case_sections.hpp"

namespace raildyn::reader {

Kelvin read_kelvin(Table& t) {
  Kelvin k;
  k.stiffness = t.quantity("stiffness", dim::stiffness);
  k.damping = t.quantity_or("damping", dim::damping, 0.0, Check::non_negative);
  return k;
}

namespace {

/// Rejects the keys of a table that belong to another model of the element.
void reject_other_model(const Table& t, std::initializer_list<const char*> foreign, const std::string& model,
                        const std::string& its_keys, const std::string& other) {
  for (const char* k : foreign)
    if (t.has(k))
      t.fail(k, fmt::format("not a key of {}, whose keys are {}; for this key use {}", model, its_keys, other));
}

}  // namespace

void read_track(Table& t, CaseSpec& c) {
  t.keys({"bays", "spacing", "elements_per_bay", "ends", "rail", "pad", "sleeper", "ballast", "subgrade"});
  TrackSpec& tr = c.track;
  const long bays = t.integer("bays", 1, 100000);
  const double spacing = t.quantity("spacing", dim::length);
  tr.elements_per_bay = static_cast<int>(t.integer_or("elements_per_bay", 6, 1, 1000));
  tr.left_end = tr.right_end = t.enum_choice("ends", std::optional(RailEnd::clamped));
  tr.length = bays * spacing;

  Table rail = t.table("rail");
  rail.keys({"model", "bending_stiffness", "mass_per_length", "shear_stiffness", "rotary_inertia"});
  tr.rail_model = rail.enum_choice<RailModel>("model");
  tr.section.bending_stiffness = rail.quantity("bending_stiffness", dim::bending_stiffness);
  tr.section.mass_per_length = rail.quantity("mass_per_length", dim::mass_per_length);
  if (tr.rail_model == RailModel::timoshenko) {
    tr.section.shear_stiffness = rail.quantity("shear_stiffness", dim::force);
  } else if (rail.has("shear_stiffness")) {
    rail.quantity("shear_stiffness", dim::force);  // still validated
    rail.echo("shear_stiffness", "ignored (Euler-Bernoulli rail)");
    c.notes.push_back("track.rail.shear_stiffness is ignored: the rail is Euler-Bernoulli (model = \"euler\")");
  }
  tr.section.rotary_inertia =
      rail.quantity_or("rotary_inertia", dim::rotary_inertia_per_length, 0.0, Check::non_negative);
  rail.finish();

  SupportSpec s;
  Table pad = t.table("pad");
  // The valid keys listed in messages are those of the chosen model.
  const PadModel pad_model = pad.enum_choice("model", std::optional(PadModel::kelvin));
  if (pad_model == PadModel::kelvin)
    pad.keys({"stiffness", "damping"});
  else
    pad.keys({"model", "stiffness_1", "stiffness_2", "damping"});
  if (pad_model == PadModel::kelvin) {
    reject_other_model(pad, {"stiffness_1", "stiffness_2"}, "the Kelvin pad (model = \"kelvin\")", "stiffness, damping",
                       "model = \"three_parameter\" (stiffness_1, stiffness_2, damping)");
    s.pad = read_kelvin(pad);
  } else {  // standard linear solid: k_p1 in series with [k_p2 ‖ c_p]
    reject_other_model(pad, {"stiffness"}, "the three-parameter pad (model = \"three_parameter\")",
                       "stiffness_1 = series spring k_p1, stiffness_2 = k_p2 and damping = c_p in parallel",
                       "model = \"kelvin\" (stiffness, damping)");
    s.pad_model = PadModel::three_parameter;
    s.pad_series_stiffness = pad.quantity("stiffness_1", dim::stiffness);
    s.pad.stiffness = pad.quantity("stiffness_2", dim::stiffness);
    s.pad.damping = pad.quantity_or("damping", dim::damping, 0.0, Check::non_negative);
  }
  pad.finish();
  Table sleeper = t.table("sleeper");
  sleeper.keys({"mass"});
  s.sleeper_mass = sleeper.quantity("mass", dim::mass);
  sleeper.finish();
  Table ballast = t.table("ballast");
  const BallastModel ballast_model = ballast.enum_choice("model", std::optional(BallastModel::kelvin));
  if (ballast_model == BallastModel::kelvin)
    ballast.keys({"stiffness", "damping", "mass", "shear_stiffness", "shear_damping"});
  else
    ballast.keys(
        {"model", "stiffness_1", "damping_1", "stiffness_2", "damping_2", "mass", "shear_stiffness", "shear_damping"});
  if (ballast_model == BallastModel::kelvin) {
    reject_other_model(ballast, {"stiffness_1", "damping_1", "stiffness_2", "damping_2"},
                       "the Kelvin ballast (model = \"kelvin\")", "stiffness, damping",
                       "model = \"four_parameter\" (stiffness_1, damping_1, stiffness_2, damping_2)");
    s.ballast = read_kelvin(ballast);
  } else {  // two Kelvin sets in series: [k_b1 ‖ c_b1] (sleeper side), [k_b2 ‖ c_b2] (ground side)
    reject_other_model(ballast, {"stiffness", "damping"}, "the four-parameter ballast (model = \"four_parameter\")",
                       "stiffness_1, damping_1 (set 1, sleeper side) and stiffness_2, damping_2 (set 2, ground side)",
                       "model = \"kelvin\" (stiffness, damping)");
    s.ballast_model = BallastModel::four_parameter;
    s.ballast.stiffness = ballast.quantity("stiffness_1", dim::stiffness);
    s.ballast.damping = ballast.quantity_or("damping_1", dim::damping, 0.0, Check::non_negative);
    s.ballast_lower.stiffness = ballast.quantity("stiffness_2", dim::stiffness);
    s.ballast_lower.damping = ballast.quantity_or("damping_2", dim::damping, 0.0, Check::non_negative);
  }
  s.ballast_mass = ballast.quantity_opt("mass", dim::mass).value_or(0.0);  // absent: no ballast mass
  // Zhai's shear coupling between neighbouring ballast blocks (seed 001).
  s.ballast_shear.stiffness = ballast.quantity_or("shear_stiffness", dim::stiffness, 0.0, Check::non_negative);
  s.ballast_shear.damping = ballast.quantity_or("shear_damping", dim::damping, 0.0, Check::non_negative);
  if (s.ballast_mass == 0)
    for (const char* k : {"shear_stiffness", "shear_damping"})
      if (ballast.has(k)) ballast.fail(k, "the ballast shear coupling needs a ballast mass (track.ballast.mass)");
  ballast.finish();
  if (auto sub = t.table_opt("subgrade")) {
    sub->keys({"stiffness", "damping"});
    if (s.ballast_mass == 0)
      throw InputError(
          fmt::format("{}[{}]: a subgrade needs a ballast mass (track.ballast.mass)", sub->where(), sub->path()));
    s.subgrade = read_kelvin(*sub);
    sub->finish();
  } else if (s.ballast_mass > 0) {
    throw InputError(
        fmt::format("{}[track.ballast]: with a ballast mass, a [track.subgrade] table (stiffness, "
                    "damping) is required",
                    ballast.where()));
  }
  tr.supports = uniform_supports(static_cast<int>(bays), spacing, s);
  t.finish();
}

}  // namespace raildyn::reader
