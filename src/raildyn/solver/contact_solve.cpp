#include "raildyn/solver/contact_solve.hpp"

#include <cmath>

#include "raildyn/contact/hertz.hpp"

namespace raildyn {

ContactSolveResult solve_contact(const Eigen::MatrixXd& A, const Eigen::VectorXd& dhat, const Eigen::VectorXd& hertz,
                                 Eigen::VectorXd& delta, int max_iterations) {
  const int n = static_cast<int>(dhat.size());
  ContactSolveResult result;
  if (n == 0) {
    result.converged = true;
    return result;
  }
  const Eigen::MatrixXd Ainv = A.inverse();  // n_w × n_w, tiny
  Eigen::VectorXd P(n), D(n), g(n), step(n), trial(n);
  auto potential = [&](const Eigen::VectorXd& d) {
    const Eigen::VectorXd e = d - dhat;
    double phi = 0.5 * e.dot(Ainv * e);
    for (int j = 0; j < n; ++j)
      if (d[j] > 0) phi += 0.4 * hertz[j] * d[j] * d[j] * std::sqrt(d[j]);
    return phi;
  };
  for (int it = 1; it <= max_iterations; ++it) {
    for (int j = 0; j < n; ++j) {
      const HertzForce h = hertz_force(hertz[j], delta[j]);
      P[j] = h.force;
      D[j] = h.stiffness;
    }
    g = Ainv * (delta - dhat) + P;
    Eigen::MatrixXd H = Ainv;
    H.diagonal() += D;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() != Eigen::Success) break;  // not positive definite: reported as not converged
    step = -llt.solve(g);
    result.iterations = it;
    // Converged when the full Newton step is at round-off level.
    if (step.cwiseAbs().maxCoeff() <= 1e-15 + 1e-13 * delta.cwiseAbs().maxCoeff()) {
      delta += step;
      result.converged = true;
      break;
    }
    // Backtracking on Φ (with a round-off allowance); near the solution the
    // full Newton step is always taken.
    double alpha = 1.0;
    const double phi0 = potential(delta), slope = g.dot(step);
    for (int k = 0; k < 60; ++k) {
      trial = delta + alpha * step;
      if (potential(trial) <= phi0 + 1e-4 * alpha * slope + 1e-14 * std::abs(phi0)) break;
      alpha *= 0.5;
    }
    delta = trial;
  }
  return result;
}

}  // namespace raildyn
