// Absorbing rail ends: the graded damping layer of TrackSpec::absorbing, its
// profile, the attenuation it gives and the choice of its coefficients
// (docs/theory.md §1.11).
#pragma once

#include "raildyn/track/track.hpp"

namespace raildyn {

/// Profile g ∈ [0, 1] of the layer at rail coordinate x [m] of a rail of
/// `rail_length` [m]: g = r^p with r the depth into the nearer layer over its
/// length (0 at the layer's inner edge and outside it, 1 at the rail end).
/// 0 everywhere when layer.length = 0.
double absorbing_profile(const AbsorbingLayer& layer, double rail_length, double x);

/// Round-trip attenuation [dB] of a bending wave of frequency f [Hz] > 0 that
/// runs through one layer to the rail end and back, for the free rail of
/// `section` (Euler–Bernoulli wavenumber k = (ω² m'/EI)^{1/4}, m' = ρA):
///   A(f) = 2 · (20/ln 10) ∫₀^{L_a} Im k dx,  Im k = k η/4,  η = g (α/ω + βω),
///   A(f) = (10/ln 10) k (α/ω + βω) L_a/(p + 1).
/// An estimate: the supported rail's waves have a lower group velocity near
/// the cut-on and the pinned–pinned frequencies and decay faster; the
/// reflection from the layer's gradient is not included (it is what the
/// length keeps small).
double absorbing_round_trip_db(const RailSection& section, const AbsorbingLayer& layer, double f);

/// What the layer must do: at least `attenuation_db` round trip from f_low to
/// f_high [Hz] (0 < f_low < f_high), over `length` [m] per end (0: the
/// default, `wavelengths` free-rail bending wavelengths at f_low, at least two
/// sleeper bay `spacing` [m] > 0 of the track).
struct AbsorbingTarget {
  double attenuation_db = 60;
  double f_low = 100, f_high = 3000;
  double length = 0;
  double wavelengths = 0.5;
  double spacing = 0.6;
  double power = 2;  ///< p of the profile, ≥ 1
};

/// The layer meeting `target` over the whole band: p = target.power, and α, β in the
/// ratio that gives A(f_low) = A(f_high), scaled so that the minimum of A(f)
/// over [f_low, f_high] (A has a single minimum, at ω² = α/(3β)) equals
/// attenuation_db. Throws InputError for a target outside the ranges above.
AbsorbingLayer absorbing_layer_design(const RailSection& section, const AbsorbingTarget& target);

/// Free-rail bending wavelength 2π/k [m] at f [Hz].
double free_rail_wavelength(const RailSection& section, double f);

}  // namespace raildyn
