#pragma once
/// @file
/// The wheel's contact over the rail surface for a run (issue 18 §2): the
/// Hertz patch length of a case's contact, and the distributed contact — a row
/// of springs across the patch (docs/theory.md §2.2). The geometric filter
/// itself is excitation/wheel_envelope.hpp; run.cpp assembles both.

#include <vector>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/simulation/case.hpp"

namespace raildyn {

/// The depth D [m] that stands for "no rail" inside a joint's gap
/// (RailSurface): far above the wheel's sag over any gap a wheel can cross
/// (g²/(8R) = 27 µm for g = 10 mm, R = 0.46 m) and any contact compression.
inline constexpr double kGapDepth = 0.01;

/// The Hertz patch length 2a [m] in the rolling direction of the case's contact
/// under the wheel load P [N] > 0: that of the Hertz ellipse of [contact] when
/// C_H comes from the curvatures, else (C_H given, or Zhai's) that of the
/// circular Hertz contact of the same C_H on the contact's steel,
/// C_H = (4/3) E* √R, a = √(R δ₀), δ₀ = (P/C_H)^(2/3).
double contact_patch_length(const ContactSpec& contact, double load);

/// A row of N one-sided linear springs across the contact patch of one wheel
/// (theory §2.2). Spring k sits at ξ_k [m] from the wheel centre (+ forward),
/// ξ_k = (k − (N−1)/2) Δ, Δ = span/(N − 1), with
///     P_k = k_s max(δ_k − ξ_k²/ρ, 0),    k_s = c Δ,   c = 3 C_H/(4 √ρ),
/// δ_k = z_c − w(x + ξ_k) − r(x + ξ_k) its own compression [m] and ρ = a₀²/δ₀
/// [m] from the Hertz patch half-length a₀ and compression δ₀ under the static
/// load. A uniform contact gives Σ P_k → c ∫ (δ − ξ²/ρ)₊ dξ = (4/3) c √ρ δ^{3/2}
/// = C_H δ^{3/2} as Δ → 0 (the single Hertz spring), with the patch
/// |ξ| < √(ρ δ) of Hertz's length.
struct DistributedContact {
  std::vector<double> position;       ///< ξ_k [m]
  std::vector<ContactSpring> spring;  ///< law linear, k = k_s [N/m], offset = ξ_k²/ρ [m]
  double curvature_radius = 0;        ///< ρ [m]
  double spacing = 0;                 ///< Δ [m]
};

/// The springs for Hertz coefficient C_H [N/m^1.5], Hertz patch length
/// 2a₀ [m] under the static load W [N], N springs (odd, ≥ 3) over `span` [m].
/// @throws InputError for N even or < 3, or a value not finite and > 0.
DistributedContact distributed_contact(double hertz_coefficient, double patch_length, double static_load, int springs,
                                       double span);

/// Σ P_k [N] of a uniform contact (every spring at compression δ [m]).
double distributed_force(const DistributedContact& d, double compression);

}  // namespace raildyn
