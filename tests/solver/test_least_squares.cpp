// Tests of the bounded log-parameter least squares (solver/least_squares.hpp):
// exact recovery of a noise-free model, the Gauss–Newton covariance against
// the closed form of linear regression, bounds respected, multistart on a
// problem with two minima, the Halton points, and bad boxes.

#include "raildyn/solver/least_squares.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "raildyn/core/error.hpp"

namespace {

using raildyn::fit_log_parameters;
using raildyn::LeastSquaresOptions;
using raildyn::LogParameter;

/// y(t) = a e^{−b t} at t = 0 … 2.
std::vector<double> times() {
  std::vector<double> t;
  for (int k = 0; k < 30; ++k) t.push_back(2.0 * k / 29);
  return t;
}

TEST(LeastSquares, RecoversExponentialWithoutNoise) {
  const auto t = times();
  const double a = 3.0, b = 1.7;
  auto f = [&](const std::vector<double>& p) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k)
      r(static_cast<Eigen::Index>(k)) = p[0] * std::exp(-p[1] * t[k]) - a * std::exp(-b * t[k]);
    return r;
  };
  LeastSquaresOptions o;
  o.starts = 3;
  const auto fit = fit_log_parameters(f, {{1.0, 0.1, 100.0}, {0.5, 0.01, 10.0}}, o);
  EXPECT_NEAR(fit.values[0], a, 1e-7 * a);
  EXPECT_NEAR(fit.values[1], b, 1e-7 * b);
  EXPECT_EQ(fit.starts.size(), 3u);
  EXPECT_EQ(fit.starts_at_best, 3);
  EXPECT_LT(fit.cost, 1e-14);
}

// A model linear in θ = ln p: r_k = θ_0 + θ_1 x_k − y_k. The Gauss–Newton
// covariance is then exact: s² (XᵀX)⁻¹ of ordinary least squares.
TEST(LeastSquares, CovarianceEqualsLinearRegression) {
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> x, y;
  for (int k = 0; k < 25; ++k) {
    x.push_back(0.2 * k - 2);
    y.push_back(std::log(2.0) + 0.5 * x.back() + noise(gen));
  }
  auto f = [&](const std::vector<double>& p) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(x.size()));
    for (std::size_t k = 0; k < x.size(); ++k)
      r(static_cast<Eigen::Index>(k)) = std::log(p[0]) + std::log(p[1]) * x[k] - y[k];
    return r;
  };
  const auto fit = fit_log_parameters(f, {{1.0, 0.01, 100.0}, {1.0, 0.01, 100.0}});
  Eigen::MatrixXd X(static_cast<Eigen::Index>(x.size()), 2);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(x.size()));
  for (std::size_t k = 0; k < x.size(); ++k) {
    X(static_cast<Eigen::Index>(k), 0) = 1;
    X(static_cast<Eigen::Index>(k), 1) = x[k];
    Y(static_cast<Eigen::Index>(k)) = y[k];
  }
  const Eigen::VectorXd beta = (X.transpose() * X).ldlt().solve(X.transpose() * Y);
  const double s2 = (X * beta - Y).squaredNorm() / (static_cast<double>(x.size()) - 2);
  const Eigen::MatrixXd cov = s2 * (X.transpose() * X).inverse();
  EXPECT_NEAR(std::log(fit.values[0]), beta(0), 1e-8);
  EXPECT_NEAR(std::log(fit.values[1]), beta(1), 1e-8);
  EXPECT_NEAR(fit.residual_variance, s2, 1e-8 * s2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(fit.covariance(i, j), cov(i, j), 1e-6 * cov(i, i));
  EXPECT_NEAR(fit.correlation(0, 1), cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)), 1e-6);
  EXPECT_FALSE(fit.rank_deficient);
}

TEST(LeastSquares, StaysInsideBoundsAndFlagsThem) {
  auto f = [](const std::vector<double>& p) {
    if (p[0] > 2.0 + 1e-12 || p[0] < 0.5 - 1e-12) throw std::logic_error("evaluated outside the box");
    Eigen::VectorXd r(3);
    r << p[0] - 5.0, 0.1 * (p[0] - 5.0), 0.0;  // optimum 5 is beyond the upper bound 2
    return r;
  };
  const auto fit = fit_log_parameters(f, {{1.0, 0.5, 2.0}});
  EXPECT_NEAR(fit.values[0], 2.0, 1e-9);
  EXPECT_TRUE(fit.at_bound[0]);
}

// r = (ln p − 1)(ln p + 1.5) has zeros at ln p = 1 and ln p = −1.5; a second
// residual makes the first one the better minimum (cost 0 vs > 0).
TEST(LeastSquares, MultistartFindsTheBetterOfTwoMinima) {
  auto f = [](const std::vector<double>& p) {
    const double t = std::log(p[0]);
    Eigen::VectorXd r(2);
    r << (t - 1) * (t + 1.5), 0.3 * (t - 1);
    return r;
  };
  LeastSquaresOptions o;
  o.starts = 1;
  const auto local = fit_log_parameters(f, {{std::exp(-2.0), std::exp(-3.0), std::exp(3.0)}}, o);
  EXPECT_LT(std::log(local.values[0]), 0.0);  // trapped near −1.5 from the left
  o.starts = 8;
  const auto multi = fit_log_parameters(f, {{std::exp(-2.0), std::exp(-3.0), std::exp(3.0)}}, o);
  EXPECT_NEAR(std::log(multi.values[0]), 1.0, 1e-6);
  EXPECT_GE(multi.starts_at_best, 1);
  EXPECT_LT(multi.starts_at_best, 8);
  EXPECT_FALSE(multi.starts[0].best);
}

TEST(LeastSquares, HaltonPointsAreTheRadicalInverses) {
  const auto h = raildyn::halton_points(4, 2);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_DOUBLE_EQ(h[0][0], 0.5);
  EXPECT_DOUBLE_EQ(h[1][0], 0.25);
  EXPECT_DOUBLE_EQ(h[2][0], 0.75);
  EXPECT_DOUBLE_EQ(h[0][1], 1.0 / 3);
  EXPECT_DOUBLE_EQ(h[1][1], 2.0 / 3);
  EXPECT_DOUBLE_EQ(h[2][1], 1.0 / 9);
}

TEST(LeastSquares, RejectsBadBoxes) {
  auto f = [](const std::vector<double>& p) { return Eigen::VectorXd::Constant(4, p[0]); };
  EXPECT_THROW(fit_log_parameters(f, {{1.0, 2.0, 0.5}}), raildyn::InputError);   // inverted
  EXPECT_THROW(fit_log_parameters(f, {{3.0, 0.5, 2.0}}), raildyn::InputError);   // start outside
  EXPECT_THROW(fit_log_parameters(f, {{1.0, -1.0, 2.0}}), raildyn::InputError);  // lower ≤ 0
  auto g = [](const std::vector<double>& p) { return Eigen::VectorXd::Constant(1, p[0]); };
  EXPECT_THROW(fit_log_parameters(g, {{1.0, 0.5, 2.0}}), raildyn::InputError);  // too few residuals
}

}  // namespace
