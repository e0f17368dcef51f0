#pragma once
/// @file
/// Complex modes of the linear track with non-proportional damping
/// (docs/theory.md §9.1): the eigenpairs of the quadratic eigenproblem
///     Q(λ) φ = (λ² M + λ C + K) φ = 0,
/// the modes that a complex modal superposition of the track (DIFF, seed 002
/// §3) sums. M may be singular (massless internal DOFs of visco-elastic pad and
/// ballast models); K must be non-singular.
///
/// Method: shift-invert Krylov–Schur (complex Arnoldi with full
/// re-orthogonalisation and Schur restarts, our own implementation) on the
/// first companion linearisation A y = λ B y, A = [[0, I], [−K, −C]],
/// B = diag(I, M), y = [φ; λφ]. For a shift σ the operator
/// T(σ) = (A − σB)⁻¹ B needs one sparse complex LU of Q(σ):
///     y₁ = −Q(σ)⁻¹ (M x₂ + (C + σM) x₁),   y₂ = σ y₁ + x₁,
/// and its eigenvalues θ = 1/(λ − σ) are largest for the λ nearest σ.
///
/// Completeness: at each shift the `nev` eigenvalues nearest σ are converged,
/// so every eigenvalue inside the disc |λ − σ| ≤ r (r = the distance of the
/// farthest of them) is known. Shifts are placed so that these discs cover the
/// target region
///     pairs: Im λ ∈ [2π f_min, 2π f_max], −decay_max ≤ Re λ ≤ 0,
///     over-damped real modes: λ ∈ [−real_max, −2π f_min]
/// (a passive track has no eigenvalue with Re λ > 0); every eigenvalue in that
/// region is returned, and no other.
///
/// Normalisation (the one used for modal superposition of non-proportionally
/// damped systems): φᵀ (2λ M + C) φ = 1 (plain transpose, no conjugate). Then,
/// summing both members (λ, φ) and (λ̄, φ̄) of every pair and every real mode
/// of the complete set of finite eigenvalues,
///     (s² M + s C + K)⁻¹ = Σ φ φᵀ / (s − λ)
/// (provided every massless DOF is connected to a dashpot, so that the
/// right-hand side has no polynomial part). Sign: the first entry (lowest DOF
/// index) with at least half the largest magnitude has a positive real part. A real mode with φᵀ(2λM + C)φ < 0 (for
/// real φ) has a purely imaginary normalised shape.

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <complex>
#include <limits>
#include <vector>

#include "raildyn/track/track.hpp"

namespace raildyn {

/// Which complex modes to compute, and how.
struct ComplexModeOptions {
  double f_min = 0;  ///< lowest damped frequency Im λ / 2π of a pair [Hz], ≥ 0
  double f_max = 0;  ///< highest damped frequency [Hz], > f_min, finite
  /// Deepest decay rate −Re λ of a pair [1/s], > 0. NaN = default 2000 1/s.
  double decay_max = std::numeric_limits<double>::quiet_NaN();
  /// Largest |λ| of an over-damped real mode [1/s]; 0 = none; NaN = default
  /// decay_max (the region is then one rectangle). Real modes are searched in
  /// [2π f_min, real_max].
  double real_max = std::numeric_limits<double>::quiet_NaN();
  int nev = 40;                       ///< eigenvalues converged per shift (first try; grows where needed), ≥ 4
  double tolerance = 1e-12;           ///< Ritz residual ‖T y − θ y‖ ≤ tolerance |θ| ‖y‖
  double max_backward_error = 1e-10;  ///< a mode is accepted only below this backward error
  int max_restarts = 200;             ///< Krylov–Schur restarts per shift
};

/// One complex mode: for a pair it stands for (λ, φ) and its conjugate (λ̄, φ̄).
struct ComplexMode {
  std::complex<double> lambda;  ///< eigenvalue [1/s]; pairs Im λ > 0, real modes Im λ = 0, Re λ < 0
  Eigen::VectorXcd shape;       ///< φ, φᵀ(2λM + C)φ = 1 [√(m/(N s))]
  double backward_error = 0;    ///< ‖Q(λ)φ‖₂ / ((|λ|²‖M‖₁ + |λ|‖C‖₁ + ‖K‖₁)‖φ‖₂)
  bool overdamped() const { return lambda.imag() == 0; }
  double natural_frequency() const;  ///< |λ| / 2π [Hz]
  double damped_frequency() const;   ///< Im λ / 2π [Hz] (0 for a real mode)
  double damping_ratio() const;      ///< ζ = −Re λ / |λ| (1 for a real mode)
};

/// The result of complex_modes.
struct ComplexModes {
  std::vector<ComplexMode> pairs;  ///< sorted by Im λ
  std::vector<ComplexMode> real;   ///< over-damped real modes, sorted by |λ|
  double decay_max = 0;            ///< region actually used [1/s]
  double real_max = 0;             ///< [1/s]
  int shifts = 0;                  ///< Krylov runs (one sparse complex LU each)
  int operator_applications = 0;
  /// Eigenvalues met (converged) with Im λ in the band but −Re λ > decay_max:
  /// if > 0, pairs deeper than the region exist; raise decay_max to get them.
  int deeper_pairs_seen = 0;
  double max_backward_error = 0;  ///< over the returned modes
};

/// Complex modes of (M, C, K) (sparse symmetric, M ≥ 0 possibly singular,
/// C ≥ 0, K > 0) in the region of `options` (see the file comment).
/// @throws InputError (bad options or matrices), std::logic_error (M, C, K
/// not square or of different sizes), NumericalError
/// (singular Q(σ), no convergence, a mode failing the backward-error check).
ComplexModes complex_modes(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                           const Eigen::SparseMatrix<double>& K, const ComplexModeOptions& options);

/// Same for the track's M, C, K, with C = Track::damping(), the time-domain
/// viscous model: a rail loss factor η enters as its viscous equivalent
/// η/ω_ref K_rail (docs/theory.md §1.10), since a hysteretic damper has no
/// linear state-space form.
ComplexModes complex_modes(const Track& track, const ComplexModeOptions& options);

/// All finite eigenvalues with Im λ ≥ 0 by the dense state-space eigensolver
/// (Eigen::EigenSolver on the 2n × 2n matrix A⁻¹B; K must be invertible),
/// same normalisation and sign; small systems only (the reference for tests).
/// decay_max/real_max of the result are infinite, the counters zero.
ComplexModes dense_complex_modes(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                 const Eigen::SparseMatrix<double>& K);

/// Backward error of (λ, φ) as defined in ComplexMode.
double quadratic_backward_error(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                const Eigen::SparseMatrix<double>& K, std::complex<double> lambda,
                                const Eigen::VectorXcd& phi);

/// Receptance matrix by modal superposition, H(ω) = Σ φφᵀ/(iω − λ) + conjugate
/// terms of the pairs, over the modes given, evaluated for the DOFs `dofs`
/// (rows and columns) [m/N].
Eigen::MatrixXcd modal_receptance(const ComplexModes& modes, double omega, const std::vector<int>& dofs);

}  // namespace raildyn
