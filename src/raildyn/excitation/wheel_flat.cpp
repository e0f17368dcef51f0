#include "raildyn/excitation/wheel_flat.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace raildyn {

namespace {

constexpr double kPi = std::numbers::pi;

void check_radius(double radius) {
  if (!(std::isfinite(radius) && radius > 0))
    throw InputError(fmt::format("wheel flat: radius R = {} m must be finite and > 0", radius));
}

}  // namespace

double chordal_flat_depth(double length, double radius) {
  check_radius(radius);
  if (!(length > 0 && length < 2 * radius))
    throw InputError(
        fmt::format("chordal wheel flat: length l = {} m must be > 0 and < 2R = {} m", length, 2 * radius));
  // R − √(R² − l²/4) written without cancellation: (l²/4) / (R + √(R² − l²/4)).
  const double q = 0.25 * length * length;
  return q / (radius + std::sqrt(radius * radius - q));
}

WheelFlat WheelFlat::chordal(double length, double radius, double phase) {
  return WheelFlat(WheelFlatShape::chordal, length, chordal_flat_depth(length, radius), radius, phase);
}

WheelFlat WheelFlat::rounded(double length, double depth, double radius, double phase) {
  check_radius(radius);
  if (!(depth > 0 && std::isfinite(depth)))
    throw InputError(fmt::format("rounded wheel flat: depth d = {} m must be finite and > 0", depth));
  if (!(length > 0 && length < 2 * kPi * radius))
    throw InputError(
        fmt::format("rounded wheel flat: length l = {} m must be > 0 and shorter than the circumference 2πR = {} m",
                    length, 2 * kPi * radius));
  return WheelFlat(WheelFlatShape::rounded, length, depth, radius, phase);
}

WheelFlat::WheelFlat(WheelFlatShape shape, double length, double depth, double radius, double phase)
    : shape_(shape), length_(length), depth_(depth), radius_(radius), phase_(phase), circumference_(2 * kPi * radius) {
  if (!std::isfinite(phase)) throw InputError("wheel flat: the phase must be finite");
  if (shape == WheelFlatShape::chordal) {
    alpha_ = std::asin(0.5 * length / radius);
    extent_ = 2 * radius * alpha_;
  } else {
    extent_ = length;
  }
}

double WheelFlat::depth(double s) const {
  double u = std::fmod(s - phase_, circumference_);
  if (u < 0) u += circumference_;
  if (!(u > 0 && u < extent_)) return 0.0;
  if (shape_ == WheelFlatShape::rounded) return 0.5 * depth_ * (1.0 - std::cos(2 * kPi * u / length_));
  // Chordal: R − R cos α / cos θ = R (cos θ − cos α)/cos θ, with
  // cos θ − cos α = 2 sin((α + θ)/2) sin((α − θ)/2) (no cancellation near the edges).
  const double theta = u / radius_ - alpha_;
  const double diff = 2 * std::sin(0.5 * (alpha_ + theta)) * std::sin(0.5 * (alpha_ - theta));
  return radius_ * diff / std::cos(theta);
}

std::string WheelFlat::describe() const {
  if (shape_ == WheelFlatShape::chordal)
    return fmt::format(
        "new (chordal) wheel flat: chord {} m, depth {:.6g} m, wheel radius {} m, leading edge at "
        "rolled distance {} m + n·{:.6g} m",
        length_, depth_, radius_, phase_, circumference_);
  return fmt::format(
      "rounded wheel flat: length {} m, depth {} m, wheel radius {} m, leading edge at rolled "
      "distance {} m + n·{:.6g} m",
      length_, depth_, radius_, phase_, circumference_);
}

}  // namespace raildyn
