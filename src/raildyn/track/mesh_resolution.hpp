#pragma once
/// @file
/// Does the rail mesh resolve the rail's bending waves up to a frequency?
///
/// The FE rail (beam_element.hpp: cubic Hermite elements) represents a
/// bending wave of wavelength λ well with ≥ 6 elements per wavelength (errors
/// of a few % in the receptance), still usably with ≥ 4, not below. λ(f) is
/// the wavelength of the propagating bending wave of the free rail (its
/// supports are ignored: above the track's resonances they change λ little),
/// from the Timoshenko or Euler/Rayleigh dispersion relation
///     EI k⁴ − ω²(ρI + EI m/κGA) k² − mω² + ρI m ω⁴/κGA = 0,  1/κGA = 0 for Euler,
/// λ = 2π/k of the larger root k². The element length is the longest of the
/// mesh rail_mesh_nodes would give (RailMeshSegments), so this needs no
/// assembly. Units: f in Hz, lengths in m.

#include "raildyn/track/track.hpp"

namespace raildyn {

/// Fewest rail elements per bending wavelength: below kMinElementsPerWavelength
/// a frequency is not resolved; below kGoodElementsPerWavelength results may be
/// off by several %.
inline constexpr double kMinElementsPerWavelength = 4.0;
inline constexpr double kGoodElementsPerWavelength = 6.0;

/// Wavelength [m] of the propagating bending wave of the free rail of `track`
/// at f [Hz] > 0 (dispersion relation in the file comment).
double rail_bending_wavelength(const TrackSpec& track, double f);

/// How well the mesh of `track` resolves the rail's bending wave at f_max [Hz] > 0.
struct MeshResolution {
  double f_max = 0;       ///< [Hz]
  double wavelength = 0;  ///< λ(f_max) [m]
  double element = 0;     ///< longest rail element [m]
  double per_wave = 0;    ///< λ(f_max) / element [-]
  /// Only when per_wave < kGoodElementsPerWavelength (else 0):
  /// smallest elements_per_bay (≥ the track's) that gives 6 per wavelength
  /// at f_max, 1001 if not even 1000 (the largest allowed) does;
  int elements_per_bay_good = 0;
  /// the same for 4 per wavelength, only when per_wave < kMinElementsPerWavelength (else 0);
  int elements_per_bay_min = 0;
  /// highest frequencies [Hz] with 6 and with 4 elements per wavelength on
  /// this mesh (bisection to ~1e-18 f_max).
  double f_good = 0, f_min = 0;

  bool resolved() const { return per_wave >= kMinElementsPerWavelength; }
  bool accurate() const { return per_wave >= kGoodElementsPerWavelength; }
};

/// The resolution of the rail mesh of `track` at f_max [Hz] > 0. Does not
/// validate the track (Track does); O(segments · search).
MeshResolution mesh_resolution(const TrackSpec& track, double f_max);

}  // namespace raildyn
