#include "raildyn/solver/least_squares.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "raildyn/core/error.hpp"
#include "raildyn/core/parallel.hpp"

namespace raildyn {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The problem in θ = ln p, counting evaluations.
class LogProblem {
 public:
  LogProblem(const ResidualFunction& f, const std::vector<LogParameter>& par) : f_(f) {
    for (const LogParameter& q : par) {
      lo_.push_back(std::log(q.lower));
      hi_.push_back(std::log(q.upper));
    }
  }
  std::size_t size() const { return lo_.size(); }
  double lower(std::size_t i) const { return lo_[i]; }
  double upper(std::size_t i) const { return hi_[i]; }

  /// r(e^θ), θ clamped into the box (Ceres keeps it there; round-off of exp/log does not leave it).
  Eigen::VectorXd operator()(const double* theta) const {
    std::vector<double> p(size());
    for (std::size_t i = 0; i < size(); ++i) p[i] = std::exp(std::clamp(theta[i], lo_[i], hi_[i]));
    ++evaluations_;
    return f_(p);
  }
  long evaluations() const { return evaluations_.load(); }

 private:
  const ResidualFunction& f_;
  std::vector<double> lo_, hi_;
  mutable std::atomic<long> evaluations_{0};
};

/// Ceres cost: residuals and the forward-difference Jacobian in θ.
class LogCost final : public ceres::CostFunction {
 public:
  LogCost(const LogProblem& problem, int residuals, double step) : problem_(problem), step_(step) {
    set_num_residuals(residuals);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(problem.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t n = problem_.size();
    const int m = num_residuals();
    std::vector<double> theta(parameters[0], parameters[0] + n);
    Eigen::VectorXd r;
    if (!evaluate(theta.data(), r)) return false;
    std::copy(r.data(), r.data() + m, residuals);
    if (!jacobians || !jacobians[0]) return true;
    // Row-major m × n.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], m,
                                                                                         static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> t = theta;
      const double h = theta[i] + step_ <= problem_.upper(i) ? step_ : -step_;  // towards the interior
      t[i] += h;
      Eigen::VectorXd ri;
      if (!evaluate(t.data(), ri)) return false;
      J.col(static_cast<Eigen::Index>(i)) = (ri - r) / h;
    }
    return true;
  }

 private:
  bool evaluate(const double* theta, Eigen::VectorXd& r) const {
    try {
      r = problem_(theta);
    } catch (const NumericalError&) {
      return false;
    }
    if (r.size() != num_residuals())
      throw std::logic_error(fmt::format("least squares: the residual function returned {} values, expected {}",
                                         r.size(), num_residuals()));
    return r.allFinite();
  }

  const LogProblem& problem_;
  double step_;
};

double radical_inverse(long i, int base) {
  double f = 1, r = 0;
  while (i > 0) {
    f /= base;
    r += f * static_cast<double>(i % base);
    i /= base;
  }
  return r;
}

void check_parameters(const std::vector<LogParameter>& par, const LeastSquaresOptions& o) {
  if (par.empty()) throw InputError("least squares: no parameters to fit");
  for (std::size_t i = 0; i < par.size(); ++i) {
    const LogParameter& q = par[i];
    if (!(q.lower > 0) || !(q.lower < q.upper) || !std::isfinite(q.upper))
      throw InputError(fmt::format("least squares: parameter {}: bounds [{}, {}] must satisfy 0 < lower < upper", i,
                                   q.lower, q.upper));
    if (!(q.start >= q.lower && q.start <= q.upper))
      throw InputError(fmt::format("least squares: parameter {}: start {} outside the bounds [{}, {}]", i, q.start,
                                   q.lower, q.upper));
  }
  if (o.starts < 1) throw InputError(fmt::format("least squares: starts = {}: must be >= 1", o.starts));
}

}  // namespace

std::vector<std::vector<double>> halton_points(int count, int dims) {
  static constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71};
  if (dims < 1 || dims > 20) throw std::logic_error("halton_points: dims must be in 1 … 20");
  std::vector<std::vector<double>> out;
  for (int k = 1; k <= count; ++k) {
    std::vector<double> x(static_cast<std::size_t>(dims));
    for (int d = 0; d < dims; ++d) x[static_cast<std::size_t>(d)] = radical_inverse(k, kPrimes[d]);
    out.push_back(std::move(x));
  }
  return out;
}

