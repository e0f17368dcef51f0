#pragma once
/// @file
/// Wheel flats: a defect fixed on the wheel tread, met once per revolution
/// (docs/theory.md §3.2).
///
/// The flat is a function of the rolled distance s [m] (arc length along the
/// nominal tread circle of rolling radius R, s = v t): it repeats with the
/// circumference C = 2πR. With u = (s − s_f) mod C ∈ [0, C), s_f the phase
/// (rolled distance at which the flat's leading edge reaches the contact
/// point), the depth below the nominal circle is
///
///   new (chordal) flat, chord length l, half-angle α = asin(l / 2R),
///   extent 2Rα (arc) ≈ l (1 + l²/24R²):
///       r(u) = R − R cos α / cos θ,   θ = u/R − α ∈ [−α, α]
///       (the radial distance from the circle to the chord; maximum at the
///       centre, d = R − √(R² − l²/4) ≈ l²/(8R));
///
///   rounded flat of length l (arc) and depth d (the usual cosine form, e.g.
///   Nielsen & Igeland 1995; seed 002 gives only l = 100 mm, d = 0.9 mm):
///       r(u) = (d/2) (1 − cos(2π u / l)),   0 ≤ u ≤ l;
///
/// and r = 0 elsewhere on the circumference. r > 0 (material missing) opens
/// the contact. The profile is applied as the raw radial depth at the contact
/// point (the convention of irregularity.hpp): no wheel-centre trajectory of a
/// rigid wheel pivoting about the flat's edges (docs/theory.md §3.2 compares).

#include <string>

#include "raildyn/core/names.hpp"
#include "raildyn/excitation/irregularity.hpp"

namespace raildyn {

enum class WheelFlatShape {
  chordal,  ///< new flat: a chord of the tread circle
  rounded,  ///< worn flat: cosine profile of given length and depth
};

/// Input names ([[irregularity]] shape, docs/input.md §4.6).
template <>
struct EnumNames<WheelFlatShape> {
  static constexpr std::array<NamedValue<WheelFlatShape>, 2> table{
      {{WheelFlatShape::chordal, "chordal"}, {WheelFlatShape::rounded, "rounded"}}};
};

/// Depth d = R − √(R² − l²/4) [m] of a chordal flat of chord length l [m] on a
/// wheel of radius R [m] (≈ l²/8R). @throws InputError unless 0 < l < 2R.
double chordal_flat_depth(double length, double radius);

class WheelFlat final : public Irregularity {
 public:
  /// New (chordal) flat of chord length `length` [m] on a wheel of rolling
  /// radius `radius` [m]; `phase` s_f [m] (any real). @throws
  /// InputError unless 0 < length < 2·radius (and finite values).
  static WheelFlat chordal(double length, double radius, double phase);
  /// Rounded flat of arc length `length` [m] and depth `depth` [m]. @throws
  /// InputError unless depth > 0, 0 < length < 2π·radius.
  static WheelFlat rounded(double length, double depth, double radius, double phase);

  /// r(s) [m] at the rolled distance s [m].
  double depth(double s) const override;
  std::string describe() const override;

  WheelFlatShape shape() const { return shape_; }
  double circumference() const { return circumference_; }  ///< 2πR [m]
  double extent() const { return extent_; }                ///< rolled length of the flat [m]
  double max_depth() const { return depth_; }              ///< d [m]
  double phase() const { return phase_; }                  ///< s_f [m]

 private:
  WheelFlat(WheelFlatShape shape, double length, double depth, double radius, double phase);
  WheelFlatShape shape_;
  double length_, depth_, radius_, phase_;
  double circumference_, extent_, alpha_ = 0;
};

}  // namespace raildyn
