#pragma once
/// @file
/// The rail as a line source along x: sound pressure at receivers from the
/// distribution of its vibration along the track (docs/theory.md §14.3).
///
/// Geometry: the rail axis is the line (x, y = 0, z = h_s), h_s [m] the
/// height of the radiating centre above the ground plane z = 0; a receiver is
/// at (x_r, y_r, z_r) (y_r the horizontal distance from the rail, z_r the
/// height above the ground). The line is sampled at points x_i with
/// quadrature weights Δx_i [m] (sampling at ≤ λ/6 resolves the phase).
/// Ground: "none" (free field) or "rigid" (an image source at z = −h_s with
/// reflection coefficient 1). R_i, R'_i: distances from the point and from its
/// image to the receiver.
///
/// Incoherent sum (each element an uncorrelated point source of power W'_i Δx_i):
///     ⟨p²⟩ = ρ c Σ_i W'_i Δx_i [ 1/(4π R_i²) + 1/(4π R'_i²) ]   [Pa²]
/// An infinite uniform line gives ⟨p²⟩ = ρ c W'/(4 d) (∝ 1/d); a short line far
/// away ⟨p²⟩ = ρ c W' L/(4π r²) (∝ 1/r²); on rigid ground at grazing incidence
/// the image doubles ⟨p²⟩ (+3 dB).
///
/// Coherent sum (elements are monopoles with complex volume velocity per unit
/// length Q'_i [m²/s], phase kept; e^{−iωt}):
///     p = −iωρ Σ_i Q'_i Δx_i [ e^{ikR_i}/(4π R_i) + e^{ikR'_i}/(4π R'_i) ]   [Pa amplitude]
/// An infinite in-phase uniform line gives the 2D field p = −iωρ Q' (i/4) H_0^{(1)}(kd)
/// and radiates W' = ωρ|Q'|²/8 per unit length. The rail velocity v(x) with the
/// section's radiation efficiency σ_V and perimeter P maps to
///     Q'(x) = v(x) √(4 σ_V P / k)
/// so that a uniformly vibrating rail radiates W' = ρ c σ_V P ½|v|², the 2D
/// result (rail_volume_velocity). At grazing incidence on rigid ground the
/// image doubles p (+6 dB).

#include <complex>
#include <span>
#include <string_view>

#include "raildyn/analysis/radiation.hpp"

namespace raildyn::analysis {

/// Ground model under the line source.
enum class Ground {
  none,   ///< "none": free field
  rigid,  ///< "rigid": image source, reflection coefficient 1
};

/// "none" or "rigid".
std::string_view to_string(Ground g);

/// @throws InputError listing the valid names.
Ground parse_ground(std::string_view name);

/// Position of a receiver [m].
struct ReceiverPosition {
  double x = 0;         ///< [m] along the track
  double distance = 0;  ///< [m] horizontal distance y_r from the rail axis
  double height = 0;    ///< [m] z_r above the ground plane
};

/// The sampled line.
struct LineGeometry {
  std::span<const double> x;       ///< [m] sample positions x_i
  std::span<const double> weight;  ///< [m] quadrature weights Δx_i (> 0)
  double source_height = 0;        ///< [m] h_s ≥ 0
  Ground ground = Ground::none;
};

/// ⟨p²⟩ [Pa²] of the incoherent sum above from W'_i [W/m] (≥ 0).
/// @throws InputError if sizes differ or are 0, a weight ≤ 0, h_s < 0, a
/// power < 0, or the receiver coincides with a source point.
double incoherent_line_pressure_squared(const LineGeometry& line, std::span<const double> power_per_length,
                                        const ReceiverPosition& receiver, const Air& air = {});

/// p [Pa amplitude] of the coherent sum above at frequency f [Hz] from Q'_i [m²/s].
/// @throws InputError as above, or if f is not finite and > 0.
std::complex<double> coherent_line_pressure(const LineGeometry& line,
                                            std::span<const std::complex<double>> volume_velocity_per_length,
                                            double frequency, const ReceiverPosition& receiver, const Air& air = {});

/// Q' = v √(4 σ_V P / k), k = 2πf/c. @throws InputError unless f, P > 0 and σ_V ≥ 0.
std::complex<double> rail_volume_velocity(std::complex<double> velocity, double translation_efficiency,
                                          double perimeter, double frequency, const Air& air = {});

}  // namespace raildyn::analysis
