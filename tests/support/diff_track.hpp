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

}  // namespace raildyn::testing
