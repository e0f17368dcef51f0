#pragma once
/// @file
/// Closed-form radiation efficiencies of vibrating surfaces in air, the
/// building blocks of the noise model (docs/theory.md §14.2).
///
/// Time convention e^{−iωt}; k = ω/c [rad/m]. The radiation efficiency of a
/// surface S vibrating with normal velocity amplitude v_n(s) is
///     σ = W / (ρ c S ⟨v_n²⟩),   ⟨v_n²⟩ = (1/S) ∫_S ½|v_n|² dS
/// (W the time-mean radiated power; in 2D S is the perimeter P and W the
/// power per unit length W'). σ → 1 when the surface is large compared with
/// the wavelength.
///
/// Infinite circular cylinder of radius a with v_n = V cos(nθ) (n = 0 the
/// pulsating "monopole", n = 1 the rigid-body "dipole" translation, n = 2 …):
/// the exact field p = iρcV H_n(kr)/H_n'(ka) cos(nθ) (H_n = H_n^{(1)}) gives
///     σ_n(ka) = Re[ i H_n(ka) / H_n'(ka) ] = 2 / (π ka |H_n'(ka)|²)
/// (Wronskian), with the limits σ_0 → (π/2) ka, σ_1 → (π/2)(ka)³ for ka → 0
/// and σ_n → 1 for ka → ∞.
///
/// Baffled rectangular rigid piston a × b (one side radiating, Rayleigh
/// integral): σ = (k/(2π S)) ∫_S∫_S sin(kR)/R dS dS', S = ab, reduced with the
/// autocorrelation of the rectangle to a single integral over the polar angle
/// (the radial integral is done analytically):
///     σ = (2k/(π a b)) ∫_0^{π/2} ∫_0^{r_max(φ)} sin(kr)(a − r cos φ)(b − r sin φ) dr dφ.
/// Limits: σ → k² S/(2π) for k√S ≪ 1, σ → 1 for ka, kb ≫ 1.
///
/// Baffled circular rigid piston of radius a (Rayleigh 1896; the model of the
/// wheel web in axial motion, docs/theory.md §14.4):
///     σ = 1 − J_1(2ka)/(ka),   → (ka)²/2 for ka ≪ 1, → 1 for ka ≫ 1.

#include <complex>

namespace raildyn::analysis {

/// Air at 20 °C, 101.325 kPa (ISO 9613-1 speed of sound, ideal gas density).
struct Air {
  double density = 1.204;         ///< ρ [kg/m³]
  double speed_of_sound = 343.2;  ///< c [m/s]
};

/// H_n^{(1)}(z) = J_n(z) + i Y_n(z), n ≥ 0, z > 0.
/// @throws InputError if n < 0 or z is not finite and > 0.
std::complex<double> hankel1(int n, double z);

/// dH_n^{(1)}/dz = H_{n−1}(z) − (n/z) H_n(z) (H_0' = −H_1).
/// @throws InputError as hankel1.
std::complex<double> hankel1_derivative(int n, double z);

/// σ_n(ka) of the circular cylinder above (exact).
/// @throws InputError if n < 0 or ka is not finite and > 0.
double cylinder_radiation_efficiency(int n, double ka);

/// The equivalent-cylinder fallback for a rail section vibrating as a rigid
/// body (vertical or lateral translation): the exact dipole σ_1 of the
/// cylinder with the same perimeter, a = P/(2π).
/// @throws InputError unless frequency [Hz] and perimeter [m] are finite and > 0.
double equivalent_cylinder_radiation_efficiency(double frequency, double perimeter, const Air& air = {});

/// σ of the baffled rectangular piston a × b [m] at wavenumber k [rad/m].
/// @throws InputError unless a, b, k are finite and > 0.
double rectangular_piston_radiation_efficiency(double a, double b, double k);

/// σ of the baffled circular piston of radius a [m] at wavenumber k [rad/m].
/// @throws InputError unless a, k are finite and > 0.
double circular_piston_radiation_efficiency(double a, double k);

}  // namespace raildyn::analysis
