#include "raildyn/solver/support_coupling.hpp"

#include <fmt/format.h>

#include "raildyn/core/error.hpp"

namespace raildyn {

void SupportCoupling::setup(const Track& track, const BandedCholesky& kt, int wheels) {
  elements_ = nonlinear_elements(track);
  nw_ = wheels;
  const int ne = static_cast<int>(elements_.size());
  if (ne == 0) return;
  const int n = track.dofs();
  ze_.setZero(n, ne);
  for (int e = 0; e < ne; ++e) {
    Eigen::VectorXd col = Eigen::VectorXd::Zero(n);
    add_pattern(elements_[e], 1.0, col);
    kt.solve_in_place(col);
    ze_.col(e) = col;
  }
  bz_.resize(ne, ne);
  for (int e = 0; e < ne; ++e)
    for (int f = 0; f < ne; ++f) bz_(e, f) = element_compression(elements_[e], ze_.col(f));
  bz_ = 0.5 * (bz_ + bz_.transpose()).eval();
  all_.resize(nw_ + ne, nw_ + ne);
  yhat_.resize(nw_ + ne);
  y_.resize(nw_ + ne);
  w_.resize(ne);
  R_.setZero(ne);
  std::vector<const SupportModel*> models;
  std::vector<NonlinearKind> kinds;
  for (const NonlinearElement& e : elements_) {
    models.push_back(&element_model(track, e));
    kinds.push_back(e.kind);
  }
  solver_.resize(nw_, std::move(models), std::move(kinds));
}

int SupportCoupling::solve(const Track& t, const Eigen::MatrixXd& compliance, const Eigen::VectorXd& dhat,
                           const std::vector<RailInterpolation>& at,
                           const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 4>>& z, const Eigen::VectorXd& uhat,
                           const Eigen::VectorXd& u0, const Eigen::VectorXd& v0, const Eigen::VectorXd& a0, double a1,
                           double a4, double a5, const Eigen::VectorXd& hertz, Eigen::VectorXd& delta,
                           Eigen::VectorXd& P, int max_iterations, double t1) {
  const int ne = static_cast<int>(elements_.size()), nw = nw_;
  all_.topLeftCorner(nw, nw) = compliance;
  all_.bottomRightCorner(ne, ne) = bz_;
  for (int e = 0; e < ne; ++e) {
    const NonlinearElement& el = elements_[e];
    for (int i = 0; i < nw; ++i) {
      // N_iᵀ z_e, symmetric with b_eᵀ g_i = b_eᵀ Z_i N_i (round-off aside).
      double c = 0;
      for (int k = 0; k < 4; ++k)
        if (at[i].dofs[k] >= 0) c += at[i].w[k] * ze_(at[i].dofs[k], e);
      double c2 = 0;
      for (int k = 0; k < 4; ++k) {
        c2 += at[i].w[k] * element_compression(el, z[i].col(k));
      }
      all_(i, nw + e) = all_(nw + e, i) = -0.5 * (c + c2);
    }
    yhat_[nw + e] = element_compression(el, uhat);
    y_[nw + e] = element_compression(el, u0);
    w_[e] = a1 * y_[nw + e] + a4 * element_compression(el, v0) + a5 * element_compression(el, a0);
  }
  yhat_.head(nw) = dhat;
  y_.head(nw) = delta;
  const ContactSolveResult r = solver_.solve(all_, yhat_, hertz, a1, w_, y_, max_iterations);
  if (!r.converged) {
    const int k = solver_.worst();
    const std::string who = k >= nw && k < nw + ne ? describe(t, elements_[static_cast<std::size_t>(k - nw)])
                                                   : (k >= 0 ? fmt::format("wheel {}", k) : std::string("the contact"));
    throw NumericalError(
        fmt::format("the Newton iteration of the contact and the nonlinear supports did not converge at t = {} s "
                    "({} iterations; the last update was largest at {})",
                    t1, r.iterations, who));
  }
  delta = y_.head(nw);
  P = solver_.forces().head(nw);
  R_ = solver_.forces().tail(ne);
  return r.iterations;
}

void SupportCoupling::add_response(Eigen::VectorXd& u) const {
  if (!elements_.empty()) u.noalias() -= ze_ * R_;
}

void SupportCoupling::add_load(Eigen::VectorXd& f, double scale) const {
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    add_pattern(elements_[e], -scale * R_[static_cast<Eigen::Index>(e)], f);
  }
}

void SupportCoupling::set_forces(const Track& track, const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  for (std::size_t e = 0; e < elements_.size(); ++e)
    R_[static_cast<Eigen::Index>(e)] = correction_force(track, elements_[e], element_compression(elements_[e], u),
                                                        element_compression(elements_[e], v))
                                           .force;
}

}  // namespace raildyn
