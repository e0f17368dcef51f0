#pragma once
/// @file
/// The nonlinear support elements in a step of a direct time integrator
/// (NewmarkSolver, GeneralizedAlphaSolver; docs/theory.md §1.9).
///
/// With the element load vectors b_e = e_upper − e_lower and the step's
/// factorised K̂ (never refactorised), z_e = K̂⁻¹ b_e is computed once. A step
/// with the wheel load vectors N_j (unit-force responses g_j = K̂⁻¹ N_j) and
/// the history response û then has
///     u₁ = û + Σ_j P_j g_j − Σ_e R_e z_e,
///     δ_i = δ̂_i − Σ_j A_ij P_j + Σ_e (N_iᵀ z_e) R_e,
///     Δ_e = b_eᵀ û + Σ_j (N_jᵀ z_e) P_j − Σ_f (b_eᵀ z_f) R_f,
/// solved together by ContactSupportSolver (contact_solve.hpp) with the rate
/// Δ̇₁ = a1 Δ₁ − (a1 Δ₀ + a4 Δ̇₀ + a5 Δ̈₀) from Newmark's relations.
/// Allocation-free after setup().

#include <Eigen/Dense>
#include <vector>

#include "raildyn/solver/banded.hpp"
#include "raildyn/solver/contact_solve.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"

namespace raildyn {

class SupportCoupling {
 public:
  /// Finds the nonlinear elements of `track` and their responses K̂⁻¹ b_e.
  void setup(const Track& track, const BandedCholesky& kt, int wheels);
  bool active() const { return !elements_.empty(); }
  const std::vector<NonlinearElement>& elements() const { return elements_; }

  /// Solves the wheel compressions `delta` (in: guess, out) and forces `P`
  /// (out) together with the element corrections R (forces()). `compliance`
  /// and `dhat` are the wheels' A and δ̂ (newmark.hpp step 3), `z` the wheels'
  /// unit-load responses per element DOF, `uhat` the history response, `u0`,
  /// `v0`, `a0` the track state at t₀, a1, a4, a5 Newmark's constants.
  /// @throws NumericalError naming the support (or the wheel) whose Newton
  /// update did not settle within `max_iterations`, at time t1.
  int solve(const Track& track, const Eigen::MatrixXd& compliance, const Eigen::VectorXd& dhat,
            const std::vector<RailInterpolation>& at, const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 4>>& z,
            const Eigen::VectorXd& uhat, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
            const Eigen::VectorXd& a0, double a1, double a4, double a5, const Eigen::VectorXd& hertz,
            Eigen::VectorXd& delta, Eigen::VectorXd& P, int max_iterations, double t1);

  /// u −= Σ_e R_e z_e (the elements' share of u₁).
  void add_response(Eigen::VectorXd& u) const;
  /// f −= scale Σ_e R_e b_e (the elements' load, for a history vector).
  void add_load(Eigen::VectorXd& f, double scale) const;
  /// R_e from the full laws at a track state (u, v) (a start or restart).
  void set_forces(const Track& track, const Eigen::VectorXd& u, const Eigen::VectorXd& v);
  /// The corrections R_e [N] of the last solve (or set_forces).
  const Eigen::VectorXd& forces() const { return R_; }

 private:
  std::vector<NonlinearElement> elements_;
  int nw_ = 0;
  Eigen::MatrixXd ze_;   // n × ne: K̂⁻¹ b_e
  Eigen::MatrixXd bz_;   // ne × ne: b_eᵀ z_f
  Eigen::MatrixXd all_;  // (nw + ne)²: the compliance of the combined solve
  Eigen::VectorXd yhat_, y_, w_, R_;
  ContactSupportSolver solver_;
};

}  // namespace raildyn
