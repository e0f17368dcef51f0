#pragma once
// Seed 001 (Tao & Zhang 2022, Table 1): the three-layer ballasted track with
// ballast shear coupling built in code (track layer only), with the SPEC §2
// assumption Kf = 1.13e8 N/m.

#include "raildyn/track/track.hpp"

namespace raildyn::testing {

inline SupportSpec seed001_support() {
  SupportSpec s;
  s.pad = {1.2e8, 7.5e4};
  s.sleeper_mass = 118.5;
  s.ballast = {1.5e8, 5.88e4};
  s.ballast_mass = 623;
  s.subgrade = {1.13e8, 1.96e5};
  s.ballast_shear = {7.84e7, 8.0e4};
  return s;
}

inline TrackSpec seed001_track(int bays = 120, double spacing = 0.6) {
  TrackSpec t;
  t.rail_model = RailModel::euler_bernoulli;
  t.section = RailSection{6.624e6, 60.64, 0, 0};
  t.length = bays * spacing;
  t.supports = uniform_supports(bays, spacing, seed001_support());
  return t;
}

}  // namespace raildyn::testing