void gauss_newton_covariance(const ResidualFunction& residuals, const std::vector<LogParameter>& parameters,
                             const std::vector<double>& p, const LeastSquaresOptions& options, LeastSquaresFit& fit) {
  const LogProblem problem(residuals, parameters);
  const std::size_t n = problem.size();
  std::vector<double> theta(n);
  for (std::size_t i = 0; i < n; ++i) theta[i] = std::log(p[i]);
  fit.residuals = problem(theta.data());
  const Eigen::Index m = fit.residuals.size();
  Eigen::MatrixXd J(m, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    // Central differences inside the box (one-sided at a bound).
    const double h = options.covariance_step;
    std::vector<double> a = theta, b = theta;
    a[i] = std::min(theta[i] + h, problem.upper(i));
    b[i] = std::max(theta[i] - h, problem.lower(i));
    J.col(static_cast<Eigen::Index>(i)) = (problem(a.data()) - problem(b.data())) / (a[i] - b[i]);
  }
  fit.cost = 0.5 * fit.residuals.squaredNorm();
  const double dof = static_cast<double>(m) - static_cast<double>(n);
  fit.residual_variance = 2 * fit.cost / dof;
  // Cov = s² (JᵀJ)⁻¹ = s² V Σ⁻² Vᵀ from the SVD of J (pseudo-inverse if singular).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double cut = sv.size() ? sv(0) * 1e-10 : 0;
  Eigen::VectorXd inv2 = Eigen::VectorXd::Zero(sv.size());
  fit.rank_deficient = false;
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    if (sv(k) > cut)
      inv2(k) = 1 / (sv(k) * sv(k));
    else
      fit.rank_deficient = true;
  }
  const Eigen::MatrixXd& V = svd.matrixV();
  fit.covariance = fit.residual_variance * V * inv2.asDiagonal() * V.transpose();
  const auto N = static_cast<Eigen::Index>(n);
  fit.log_sigma.assign(n, 0);
  for (Eigen::Index i = 0; i < N; ++i) {
    fit.log_sigma[static_cast<std::size_t>(i)] = std::sqrt(std::max(fit.covariance(i, i), 0.0));
    if (fit.rank_deficient) {
      // A parameter with a share in an undetermined direction is not determined.
      for (Eigen::Index k = 0; k < sv.size(); ++k)
        if (!(sv(k) > cut) && std::abs(V(i, k)) > 1e-6)
          fit.log_sigma[static_cast<std::size_t>(i)] = std::numeric_limits<double>::infinity();
    }
  }
  fit.correlation = Eigen::MatrixXd(N, N);
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = 0; j < N; ++j) {
      const double si = fit.log_sigma[static_cast<std::size_t>(i)], sj = fit.log_sigma[static_cast<std::size_t>(j)];
      fit.correlation(i, j) = (si > 0 && sj > 0 && std::isfinite(si) && std::isfinite(sj))
                                  ? fit.covariance(i, j) / (si * sj)
                                  : (i == j ? 1.0 : kNaN);
    }
}

LeastSquaresFit fit_log_parameters(const ResidualFunction& residuals, const std::vector<LogParameter>& parameters,
                                   const LeastSquaresOptions& options) {
  check_parameters(parameters, options);
  const LogProblem problem(residuals, parameters);
  const std::size_t n = problem.size();
  std::vector<double> theta0(n);
  for (std::size_t i = 0; i < n; ++i) theta0[i] = std::log(parameters[i].start);
  const Eigen::Index m = problem(theta0.data()).size();
  if (m < static_cast<Eigen::Index>(n) + 1)
    throw InputError(
        fmt::format("least squares: {} residuals for {} parameters: at least {} are needed (the residual "
                    "variance needs one more residual than parameters)",
                    m, n, n + 1));

  std::vector<std::vector<double>> starts{theta0};
  for (const auto& u : halton_points(options.starts - 1, static_cast<int>(n))) {
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = problem.lower(i) + u[i] * (problem.upper(i) - problem.lower(i));
    starts.push_back(std::move(t));
  }

  // The starts are independent: each writes its own slot (results do not depend on the thread count).
  LeastSquaresFit fit;
  fit.starts.resize(starts.size());
  parallel_chunks(starts.size(), 1, options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      std::vector<double> theta = starts[s];
      LeastSquaresStart& rec = fit.starts[s];
      for (double t : theta) rec.start.push_back(std::exp(t));
      ceres::Problem cp;
      cp.AddResidualBlock(new LogCost(problem, static_cast<int>(m), options.relative_step), nullptr, theta.data());
      for (std::size_t i = 0; i < n; ++i) {
        cp.SetParameterLowerBound(theta.data(), static_cast<int>(i), problem.lower(i));
        cp.SetParameterUpperBound(theta.data(), static_cast<int>(i), problem.upper(i));
      }
      ceres::Solver::Options co;
      co.minimizer_type = ceres::TRUST_REGION;
      co.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      co.linear_solver_type = ceres::DENSE_QR;
      co.max_num_iterations = options.max_iterations;
      co.function_tolerance = options.function_tolerance;
      co.parameter_tolerance = options.parameter_tolerance;
      co.gradient_tolerance = 1e-14;
      co.num_threads = 1;
      co.logging_type = ceres::SILENT;
      co.minimizer_progress_to_stdout = false;
      ceres::Solver::Summary summary;
      ceres::Solve(co, &cp, &summary);
      for (double t : theta) rec.end.push_back(std::exp(std::clamp(t, -700.0, 700.0)));
      rec.iterations = static_cast<int>(summary.iterations.size());
      rec.converged = summary.termination_type == ceres::CONVERGENCE;
      rec.cost = summary.IsSolutionUsable() ? summary.final_cost : kNaN;
    }
  });
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_index = 0;
  for (std::size_t s = 0; s < starts.size(); ++s)
    if (fit.starts[s].cost < best) {  // the first of equal costs: independent of the thread count
      best = fit.starts[s].cost;
      best_index = s;
    }
  if (!std::isfinite(best)) throw NumericalError("least squares: the residuals could not be evaluated at any start");
  const std::vector<double>& best_end = fit.starts[best_index].end;
  for (LeastSquaresStart& s : fit.starts) {
    // Same cost (relative), or the same point (in θ) where the cost is ≈ 0 and only round-off differs.
    double distance = 0;
    for (std::size_t i = 0; i < n; ++i) distance = std::max(distance, std::abs(std::log(s.end[i] / best_end[i])));
    s.best = s.cost <= best + options.same_optimum * best || distance < options.same_point;
    fit.starts_at_best += s.best ? 1 : 0;
  }
  fit.values = fit.starts[best_index].end;
  gauss_newton_covariance(residuals, parameters, fit.values, options, fit);
  fit.at_bound.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = std::log(fit.values[i]);
    fit.at_bound[i] = t - problem.lower(i) < 1e-6 || problem.upper(i) - t < 1e-6;
  }
  fit.evaluations = problem.evaluations() + 2 * static_cast<long>(n) + 1;  // + the covariance's
  return fit;
}

}  // namespace raildyn
