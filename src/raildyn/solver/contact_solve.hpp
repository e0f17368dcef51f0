#pragma once
/// @file
/// The contact equations of one time step, reduced to the wheels.
///
/// After the linear track and vehicle have been condensed onto the contact
/// points, the compressions δ at the new time level satisfy
///     δ + A P(δ) = δ̂,      P_j(δ_j) = C_j max(δ_j, 0)^{3/2},
/// with A (n_w × n_w, symmetric positive definite) the contact-point
/// compliance of track plus vehicle for this step and δ̂ the compression the
/// wheels would have without contact forces. This is the stationarity
/// condition of the strictly convex potential
///     Φ(δ) = ½ (δ − δ̂)ᵀ A⁻¹ (δ − δ̂) + Σ_j (2/5) C_j max(δ_j, 0)^{5/2},
/// so it has exactly one solution, which Newton's method with a backtracking
/// line search on Φ finds from any start.

#include <Eigen/Dense>

namespace raildyn {

struct ContactSolveResult {
  int iterations = 0;
  bool converged = false;
};

/// Solves for δ (in: initial guess, out: solution). `hertz` holds C_j.
/// Converged when the full Newton update is below 1e-15 m + 1e-13 |δ|.
ContactSolveResult solve_contact(const Eigen::MatrixXd& compliance, const Eigen::VectorXd& free_compression,
                                 const Eigen::VectorXd& hertz, Eigen::VectorXd& compression, int max_iterations = 100);

}  // namespace raildyn
