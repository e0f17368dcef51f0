#pragma once
/// @file
/// Descriptions of the irregularities of a case (docs/theory.md §3,
/// docs/input.md §4.6): plain data, read from the [[irregularity]] tables by
/// io/read_irregularity.cpp and turned into the Irregularity objects of this
/// layer (cosine dip, WheelFlat, Corrugation, Roughness, MeasuredProfile,
/// contact filter) when a run is assembled. Lengths in m, levels in dB re 1 µm.
/// Nothing here validates: the reader and the constructors of the physics do.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "raildyn/excitation/roughness.hpp"
#include "raildyn/excitation/track_spectrum.hpp"
#include "raildyn/excitation/wheel_flat.hpp"

namespace raildyn {

/// Contact filter of a rail irregularity (seed 002 §5): moving average over b.
struct ContactFilterSpec {
  enum class Kind {
    none,    ///< raw profile
    hertz,   ///< b = Hertz contact length 2a_x of each wheel under its static load
    length,  ///< b = `length`
  };
  Kind kind = Kind::none;
  double length = 0;  ///< b [m] for Kind::length
};

/// Cosine dip r = (A/2)(1 − cos(2π(x − x0)/L)), x0 < x < x0 + L; A < 0 is a
/// bump (a raised rail, e.g. a weld crown).
struct CosineDipSpec {
  double depth = 0;   ///< A [m], ≠ 0
  double length = 0;  ///< L [m]
  double start = 0;   ///< x0 [m]
  ContactFilterSpec filter{};
  int rail = -1;  ///< the rail it lies on: −1 every rail (also the only one), 0 left, 1 right
};

/// Wheel flat on one wheel (WheelFlat), met every revolution.
struct WheelFlatSpec {
  WheelFlatShape shape = WheelFlatShape::rounded;
  double length = 0;  ///< l [m]: chord (chordal) or arc length (rounded)
  double depth = 0;   ///< d [m] (rounded: given; chordal: unused, follows from l and R)
  double radius = 0;  ///< R [m], wheel rolling radius (period 2πR)
  int wheel = 0;      ///< index into vehicle.wheels
  /// A rail position x [m] at which the flat's leading edge reaches the
  /// contact point; the flat also does at x + n·2πR for every integer n.
  double start = 0;
};

/// Sinusoidal corrugation r = a w(x) sin(2π(x − start)/λ) on [start, end].
struct CorrugationSpec {
  double wavelength = 0;      ///< λ [m]
  double amplitude = 0;       ///< a [m], PEAK (half of peak-to-peak)
  double start = 0, end = 0;  ///< [m]
  double taper = 0;           ///< T [m], cosine ramps at both ends
  ContactFilterSpec filter{};
  int rail = -1;  ///< the rail it lies on: −1 every rail (also the only one), 0 left, 1 right
};

/// Random roughness from a one-third-octave level spectrum (Roughness).
struct RoughnessSpec {
  std::string source;                             ///< "iso3095", "table" or the CSV file (for messages)
  std::vector<RoughnessBand> spectrum;            ///< band levels [dB re 1 µm]
  double offset = 0;                              ///< [dB] added to every level
  double wavelength_min = 0, wavelength_max = 0;  ///< [m] bands generated
  int per_band = 20;                              ///< sinusoids per band
  std::uint64_t seed = 1;
  double origin = 0;          ///< [m] where the synthesised profile's own x = 0 lies: r_rail(x) = r(x − origin)
  double start = 0, end = 0;  ///< [m] stretch with roughness
  ContactFilterSpec filter{};
  int rail = -1;  ///< the rail it lies on: −1 every rail (also the only one), 0 left, 1 right
};

/// Measured rail profile (MeasuredProfile).
struct ProfileSpec {
  std::string file;           ///< for messages
  std::vector<double> x;      ///< [m], increasing
  std::vector<double> depth;  ///< r = −height [m]
  ContactFilterSpec filter{};
  int rail = -1;  ///< the rail it lies on: −1 every rail (also the only one), 0 left, 1 right
};

/// An out-of-round wheel (WheelProfile, wheel_profile.hpp): a periodic radial
/// depth on one wheel, from harmonics (a roughness spectrum or polygon orders,
/// computed by the reader) or from samples of a measured radius.
struct WheelProfileSpec {
  int wheel = 0;                              ///< index into vehicle.wheels
  double radius = 0;                          ///< R [m] (period 2πR)
  std::vector<RoughnessComponent> harmonics;  ///< depth harmonics (empty: samples)
  std::vector<double> angle, depth;           ///< samples θ_i [rad], r_i [m]
  ContactFilterSpec filter{};                 ///< harmonics only
  double shortest_wavelength = 0;             ///< [m], for the time-step check
  std::string label;                          ///< for describe()
};

/// Random vertical track geometry from a spectrum (track_spectrum.hpp),
/// tabulated as a Roughness.
struct TrackSpectrumSpec {
  TrackSpectrum spectrum = TrackSpectrum::german_low;
  double wavelength_min = 0, wavelength_max = 0;  ///< [m]
  int count = 1000;                               ///< sinusoids
  std::uint64_t seed = 1;
  bool two_sided = false;     ///< read the source as two-sided (variance × 2)
  double scale = 1;           ///< amplitude factor [-] (seed 003's "good quality": 1/5 of the level)
  double origin = 0;          ///< [m] where the synthesised profile's own x = 0 lies: r_rail(x) = r(x − origin)
  double start = 0, end = 0;  ///< [m] stretch with the irregularity
  ContactFilterSpec filter{};
  int rail = -1;  ///< the rail it lies on: −1 every rail (also the only one), 0 left, 1 right
};

using IrregularitySpec = std::variant<CosineDipSpec, WheelFlatSpec, CorrugationSpec, RoughnessSpec, ProfileSpec,
                                      WheelProfileSpec, TrackSpectrumSpec>;

}  // namespace raildyn
