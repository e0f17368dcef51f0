#pragma once
// DIFF track model B (Nielsen 2008, seed 002 §3.1): the three-parameter rail
// pad and the four-parameter ballast, on the same rail and sleepers as track A
// (tests/support/cases.hpp).

#include "diff_track.hpp"

namespace raildyn::testing {

/// Pad B: k_p1 = 240 MN/m in series with [k_p2 = 240 MN/m ‖ c_p = 80 kNs/m];
/// ballast B: [k_b1 = 300 MN/m ‖ c_b1 = 6 kNs/m] in series with
/// [k_b2 = 150 MN/m ‖ c_b2 = 190 kNs/m].
inline SupportSpec diff_support_b() {
  SupportSpec s;
  s.pad_model = PadModel::three_parameter;
  s.pad_series_stiffness = 240e6;
  s.pad = {240e6, 80e3};
  s.sleeper_mass = 125.0;
  s.ballast_model = BallastModel::four_parameter;
  s.ballast = {300e6, 6e3};
  s.ballast_lower = {150e6, 190e3};
  return s;
}

inline TrackSpec diff_track_b(int bays = 100, int elements_per_bay = 6, RailModel model = RailModel::timoshenko) {
  TrackSpec t = diff_track_a(bays, elements_per_bay, model);
  t.supports = uniform_supports(bays, 0.65, diff_support_b());
  return t;
}

/// The same track with every support replaced by `s` (positions kept).
inline TrackSpec with_support(TrackSpec t, const SupportSpec& s) {
  for (SupportSpec& p : t.supports) {
    const double x = p.position;
    p = s;
    p.position = x;
  }
  return t;
}

}  // namespace raildyn::testing
