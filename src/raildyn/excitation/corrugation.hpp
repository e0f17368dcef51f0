#pragma once
/// @file
/// Sinusoidal rail corrugation over a stretch of rail (docs/theory.md §3.3).
///
///     r(x) = a · w(x) · sin(2π (x − x_s)/λ)      for x_s ≤ x ≤ x_e, else 0,
///
/// a [m] the PEAK amplitude (half the peak-to-peak height 2a), λ [m] the
/// wavelength, [x_s, x_e] the corrugated stretch, and the taper window
///     w = ½(1 − cos(π (x − x_s)/T))   for x_s ≤ x < x_s + T,
///     w = 1                           in between,
///     w = ½(1 − cos(π (x_e − x)/T))   for x_e − T < x ≤ x_e,
/// with taper length T ≥ 0 (T = 0: no taper; 2T ≤ x_e − x_s). r > 0 is
/// material missing (irregularity.hpp). The closed-form integral serves the
/// contact filter (MovingAverage).

#include <string>

#include "raildyn/excitation/irregularity.hpp"

namespace raildyn {

class Corrugation final : public Irregularity {
 public:
  /// @throws InputError unless wavelength > 0, amplitude > 0,
  /// start < end, 0 ≤ taper ≤ (end − start)/2 (all finite).
  Corrugation(double wavelength, double amplitude, double start, double end, double taper = 0);
  double depth(double x) const override;
  bool integrable() const override { return true; }
  double integral(double a, double b) const override;
  std::string describe() const override;

 private:
  double wavelength_, amplitude_, start_, end_, taper_;
};

}  // namespace raildyn
