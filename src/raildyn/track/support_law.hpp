#pragma once
/// @file
/// Force laws of the support elements that may be nonlinear: the rail pad
/// (table and bilinear pads) and the ballast under a voided (hanging)
/// sleeper (docs/theory.md §1.9).
///
/// Signs: the compression Δ of an element is the displacement of its upper
/// end minus that of its lower end (displacements positive downwards, so
/// Δ > 0 squeezes the element) [m], Δ̇ its rate [m/s]; the force F [N] is
/// positive in compression: it pushes the upper end up and the lower end down.
///
/// The track's K and C hold each element's *reference* linear part k_ref Δ
/// + c Δ̇ (pad.stiffness / ballast.stiffness and their dampings, see
/// Track); a solver adds the difference F(Δ, Δ̇) − (k_ref Δ + c Δ̇) as a pair
/// of equal and opposite forces on the element's two DOFs.

#include "raildyn/track/track.hpp"

namespace raildyn {

/// True when the pad or the ballast of the support is nonlinear (a table or
/// bilinear pad, a voided sleeper).
bool pad_is_nonlinear(const SupportModel& s);
bool ballast_is_nonlinear(const SupportModel& s);

/// Value and slope of an element force at (Δ, Δ̇).
struct ElementForce {
  double force = 0;      ///< F [N], positive in compression
  double stiffness = 0;  ///< ∂F/∂Δ [N/m]
  double damping = 0;    ///< ∂F/∂Δ̇ [N s/m]
};

/// Pad force (Kelvin, table or bilinear; not the three-parameter pad, whose
/// force depends on its internal DOF: std::logic_error):
///   Kelvin    F = k_p Δ + c_p Δ̇
///   table     F = F_table(Δ) + c_p Δ̇   (SupportModel::pad_curve)
///   bilinear  F = k_p Δ + (k_u − k_p) max(Δ − Δ_knee, 0) + c_p Δ̇
ElementForce pad_force_law(const SupportModel& s, double compression, double rate);

/// Ballast force (Kelvin or voided; not the four-parameter ballast, whose
/// force depends on its internal DOF: std::logic_error):
///   bonded  F = k_b Δ + c_b Δ̇
///   voided  F = max(0, k_b (Δ − g) + c_b Δ̇) for Δ > g, 0 otherwise
ElementForce ballast_force_law(const SupportModel& s, double compression, double rate);

/// Checks the nonlinear-element fields of support `index` (pad_curve,
/// pad_knee, pad_upper_stiffness, ballast_gap, bearing_area) for the chosen
/// models. @throws InputError naming the support and what is expected.
void validate_support_law(const SupportModel& s, int index);

}  // namespace raildyn
