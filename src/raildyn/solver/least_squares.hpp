#pragma once
/// @file
/// Bounded nonlinear least squares on log-parameters, with multistart and the
/// Gauss–Newton covariance at the optimum (docs/theory.md §12; the engine of
/// `raildyn calibrate`, commands/calibrate.hpp).
///
/// Problem: positive parameters p_i ∈ [lower_i, upper_i] (0 < lower < upper,
/// any unit), fitted as θ_i = ln p_i, minimising
///     S(θ) = ½ Σ_k r_k(e^θ)²
/// over the box ln lower ≤ θ ≤ ln upper. The residuals r(p) (m of them, any
/// fixed m ≥ number of parameters + 1) come from the caller's function.
///
/// Method: Levenberg–Marquardt with a trust region projected on the bounds
/// (Ceres Solver 2.1, DENSE_QR). The Jacobian ∂r/∂θ is by forward
/// differences with the step h = relative_step in θ (a relative step
/// e^h − 1 ≈ h of p), taken towards the interior at an upper bound (the model
/// is never evaluated outside the box). Multistart: start 0 is the caller's
/// start point; starts 1 … N−1 are the points 1 … N−1 of the Halton sequence
/// (bases 2, 3, 5, 7, 11, …) mapped onto the box in θ — deterministic, so a fit
/// is reproducible bit for bit. A start "reached the best optimum" when its
/// final cost S is within `same_optimum` (relative) of the smallest one, or
/// its end point within `same_point` (max |Δ ln p_i|) of the best end point.
///
/// Uncertainty at the best optimum θ̂ (Gauss–Newton): with J = ∂r/∂θ by
/// central differences (step covariance_step in θ) and the residual variance
/// s² = 2 S(θ̂) / (m − n),
///     Cov(θ̂) = s² (JᵀJ)⁻¹      (pseudo-inverse if JᵀJ is singular),
/// σ_i = √Cov_ii is the standard deviation of ln p_i, so the 1-σ interval of
/// p_i is [p̂_i e^{−σ_i}, p̂_i e^{σ_i}], and ρ_ij = Cov_ij / (σ_i σ_j). These are
/// valid for independent residuals of equal variance near a well-determined
/// optimum (the caller weights its residuals so that they are).

#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace raildyn {

/// One parameter's box and start value (same unit for all three; > 0).
struct LogParameter {
  double start = 1, lower = 0.1, upper = 10;
};

/// The residuals r(p) at the parameter values p (one per LogParameter, in
/// their unit). The size of the result must not change between calls. It may
/// throw NumericalError (the step is then refused and the trust region shrinks).
/// With LeastSquaresOptions::threads > 1 it is called from several threads at once.
using ResidualFunction = std::function<Eigen::VectorXd(const std::vector<double>& p)>;

struct LeastSquaresOptions {
  int starts = 8;                     ///< ≥ 1 (start 0 is LogParameter::start)
  int max_iterations = 100;           ///< per start
  int threads = 1;                    ///< ≥ 1 workers share the starts (the result does not depend on it)
  double relative_step = 1e-6;        ///< forward-difference step in θ = ln p
  double covariance_step = 1e-4;      ///< central-difference step in θ for the covariance Jacobian
  double same_optimum = 1e-6;         ///< relative cost tolerance of "reached the best optimum"
  double same_point = 1e-4;           ///< … or this distance max |Δθ_i| from the best end point
  double function_tolerance = 1e-10;  ///< Ceres: relative change of S that stops
  double parameter_tolerance = 1e-8;  ///< Ceres: relative change of θ that stops
};

/// One start of the multistart.
struct LeastSquaresStart {
  std::vector<double> start, end;  ///< parameter values (their unit)
  double cost = 0;                 ///< S at the end (NaN if the start point could not be evaluated)
  int iterations = 0;
  bool converged = false;  ///< Ceres reported CONVERGENCE
  bool best = false;       ///< reached the best optimum
};

struct LeastSquaresFit {
  std::vector<double> values;     ///< p̂ (their unit)
  std::vector<double> log_sigma;  ///< σ_i of ln p_i (+inf where the data do not determine it)
  std::vector<bool> at_bound;     ///< p̂_i within 1e-6 (in θ) of a bound
  Eigen::MatrixXd covariance;     ///< Cov(θ̂), n × n
  Eigen::MatrixXd correlation;    ///< ρ, n × n (NaN where σ is 0 or inf)
  double cost = 0;                ///< S(θ̂) = ½ Σ r²
  double residual_variance = 0;   ///< s²
  bool rank_deficient = false;    ///< JᵀJ singular (some combination of parameters is not determined)
  Eigen::VectorXd residuals;      ///< r(p̂)
  std::vector<LeastSquaresStart> starts;
  int starts_at_best = 0;
  long evaluations = 0;  ///< calls of the residual function in all
};

/// The first `count` points (index 1 … count) of the Halton sequence in
/// [0, 1)^dims (radical inverses in the first `dims` primes). dims ≤ 20.
std::vector<std::vector<double>> halton_points(int count, int dims);

/// Fits the parameters (see the file comment). @throws InputError for bad
/// boxes (lower ≤ 0, lower ≥ upper, start outside [lower, upper], starts < 1,
/// fewer residuals than parameters + 1), NumericalError if no start point can
/// be evaluated.
LeastSquaresFit fit_log_parameters(const ResidualFunction& residuals, const std::vector<LogParameter>& parameters,
                                   const LeastSquaresOptions& options = {});

/// The covariance part alone at p (for tests and for a fit at given values):
/// fills covariance, correlation, log_sigma, residual_variance, rank_deficient,
/// residuals and cost of `fit` from central differences at p.
void gauss_newton_covariance(const ResidualFunction& residuals, const std::vector<LogParameter>& parameters,
                             const std::vector<double>& p, const LeastSquaresOptions& options, LeastSquaresFit& fit);

}  // namespace raildyn
