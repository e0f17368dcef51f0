#include "raildyn/track/absorbing_layer.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace raildyn {

namespace {

constexpr double kDbPerNeper = 20.0 / std::numbers::ln10;

// (m'/EI)^{1/4}: the free rail's k = this · √ω.
double wavenumber_scale(const RailSection& s) { return std::pow(s.mass_per_length / s.bending_stiffness, 0.25); }

}  // namespace

double absorbing_profile(const AbsorbingLayer& layer, double rail_length, double x) {
  if (!(layer.length > 0)) return 0.0;
  const double depth = std::max(layer.length - x, x - (rail_length - layer.length));
  if (!(depth > 0)) return 0.0;
  return std::pow(std::min(depth / layer.length, 1.0), layer.power);
}

double absorbing_round_trip_db(const RailSection& section, const AbsorbingLayer& layer, double f) {
  const double omega = 2 * std::numbers::pi * f;
  const double k = wavenumber_scale(section) * std::sqrt(omega);
  const double eta = layer.mass / omega + layer.stiffness * omega;
  // Two passes of ∫ k η g/4 dx, ∫ g dx = L_a/(p + 1), in dB.
  return 2 * kDbPerNeper * 0.25 * k * eta * layer.length / (layer.power + 1);
}

double free_rail_wavelength(const RailSection& section, double f) {
  return 2 * std::numbers::pi / (wavenumber_scale(section) * std::sqrt(2 * std::numbers::pi * f));
}

AbsorbingLayer absorbing_layer_design(const RailSection& section, const AbsorbingTarget& t) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("absorbing layer: " + what);
  };
  require(std::isfinite(t.attenuation_db) && t.attenuation_db > 0,
          fmt::format("attenuation {} dB must be > 0 and finite", t.attenuation_db));
  require(std::isfinite(t.f_low) && std::isfinite(t.f_high) && t.f_low > 0 && t.f_low < t.f_high,
          fmt::format("frequency range [{}, {}] Hz must have 0 < f_low < f_high", t.f_low, t.f_high));
  require(std::isfinite(t.length) && t.length >= 0, fmt::format("length {} m must be >= 0", t.length));
  require(std::isfinite(t.wavelengths) && t.wavelengths > 0, fmt::format("wavelengths {} must be > 0", t.wavelengths));
  require(std::isfinite(t.spacing) && t.spacing > 0, fmt::format("spacing {} m must be > 0", t.spacing));
  require(section.mass_per_length > 0 && section.bending_stiffness > 0,
          "the rail needs a mass per length and a bending stiffness > 0");

  AbsorbingLayer layer;
  require(std::isfinite(t.power) && t.power >= 1, fmt::format("profile exponent {} must be >= 1", t.power));
  layer.power = t.power;
  layer.length =
      t.length > 0 ? t.length : std::max(2 * t.spacing, t.wavelengths * free_rail_wavelength(section, t.f_low));
  // α ω^{-1/2} + β ω^{3/2} equal at both band ends: β/α = (ω_l^{-1/2} − ω_h^{-1/2}) / (ω_h^{3/2} − ω_l^{3/2}).
  const double wl = 2 * std::numbers::pi * t.f_low, wh = 2 * std::numbers::pi * t.f_high;
  const double ratio = (1 / std::sqrt(wl) - 1 / std::sqrt(wh)) / (std::pow(wh, 1.5) - std::pow(wl, 1.5));
  layer.mass = 1;
  layer.stiffness = ratio;
  // The single minimum of A(ω) ∝ α ω^{-1/2} + β ω^{3/2} is at ω² = α/(3β), clamped to the band.
  const double w_min = std::clamp(std::sqrt(layer.mass / (3 * layer.stiffness)), wl, wh);
  const double a_min = absorbing_round_trip_db(section, layer, w_min / (2 * std::numbers::pi));
  const double scale = t.attenuation_db / a_min;
  layer.mass *= scale;
  layer.stiffness *= scale;
  return layer;
}

}  // namespace raildyn
