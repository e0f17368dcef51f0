#pragma once
/// @file
/// Rolling noise in the frequency domain, TWINS-like (Thompson 2009 ch. 5–6;
/// docs/theory.md §14.4): combined roughness → contact force → rail and wheel
/// velocities → sound power per one-third-octave band and source.
///
/// Per band with centre f (ω = 2πf; every quantity evaluated at the centre):
///     λ = V/f,  ⟨r²⟩ = (1 µm)² 10^{L_r(λ)/10}   (L_r: combined wheel + rail
///         roughness level per one-third-octave band of wavelength, dB re 1 µm,
///         interpolated linearly in log λ; a band of frequency maps onto the
///         band of wavelength λ = V/f; apply any contact filter to L_r first)
///     ⟨F²⟩ = ⟨r²⟩ / |α_w + α_c + α_r|²             (α: wheel, contact, rail
///         receptances at the contact point [m/N], same time convention)
///     ⟨v_r²⟩ = ω²|α_r|² ⟨F²⟩,  ⟨v_w²⟩ = ω²|α_w|² ⟨F²⟩
///     β = Δ / (20 log10 e)  [1/m]  (Δ the track decay rate [dB/m]:
///         |v(x)| = |v_r| e^{−β|x|} on both sides of the contact)
///     W_rail    = ρ c σ_r P ⟨v_r²⟩ / β             (∫|v|² dx = ⟨v_r²⟩/β)
///     W_sleeper = ρ c σ_s S_s |T_s|² ⟨v_r²⟩ / (β d) (the sleepers under the
///         decaying wave, one per spacing d; T_s sleeper/rail velocity ratio)
///     W_wheel   = ρ c σ_w S_w ⟨v_w²⟩
/// Power levels L_W = 10 log10(W / 1 pW) [dB re 1e-12 W]; totals are energetic
/// sums over bands, A-weighted with A(f) at the band centres.
/// Scaling: if L_r rises with 10 n log10 λ, every band's power is ∝ V^n.

#include <complex>
#include <span>
#include <vector>

#include "raildyn/analysis/radiation.hpp"

namespace raildyn::analysis {

/// Everything per band is sampled at `frequency` (band centres, increasing).
struct RollingNoiseInput {
  double speed = 0;                                      ///< V [m/s] > 0
  std::vector<double> roughness_wavelength;              ///< [m] band centres of L_r (any order, ≥ 2)
  std::vector<double> roughness_level;                   ///< L_r [dB re 1 µm]
  std::vector<double> frequency;                         ///< [Hz] band centres
  std::vector<std::complex<double>> wheel_receptance;    ///< α_w [m/N]
  std::vector<std::complex<double>> contact_receptance;  ///< α_c [m/N] (1/k_H of the linearised Hertz spring)
  std::vector<std::complex<double>> rail_receptance;     ///< α_r [m/N] at the contact point
  std::vector<double> decay_rate;                        ///< Δ [dB/m] > 0
  std::vector<double> rail_efficiency;                   ///< σ_r, referred to the rail velocity (section_bem σ_V)
  double rail_perimeter = 0;                             ///< P [m] > 0
  std::vector<double> wheel_efficiency;                  ///< σ_w (empty: no wheel source)
  double wheel_area = 0;                                 ///< S_w [m²] radiating area (both sides of the web)
  std::vector<std::complex<double>> sleeper_transfer;    ///< T_s (empty: no sleeper source)
  std::vector<double> sleeper_efficiency;                ///< σ_s
  double sleeper_area = 0;                               ///< S_s [m²] top area of one sleeper (per rail)
  double sleeper_spacing = 0;                            ///< d [m]
  Air air;
};

/// Per band results (same length as frequency).
struct RollingNoiseBands {
  std::vector<double> roughness_ms;                            ///< ⟨r²⟩ [m²]
  std::vector<double> force_ms;                                ///< ⟨F²⟩ [N²]
  std::vector<double> rail_velocity_ms;                        ///< ⟨v_r²⟩ [m²/s²] at the contact
  std::vector<double> wheel_velocity_ms;                       ///< ⟨v_w²⟩ [m²/s²]
  std::vector<double> rail_power, sleeper_power, wheel_power;  ///< W [W] (0 for an absent source)
};

/// Totals per source (energetic sums over bands).
struct RollingNoiseTotals {
  double rail_level = 0, sleeper_level = 0, wheel_level = 0, total_level = 0;          ///< L_W [dB re 1 pW], Z-weighted
  double rail_level_A = 0, sleeper_level_A = 0, wheel_level_A = 0, total_level_A = 0;  ///< L_WA [dB(A) re 1 pW]
};

struct RollingNoise {
  RollingNoiseBands bands;
  RollingNoiseTotals totals;
};

/// @throws InputError naming the field if a per-band vector's size differs
/// from frequency's, V, P, Δ or an area is not > 0, a band's wavelength V/f is
/// outside the roughness spectrum's range (naming the band, λ and the range),
/// or the receptance sum is 0.
RollingNoise rolling_noise(const RollingNoiseInput& in);

/// 10 log10(W / 1e-12 W); −∞ for W = 0. @throws InputError if W < 0 or NaN.
double sound_power_level(double power);

}  // namespace raildyn::analysis
