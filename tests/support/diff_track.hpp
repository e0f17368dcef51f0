#pragma once
// The seed-002 (Nielsen 2008, DIFF) track A built in code (track layer only),
// so that each test states what it varies.

#include "raildyn/track/track.hpp"

namespace raildyn::testing {

inline RailSection uic60_timoshenko() { return RailSection{6.4e6, 60.0, 250e6, 0.24}; }

inline SupportSpec diff_support_a() {
  SupportSpec s;
  s.pad = {120e6, 25e3};
  s.sleeper_mass = 125.0;
  s.ballast = {100e6, 82e3};
  return s;
}

inline TrackSpec diff_track_a(int bays = 100, int elements_per_bay = 6, RailModel model = RailModel::timoshenko) {
  TrackSpec t;
  t.rail_model = model;
  t.section = uic60_timoshenko();
  t.length = bays * 0.65;
  t.supports = uniform_supports(bays, 0.65, diff_support_a());
  t.elements_per_bay = elements_per_bay;
  return t;
}

/// Two rails (docs/theory.md §1.12): the one-rail track `one` as a two-rail
/// track with the same rail, pads and ballast per rail seat, seats `seat`
/// apart, on rigid sleepers of twice its (half-)sleeper mass and roll inertia
/// `roll`.
inline TrackSpec two_rails_of(TrackSpec one, double roll = 95.0, double seat = 1.5) {
  one.rails = 2;
  one.rail_seat_spacing = seat;
  one.sleeper.model = SleeperModel::rigid;
  one.sleeper.roll_inertia = roll;
  for (SupportSpec& s : one.supports) s.sleeper_mass *= 2;
  return one;
}

/// The concrete beam sleeper of the two-rail tests (2.6 m, 10 Timoshenko
/// elements, 110 kg/m) on distributed ballast (50 MN/m², 40 kN s/m²) under
/// the two-rail track `t`, the point ballast removed.
inline TrackSpec on_concrete_beam_sleepers(TrackSpec t) {
  t.sleeper.model = SleeperModel::beam;
  t.sleeper.length = 2.6;
  t.sleeper.bending_stiffness = 4e6;
  t.sleeper.shear_stiffness = 1.5e9;
  t.sleeper.mass_per_length = 110;
  t.sleeper.elements = 10;
  t.sleeper.distributed_ballast = true;
  t.sleeper.foundation = {50e6, 40e3};
  for (SupportSpec& s : t.supports) {
    s.ballast = Kelvin{};
    s.sleeper_mass = 110 * 2.6;
  }
  return t;
}

}  // namespace raildyn::testing
