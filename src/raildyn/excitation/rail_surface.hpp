#pragma once
/// @file
/// The running surface of one rail as one profile (issue 18 §2; docs/theory.md
/// §3.11): the sum of the rail irregularities and, inside each joint's gap,
/// "no rail". A wheel whose contact is filtered geometrically (WheelEnvelope)
/// or spread over its patch (the distributed contact, theory §2.2) must see the
/// whole surface at once, not each irregularity on its own: the envelope of a
/// sum is not the sum of the envelopes, and a gap is no irregularity.
///
///     r(x) = Σ_i r_i(x)          outside every gap,
///     r(x) = D                    for x_L < x < x_R of a gap (open interval),
///
/// r [m] depth below nominal (irregularity.hpp). D = gap_depth [m] stands for
/// the missing rail: any value above what a wheel can reach in the gap (the
/// wheel's sag over a gap of width g is g²/(8R), 27 µm for 10 mm and
/// R = 0.46 m) and above any contact compression gives the same result; the
/// edges x_L, x_R themselves are rail.

#include <memory>
#include <string>
#include <vector>

#include "raildyn/excitation/irregularity.hpp"

namespace raildyn {

class RailSurface final : public Irregularity {
 public:
  /// An interval without rail, (from, to) [m] in the irregularities' (global) x.
  struct Gap {
    double from = 0, to = 0;
  };
  /// parts: the rail irregularities (may be empty; none null); gaps: sorted
  /// or not, from < to; gap_depth D [m] > 0.
  /// @throws InputError for a null part, a gap with from ≥ to or D ≤ 0.
  RailSurface(std::vector<std::shared_ptr<const Irregularity>> parts, std::vector<Gap> gaps, double gap_depth);
  double depth(double x) const override;
  std::string describe() const override;

 private:
  std::vector<std::shared_ptr<const Irregularity>> parts_;
  std::vector<Gap> gaps_;
  double gap_depth_;
};

}  // namespace raildyn
