#pragma once
/// @file
/// Static equilibrium of the coupled vehicle–track model at time t (wheel
/// positions x_j(t)), including the nonlinear Hertz contact:
///     K_t u_t = Σ_j P_j N_j,    K_v q = f_v − Σ_j P_j b_j,
///     δ_j = bⱼᵀ q − N_jᵀ u_t − r_j,   P_j = C_j δ_j^{3/2}.
/// The track is condensed onto the contact points (H = Nᵀ K_t⁻¹ N), and the
/// remaining (n_v + n_w) equations in (q, δ) are solved by Newton's method,
/// which also handles vehicles whose rigid-body modes are held only by the
/// contacts (a free wheel mass). Velocities and accelerations are zero.
/// A track with nonlinear supports (voided sleepers, table/bilinear pads)
/// adds their compressions Δ_e to the Newton unknowns, their static force
/// laws (rate 0) acting as loads −R_e b_e beside K_t's reference part
/// (docs/theory.md §1.9): which voided sleepers touch is part of the answer.
///
/// @throws NumericalError if Newton does not converge (naming the nonlinear
///         support whose update was largest, if any) or a wheel carries no
///         static load (the vehicle would lift off).

#include "raildyn/solver/coupled_model.hpp"

namespace raildyn {

CoupledState static_equilibrium(const CoupledModel& model, double time = 0.0);

}  // namespace raildyn
