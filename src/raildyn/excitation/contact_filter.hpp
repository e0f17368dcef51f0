#pragma once
/// @file
/// The contact filter (seed 002 §5; docs/theory.md §3.6): the irregularity
/// seen by a wheel is the moving average of the rail profile over the length
/// b of the contact patch in the rolling direction,
///
///     r_b(x) = (1/b) ∫_{x−b/2}^{x+b/2} r(ξ) dξ ,
///
/// the profile being taken as constant over the width of the patch. A
/// sinusoid of wavelength λ is multiplied by H(b/λ) = sin(πb/λ)/(πb/λ)
/// (signed: phase reversal where it is negative). b is given, or 2a_x, the
/// Hertz contact length under the static wheel load (hertz_contact_length in
/// contact/hertz.hpp).

#include <memory>
#include <string>

#include "raildyn/excitation/irregularity.hpp"

namespace raildyn {

/// H = sin(π b/λ)/(π b/λ) [-], the gain of a moving average of length b [m] ≥ 0
/// on a sinusoid of wavelength λ [m] > 0 (1 for b = 0).
double moving_average_gain(double wavelength, double length);

/// r_b(x) of an integrable irregularity (exact, from its closed-form integral).
class MovingAverage final : public Irregularity {
 public:
  /// @throws InputError unless length > 0 (finite) and base is
  /// non-null and integrable().
  MovingAverage(std::shared_ptr<const Irregularity> base, double length);
  double depth(double x) const override;
  bool integrable() const override { return false; }
  std::string describe() const override;
  double length() const { return length_; }

 private:
  std::shared_ptr<const Irregularity> base_;
  double length_;
};

}  // namespace raildyn
