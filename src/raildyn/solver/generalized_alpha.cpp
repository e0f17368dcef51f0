#include "raildyn/solver/generalized_alpha.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/contact_solve.hpp"
#include "raildyn/solver/deformed_contact.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"

namespace raildyn {

GeneralizedAlphaParameters GeneralizedAlphaParameters::chung_hulbert(double rho) {
  if (!(rho >= 0 && rho <= 1))
    throw InputError(fmt::format("generalized-alpha: spectral_radius = {} must be in [0, 1]", rho));
  GeneralizedAlphaParameters p;
  p.alpha_m = (2 * rho - 1) / (rho + 1);
  p.alpha_f = rho / (rho + 1);
  p.gamma = 0.5 - p.alpha_m + p.alpha_f;
  p.beta = 0.25 * (1 - p.alpha_m + p.alpha_f) * (1 - p.alpha_m + p.alpha_f);
  return p;
}

GeneralizedAlphaParameters GeneralizedAlphaParameters::hht(double rho) {
  if (!(rho >= 0.5 && rho <= 1))
    throw InputError(fmt::format("HHT-alpha: spectral_radius = {} must be in [0.5, 1]", rho));
  GeneralizedAlphaParameters p;
  p.alpha_m = 0;
  p.alpha_f = (1 - rho) / (1 + rho);
  p.gamma = 0.5 + p.alpha_f;
  p.beta = 0.25 * (1 + p.alpha_f) * (1 + p.alpha_f);
  return p;
}

double amplification_spectral_radius(const GeneralizedAlphaParameters& p, double omega_dt) {
  // L X_{n+1} = R X_n for X = (u, Δt v, Δt² a) of ü + ω² u = 0 (file comment of the header).
  const double w2 = omega_dt * omega_dt, b = p.beta, g = p.gamma, am = p.alpha_m, af = p.alpha_f;
  Eigen::Matrix3d L, R;
  L << 1, 0, -b, 0, 1, -g, w2 * (1 - af), 0, 1 - am;
  R << 1, 1, 0.5 - b, 0, 1, 1 - g, -w2 * af, 0, -am;
  const Eigen::Matrix3d A = L.partialPivLu().solve(R);
  return Eigen::EigenSolver<Eigen::Matrix3d>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

GeneralizedAlphaSolver::GeneralizedAlphaSolver(const CoupledModel& model, const TimeSettings& settings,
                                               const GeneralizedAlphaParameters& p)
    : m_(model), set_(settings), par_(p) {
  // The ends' discrete-time boundary is that of Newmark's average acceleration (theory §7.4).
  refuse_nonreflecting_ends(model.track.spec(), "scheme generalized_alpha");
  if (model.load_rule.spread())
    throw InputError(
        fmt::format("track.wheel_load = \"{}\" is available with scheme = \"newmark\" only (not generalized_alpha)",
                    model.load_rule.hat() ? "hat" : "element"));
  if (!(set_.time_step > 0)) throw InputError("generalized-alpha: time step must be > 0");
  deformed_ = has_deformed_contact(model);
  extra_.assign(static_cast<std::size_t>(model.wheels()), 0.0);
  const double tol = 1e-12;
  if (!(p.alpha_m <= p.alpha_f + tol && p.alpha_f <= 0.5 + tol) ||
      !(std::abs(p.gamma - (0.5 - p.alpha_m + p.alpha_f)) <= tol) ||
      !(p.beta >= 0.25 + 0.5 * (p.alpha_f - p.alpha_m) - tol))
    throw InputError(
        fmt::format("generalized-alpha: alpha_m = {}, alpha_f = {}, beta = {}, gamma = {} are not "
                    "unconditionally stable and second order (need alpha_m <= alpha_f <= 1/2, "
                    "gamma = 1/2 - alpha_m + alpha_f, beta >= 1/4 + (alpha_f - alpha_m)/2)",
                    p.alpha_m, p.alpha_f, p.beta, p.gamma));
  nc_ = NewmarkConstants(set_.time_step, p.beta, p.gamma);
  cm_ = (1 - p.alpha_m) / (1 - p.alpha_f);
  r_ = p.alpha_f / (1 - p.alpha_f);
  rm_ = p.alpha_m / (1 - p.alpha_f);

  const Track& t = m_.track;
  const Eigen::SparseMatrix<double> kt = t.stiffness() + nc_.a1 * t.damping() + (cm_ * nc_.a0) * t.mass();
  kt_.compute(kt);
  if (!kt_.info())
    throw NumericalError(
        "generalized-alpha: the track effective stiffness K + a1 C + a0 (1 - alpha_m)/(1 - alpha_f) "
        "M is not positive definite or numerically singular");
  supports_.setup(t, kt_, m_.wheels());
  const Vehicle& v = m_.vehicle;
  const int nw = m_.wheels();
  kv_.compute(v.stiffness + nc_.a1 * v.damping + (cm_ * nc_.a0) * v.mass);
  if (kv_.info() != Eigen::Success) throw NumericalError("generalized-alpha: vehicle effective stiffness is singular");
  bv_.resize(v.dofs(), nw);
  for (int j = 0; j < nw; ++j) bv_.col(j) = v.wheels[j].contact;
  hv_ = kv_.solve(bv_);
  vv_ = bv_.transpose() * hv_;
  z_.assign(nw, Eigen::Matrix<double, Eigen::Dynamic, 4>());
  element_.assign(nw, -1);
  hertz_.resize(nw);
  for (int j = 0; j < nw; ++j) hertz_[j] = m_.hertz_coefficient[j];
  at_.resize(nw);
}

void GeneralizedAlphaSolver::start(const CoupledState& initial) {
  const int nw = m_.wheels();
  check_state_sizes(m_, initial, "GeneralizedAlphaSolver::start");
  started_ = true;
  s_ = initial;
  t_start_ = initial.time;
  steps_ = 0;
  element_.assign(nw, -1);
  for (int j = 0; j < nw; ++j) at_[j] = m_.wheel_point(j, s_.time);
  if (supports_.active()) supports_.set_forces(m_.track, s_.track_u, s_.track_v);
}

void GeneralizedAlphaSolver::step() {
  if (!started_) throw std::logic_error("GeneralizedAlphaSolver::step() called before start()");
  const Track& t = m_.track;
  const Vehicle& v = m_.vehicle;
  const int n = t.dofs(), nw = m_.wheels();
  const double t1 = t_start_ + static_cast<double>(++steps_) * set_.time_step;
  const Eigen::VectorXd& u = s_.track_u;
  const Eigen::VectorXd& vel = s_.track_v;
  const Eigen::VectorXd& acc = s_.track_a;

  // 1. History load of the track (divided by 1 − αf):
  //    h = M (cm p − rm a) + C (q − r v) − r K u + r Σ_j N_j(x_j(t_n)) P_j(t_n),
  //    p = a0 u + a2 v + a3 a, q = a1 u + a4 v + a5 a; at_ still holds the wheels at t_n.
  work_ = cm_ * (nc_.a0 * u + nc_.a2 * vel + nc_.a3 * acc) - rm_ * acc;
  uhat_ = t.mass() * work_;
  work_ = nc_.a1 * u + nc_.a4 * vel + nc_.a5 * acc - r_ * vel;
  uhat_ += t.damping() * work_;
  uhat_ -= r_ * (t.stiffness() * u);
  for (int j = 0; j < nw; ++j)
    for (int k = 0; k < 4; ++k)
      if (at_[j].dofs[k] >= 0) uhat_[at_[j].dofs[k]] += r_ * s_.force[j] * at_[j].w[k];
  if (supports_.active()) supports_.add_load(uhat_, r_);  // r R_n of the nonlinear supports
  kt_.solve_in_place(uhat_);

  // 2. Unit-force responses K̂⁻¹ N_j(x_j(t₁)), recomputed when a wheel enters another element.
  //    With the wheel filter over a gap the contact point is chosen over the
  //    rail deformed as at t_n (solver/deformed_contact.hpp).
  const std::vector<RailInterpolation> at_n = deformed_ ? at_ : std::vector<RailInterpolation>{};
  for (int j = 0; j < nw; ++j) {
    if (deformed_) {
      const ContactChoice c = deformed_contact(m_, j, m_.global_x(j, t1), u, at_n, s_.force);
      extra_[static_cast<std::size_t>(j)] = c.extra;
      at_[j] = t.rail_at(c.x - m_.origin, m_.wheel_rail(j));
    } else {
      at_[j] = m_.wheel_point(j, t1);
    }
    if (at_[j].element != element_[j]) {
      z_[j].setZero(n, 4);
      for (int k = 0; k < 4; ++k)
        if (at_[j].dofs[k] >= 0) z_[j](at_[j].dofs[k], k) = 1.0;
      kt_.solve_in_place(z_[j]);
      element_[j] = at_[j].element;
    }
  }
  // Vehicle: K̂_v q̂ = (1 + r) f + M (cm p − rm q̈) + C (q − r q̇) − r K q − r B P(t_n).
  const Eigen::VectorXd& qu = s_.vehicle_u;
  const Eigen::VectorXd& qv = s_.vehicle_v;
  const Eigen::VectorXd& qa = s_.vehicle_a;
  wv_ = (1 + r_) * v.load;
  wv_.noalias() += v.mass * (cm_ * (nc_.a0 * qu + nc_.a2 * qv + nc_.a3 * qa) - rm_ * qa);
  wv_.noalias() += v.damping * (nc_.a1 * qu + nc_.a4 * qv + nc_.a5 * qa - r_ * qv);
  wv_.noalias() -= r_ * (v.stiffness * qu);
  if (nw > 0) wv_.noalias() -= r_ * (bv_ * s_.force);
  qhat_ = kv_.solve(wv_);

  // 3. Contact at the new time level, as NewmarkSolver.
  compliance_.resize(nw, nw);
  dhat_.resize(nw);
  for (int i = 0; i < nw; ++i) {
    dhat_[i] = v.wheels[i].contact.dot(qhat_) - t.rail_value(uhat_, at_[i]) - m_.irregularity(i, t1);
    if (deformed_) dhat_[i] -= extra_[static_cast<std::size_t>(i)];
    for (int j = 0; j < nw; ++j) {
      double track = 0;
      for (int k = 0; k < 4; ++k)
        if (at_[i].dofs[k] >= 0) track += at_[i].w[k] * z_[j].row(at_[i].dofs[k]).dot(at_[j].w);
      compliance_(i, j) = track + t.bubble(at_[i], at_[j]) + vv_(i, j);
    }
  }
  for (int i = 0; i < nw; ++i)
    for (int j = 0; j < i; ++j) compliance_(i, j) = compliance_(j, i) = 0.5 * (compliance_(i, j) + compliance_(j, i));
  delta_ = s_.compression;
  force_.resize(nw);
  if (supports_.active()) {
    iterations_ = supports_.solve(t, compliance_, dhat_, at_, z_, uhat_, u, vel, acc, nc_.a1, nc_.a4, nc_.a5, hertz_,
                                  delta_, force_, set_.contact_iterations, t1);
    supports_.add_response(uhat_);
  } else {
    const ContactSpring* springs = m_.contact_springs.empty() ? nullptr : m_.contact_springs.data();  // [contact] law
    const ContactSolveResult cr = solve_contact(compliance_, dhat_, hertz_, delta_, set_.contact_iterations, springs);
    iterations_ = cr.iterations;
    if (!cr.converged) throw NumericalError(fmt::format("contact Newton iteration did not converge at t = {} s", t1));
    for (int j = 0; j < nw; ++j)
      force_[j] = springs ? contact_force(springs[j], delta_[j]).force : hertz_force(hertz_[j], delta_[j]).force;
  }

  // 4. u₁ = û + Σ P_j Z_j N_j, q₁ = q̂ − K̂_v⁻¹ B P; then Newmark's a₁, v₁ (β, γ of the scheme).
  for (int j = 0; j < nw; ++j) {
    const Eigen::Vector4d c = force_[j] * at_[j].w;
    uhat_.noalias() += z_[j] * c;
  }
  if (nw > 0) qhat_.noalias() -= hv_ * force_;
  const double cv0 = set_.time_step * (1.0 - par_.gamma), cv1 = set_.time_step * par_.gamma;
  auto advance = [&](Eigen::VectorXd& x, Eigen::VectorXd& xv, Eigen::VectorXd& xa, const Eigen::VectorXd& x1) {
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double a1 = nc_.a0 * (x1[i] - x[i]) - nc_.a2 * xv[i] - nc_.a3 * xa[i];
      xv[i] += cv0 * xa[i] + cv1 * a1;
      xa[i] = a1;
      x[i] = x1[i];
    }
  };
  advance(s_.track_u, s_.track_v, s_.track_a, uhat_);
  advance(s_.vehicle_u, s_.vehicle_v, s_.vehicle_a, qhat_);
  s_.time = t1;
  s_.force = force_;
  s_.compression.swap(delta_);
  if (!s_.force.allFinite() || !s_.track_u.allFinite() || !s_.track_v.allFinite() || !s_.vehicle_u.allFinite() ||
      !s_.vehicle_v.allFinite())
    throw NumericalError(fmt::format("the solution is not finite at t = {} s", t1));
}

}  // namespace raildyn
