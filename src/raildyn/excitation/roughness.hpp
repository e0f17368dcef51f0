#pragma once
/// @file
/// Random rail roughness synthesised from a one-third-octave roughness level
/// spectrum (docs/theory.md §3.4).
///
/// Spectrum: band levels L_k [dB re 1 µm] = 10 log10(⟨r²⟩_k / (1 µm)²) of the
/// one-third-octave bands of wavenumber f = 1/λ [cycles/m], base-10 system as
/// in analysis/octave.hpp: exact mid-band f_m = 1000·10^{k/10} cycles/m, edges
/// f_m·10^{∓1/20}; a band is named by its nominal centre wavelength (0.1 m is
/// k = −20, 0.04 m is k = −16). Bands missing between two listed ones get a
/// level interpolated linearly in k (i.e. in log λ).
///
/// Synthesis (per band k, N = per_band sinusoids):
///     f_{k,i} = f_lo + (i + ½)(f_hi − f_lo)/N,   i = 0 … N−1,
///     a_k = √(2 ⟨r²⟩_k / N),  ⟨r²⟩_k = (1e-6 m)² 10^{L_k/10},
///     r(x) = Σ_{k,i} H_b(f_{k,i}) a_k cos(2π f_{k,i} x + φ_{k,i})
/// so the mean square of band k is exactly ⟨r²⟩_k (H_b: contact-filter gain,
/// 1 without a filter). Phases: std::mt19937_64 seeded with `seed` (its
/// output sequence is fixed by the C++ standard), one raw 64-bit output u per
/// sinusoid, bands in increasing k (decreasing wavelength), i increasing:
///     φ = 2π · (u >> 11) · 2^{−53}  ∈ [0, 2π).
/// No std::*_distribution is used (their output is implementation-defined),
/// so the same inputs give the same profile on every platform (up to the last
/// bit of the libm sin/cos).
///
/// The profile r(x) is a fixed function of x: the components do not depend on
/// the stretch evaluated. For speed, Roughness tabulates r and r' on a uniform
/// grid of spacing h = min(1 mm, λ_s/16) (λ_s the shortest component
/// wavelength) over the stretch the wheels visit and interpolates with cubic
/// Hermite polynomials: error ≤ (2πh/λ)^4/384 of a component's amplitude
/// (≤ 6·10⁻⁵ for h = λ_s/16).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "raildyn/excitation/irregularity.hpp"

namespace raildyn {

/// One band of a roughness level spectrum.
struct RoughnessBand {
  double wavelength = 0;  ///< nominal centre wavelength of the one-third-octave band [m]
  double level = 0;       ///< L [dB re 1 µm]
};

/// The ISO 3095:2013 limit spectrum for the rail roughness of a reference
/// track (Figure 2 of §6.2.5): 22 bands, 0.4 m (17.1 dB) … 3.15 mm (−11.0 dB),
/// in decreasing wavelength. Values in docs/theory.md §3.4.
const std::vector<RoughnessBand>& iso3095_limit_spectrum();

/// Band index k of a nominal centre wavelength λ [m] (f_m = 1000·10^{k/10}
/// cycles/m with f = 1/λ), if λ is within 2.3 % (0.1 in k) of an exact centre; nullopt otherwise.
std::optional<int> roughness_band_index(double wavelength);

/// Exact centre wavelength 1/f_m = 10^{−3 − k/10} of band k [m].
double roughness_band_wavelength(int k);

/// Nominal centre wavelength of band k [m], the label of the ISO 266 R10
/// series (0.4, 0.315, 0.25, 0.2, 0.16, 0.125, 0.1, 0.08, 0.063, 0.05 … m).
double roughness_band_nominal_wavelength(int k);

/// Level of every band k_lo … k_hi (index, L [dB re 1 µm]) whose nominal
/// centre wavelength lies in [wavelength_min, wavelength_max] (2.3 % slack),
/// from `spectrum` (any order) plus `offset` [dB]; bands between listed ones
/// are interpolated linearly in k. @throws InputError if a
/// spectrum wavelength is not a band centre, a band is listed twice, no band
/// lies in the range, or the range reaches beyond the listed bands.
std::vector<std::pair<int, double>> roughness_band_levels(const std::vector<RoughnessBand>& spectrum, double offset,
                                                          double wavelength_min, double wavelength_max);

/// One sinusoid r = a cos(2π f x + φ).
struct RoughnessComponent {
  double wavenumber = 0;  ///< f [cycles/m]
  double amplitude = 0;   ///< a [m]
  double phase = 0;       ///< φ [rad]
};

/// The phase 2π·(u >> 11)·2^{−53} of one raw mt19937_64 output u.
double roughness_phase(std::uint64_t u);

/// The sinusoids of the synthesis above for the bands `levels` (from
/// roughness_band_levels), `per_band` ≥ 1 per band, phases from `seed`.
/// @throws InputError if per_band < 1 or levels is empty.
std::vector<RoughnessComponent> roughness_components(const std::vector<std::pair<int, double>>& levels, int per_band,
                                                     std::uint64_t seed);

/// Moves the profile by `origin` along x: each phase becomes
/// φ − 2π f·origin (reduced to [0, 2π)), so the sum at x equals the unshifted
/// sum at x − origin. origin = 0 leaves the components untouched (bit for bit).
/// @throws InputError if origin is not finite.
void shift_roughness(std::vector<RoughnessComponent>& components, double origin);

/// Σ a cos(2π f x + φ) at x, summed directly (reference; O(components)).
double roughness_sum(const std::vector<RoughnessComponent>& components, double x);

/// A random roughness present on [start, end] (0 elsewhere), tabulated on
/// [grid_begin, grid_end] ∩ [start, end]; outside the grid (but inside
/// [start, end]) it is summed directly. With filter_length b > 0 each
/// component is multiplied by moving_average_gain(1/f, b) — the exact moving
/// average (contact filter) of the sum.
class Roughness final : public Irregularity {
 public:
  /// @throws InputError if components is empty, start ≥ end,
  /// grid_begin > grid_end, filter_length < 0, or a value is not finite.
  Roughness(std::vector<RoughnessComponent> components, double start, double end, double grid_begin, double grid_end,
            double filter_length = 0, std::string label = "");
  double depth(double x) const override;
  std::string describe() const override;

  double grid_spacing() const { return h_; }  ///< h [m]
  std::size_t grid_points() const { return value_.size(); }
  /// The (filtered) components used.
  const std::vector<RoughnessComponent>& components() const { return components_; }

 private:
  std::vector<RoughnessComponent> components_;
  double start_, end_, filter_;
  double x0_ = 0, h_ = 0;
  std::vector<double> value_, slope_;  // r, r' at x0 + i h
  std::string label_;
};

}  // namespace raildyn
