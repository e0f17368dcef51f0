#pragma once
/// @file
/// The wheel's geometric contact filter on a rigid rail profile (issue 18 §2;
/// docs/theory.md §3.11): the wheel, a circle of radius R, rolls over the
/// running surface −r(s) (r: depth below nominal, irregularity.hpp) and its
/// centre follows the upper envelope of the circles centred on the surface.
/// As a depth seen by the point contact:
///
///     r_w(x) = min_{|s − x| ≤ w} [ r(s) + R − √(R² − (s − x)²) ],
///
/// x the wheel centre's position along the rail [m], s the contact point,
/// w the search half-width. r_w ≤ r. On a slope r' = b the wheel touches
/// uphill, s* = x − R b/√(1 + b²), and r_w = r(x) − R(√(1 + b²) − 1); at the
/// bottom of a dip (r' = 0) it touches under its centre, r_w = r, if the
/// dip's curvature r'' ≤ 1/R there (a cosine dip of depth A, length L:
/// 2π²A/L² ≤ 1/R). Over a short dip or a gap the wheel bridges: over a gap of width g with
/// level edges, r_w = R − √(R² − d²), d the distance to the nearer edge
/// (g²/(8R) at mid-gap). The rail is rigid here: its deflection under the
/// wheel is not in r_w. `pieces` gives the minimum on each continuous piece of
/// rail within the window (the pieces between the joint gaps), from which the
/// solver chooses the contact over the deformed rail (the two rail ends at a
/// gap deflect differently; docs/theory.md §3.11, solver/deformed_contact.hpp).
///
/// Evaluation: r(s) sampled at s = x + k h, |k h| ≤ w (s = x included), and
/// the best sample refined by the parabola through it and its neighbours:
/// exact where the contact is under the centre; for a contact off the grid the error is
/// O(h²·(1/R + |r''|)) on a smooth profile and O(h d/R) next to a step.
/// Cost per call 2w/h + 1 evaluations of r.

#include <memory>
#include <string>
#include <vector>

#include "raildyn/excitation/irregularity.hpp"
#include "raildyn/excitation/rail_surface.hpp"

namespace raildyn {

/// r_w(x) of `base` for a wheel of radius R.
class WheelEnvelope final : public Irregularity {
 public:
  /// radius R [m] > 0, half_width w [m] in (0, R] (the contact cannot lie
  /// farther from the centre than R: a wider search is an error), step h [m]
  /// in (0, w]; gaps: the intervals without rail in `base` (RailSurface's),
  /// which separate the pieces of `pieces`. @throws InputError naming the bad value.
  WheelEnvelope(std::shared_ptr<const Irregularity> base, double radius, double half_width, double step,
                std::vector<RailSurface::Gap> gaps = {});

  /// The wheel centre's depth r_w(x) [m] and where it touches, s* [m].
  struct Contact {
    double depth = 0;
    double point = 0;
  };
  Contact contact(double x) const;
  /// The contact on each continuous piece of rail within the window
  /// [x − w, x + w], from the left: the pieces are cut by the gaps, each piece's
  /// contact is the minimum of its own samples, refined as in contact(x). Where
  /// no gap cuts the window, the one entry is contact(x) itself; otherwise the
  /// piece that holds contact(x)'s sample gives contact(x) exactly (same samples,
  /// same refinement), so min over pieces of depth = contact(x).depth. A piece
  /// holding no sample (narrower than h) is left out.
  std::vector<Contact> pieces(double x) const;
  /// Whether any gap was given (the contact can jump between pieces).
  bool has_gaps() const { return !gaps_.empty(); }
  /// The profile filtered, r(s), and the search's parameters.
  const std::shared_ptr<const Irregularity>& surface() const { return base_; }
  double radius() const { return radius_; }
  double half_width() const { return half_width_; }
  double step() const { return step_; }
  double depth(double x) const override { return contact(x).depth; }
  bool integrable() const override { return false; }
  std::string describe() const override;

 private:
  double lift(double d) const;                               // R − √(R² − d²), |d| ≤ R
  Contact refined(double x, int kbest, Contact best) const;  // the parabola through sample kbest's neighbours
  std::shared_ptr<const Irregularity> base_;
  std::vector<RailSurface::Gap> gaps_;
  double radius_, half_width_, step_;
  int half_steps_;
};

}  // namespace raildyn
