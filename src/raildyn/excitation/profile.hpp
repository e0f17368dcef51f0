#pragma once
/// @file
/// A measured rail profile given as samples (docs/theory.md §3.5): depth r_i [m]
/// (material missing > 0) at increasing positions x_i [m], linearly
/// interpolated, r = 0 outside [x_0, x_{n−1}] (so a profile that does not end
/// at 0 has a step there). The integral is exact for the piecewise-linear
/// interpolant (contact filter). depth() costs one binary search.

#include <string>
#include <vector>

#include "raildyn/excitation/irregularity.hpp"

namespace raildyn {

class MeasuredProfile final : public Irregularity {
 public:
  /// @throws InputError unless x and depth have the same size ≥ 2,
  /// all values are finite and x is strictly increasing. `name` (e.g. the file)
  /// is used by describe().
  MeasuredProfile(std::vector<double> x, std::vector<double> depth, std::string name = "");
  double depth(double x) const override;
  bool integrable() const override { return true; }
  double integral(double a, double b) const override;
  std::string describe() const override;

 private:
  /// ∫_{x_0}^{x} r dξ for x in [x_0, x_{n−1}] (clamped).
  double primitive(double x) const;
  std::vector<double> x_, r_, cumulative_;  // cumulative_[i] = ∫_{x_0}^{x_i} r
  std::string name_;
};

}  // namespace raildyn
