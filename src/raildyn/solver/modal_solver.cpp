#include "raildyn/solver/modal_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/contact_solve.hpp"
#include "raildyn/solver/deformed_contact.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"

namespace raildyn {

namespace {

using cd = std::complex<double>;
constexpr double two_pi = 2 * std::numbers::pi;
const double nan = std::numeric_limits<double>::quiet_NaN();

/// φ1(z) = (e^z − 1)/z and φ2(z) = (e^z − 1 − z)/z², by their series for small |z|.
void phi_functions(cd z, cd& p1, cd& p2) {
  if (std::abs(z) < 0.1) {
    // φ1 = Σ zⁿ/(n+1)!, φ2 = Σ zⁿ/(n+2)!; |z|^14/14! < 1e-24.
    cd term1 = 1.0, term2 = 0.5;
    p1 = 0;
    p2 = 0;
    for (int n = 0; n < 14; ++n) {
      p1 += term1;
      p2 += term2;
      term1 *= z / static_cast<double>(n + 2);
      term2 *= z / static_cast<double>(n + 3);
    }
    return;
  }
  const cd e = std::exp(z);
  p1 = (e - 1.0) / z;
  p2 = (e - 1.0 - z) / (z * z);
}

/// The complex modes with |λ| ≤ 2π f_c (see ModalSettings::cutoff).
ComplexModes modes_below(const Track& t, double fc) {
  ComplexModeOptions o;
  o.f_min = 0;
  o.f_max = fc;
  const double wc = two_pi * fc;
  o.decay_max = std::min(2000.0, wc);  // the default depth; deepened below if pairs were seen deeper
  o.real_max = wc;
  for (;;) {
    ComplexModes r = complex_modes(t, o);
    if (r.deeper_pairs_seen == 0 || o.decay_max >= wc) return r;
    o.decay_max = std::min(4 * o.decay_max, wc);
  }
}

}  // namespace

namespace {

void check_settings(const ModalSettings& set) {
  const double dt = set.time.time_step, b = set.time.beta, g = set.time.gamma;
  if (!(dt > 0)) throw InputError("modal solver: time step must be > 0");
  if (!(b > 0 && b <= 0.5) || !(g >= 0.5 && g <= 1.0) || !(2 * b >= g))
    throw InputError("modal solver: the vehicle's Newmark parameters need 2 beta >= gamma >= 0.5");
  if (!(set.cutoff >= 0) || !std::isfinite(set.cutoff))
    throw InputError("modal solver: cutoff must be >= 0 and finite");
  if (set.count < 0) throw InputError("modal solver: count must be >= 0");
  if (set.cutoff == 0 && set.count == 0) throw InputError("modal solver: give a cut-off frequency or a mode count");
}

}  // namespace

ComplexModes ModalSolver::track_modes(const Track& t, const ModalSettings& set) {
  check_settings(set);
  if (set.cutoff > 0) return modes_below(t, set.cutoff);
  for (double fc = 1000;; fc *= 2) {
    ComplexModes cm = modes_below(t, fc);
    if (static_cast<int>(cm.pairs.size() + cm.real.size()) >= set.count) return cm;
    if (fc > 1e7)
      throw NumericalError(fmt::format("modal solver: the track has fewer than {} modes below {} Hz", set.count, fc));
  }
}

namespace {

// The modal scheme superposes the modes of a linear track: a nonlinear
// support (its force is not a linear function of the modal coordinates) is
// refused before any mode is computed.
void refuse_nonlinear_supports(const Track& t) {
  const std::vector<NonlinearElement> e = nonlinear_elements(t);
  if (e.empty()) return;
  throw InputError(fmt::format(
      "[solver] scheme = \"modal\": the track has {} nonlinear support element(s) (the first: {}, a "
      "[[track.void]] or a [track.pad] model = \"table\"/\"bilinear\"); the modal scheme superposes the modes "
      "of a linear track: use scheme = \"newmark\" or \"generalized_alpha\", which solve the nonlinear supports "
      "with the contact in every step",
      e.size(), describe(t, e.front())));
}

// The element wheel load (track/rail_load.hpp) is implemented for the direct
// Newmark scheme only.
void refuse_spread_load(const CoupledModel& m) {
  if (m.load_rule.spread())
    throw InputError(fmt::format("track.wheel_load = \"{}\" is available with scheme = \"newmark\" only (not modal)",
                                 m.load_rule.hat() ? "hat" : "element"));
  // The contact over the deformed rail needs the rail's deflection at the
  // candidate contact points, which the modal scheme does not compute.
  if (has_deformed_contact(m))
    throw InputError(
        "contact.contact_filter = \"wheel\" on a rail with a joint gap (the contact over the deformed rail, "
        "docs/theory.md §3.11) is available with scheme = \"newmark\" or \"generalized_alpha\", not modal");
}

}  // namespace

ModalSolver::ModalSolver(const CoupledModel& model, const ModalSettings& settings) : m_(model), set_(settings) {
  refuse_nonreflecting_ends(model.track.spec(), "scheme modal");
  refuse_nonlinear_supports(model.track);
  refuse_spread_load(model);
  init(track_modes(model.track, settings));
}

ModalSolver::ModalSolver(const CoupledModel& model, const ModalSettings& settings, const ComplexModes& modes)
    : m_(model), set_(settings) {
  check_settings(settings);
  refuse_nonreflecting_ends(model.track.spec(), "scheme modal");
  refuse_nonlinear_supports(model.track);
  refuse_spread_load(model);
  init(modes);
}

void ModalSolver::init(const ComplexModes& cm) {
  const double dt = set_.time.time_step;
  const Track& t = m_.track;
  // 1. The modes inside the cut-off, then the `count` of lowest |λ|.
  const double wc = set_.cutoff > 0 ? two_pi * set_.cutoff : HUGE_VAL;
  std::vector<ComplexMode> all;
  for (const ComplexMode& p : cm.pairs)
    if (p.lambda.imag() <= wc) all.push_back(p);
  for (const ComplexMode& r : cm.real)
    if (-r.lambda.real() <= wc) all.push_back(r);
  if (set_.count > 0 && static_cast<int>(all.size()) > set_.count) {
    std::stable_sort(all.begin(), all.end(), [](const ComplexMode& a, const ComplexMode& c) {
      return std::abs(a.lambda) < std::abs(c.lambda);
    });
    all.resize(static_cast<std::size_t>(set_.count));
  }
  std::stable_partition(all.begin(), all.end(), [](const ComplexMode& m) { return !m.overdamped(); });
  modes_ = std::move(all);
  nm_ = static_cast<int>(modes_.size());
  pairs_ = static_cast<int>(
      std::count_if(modes_.begin(), modes_.end(), [](const ComplexMode& m) { return !m.overdamped(); }));
  if (nm_ == 0) throw NumericalError(fmt::format("modal solver: no track mode below {} Hz", set_.cutoff));

  const int n = t.dofs();
  phi_.resize(n, nm_);
  lambda_.resize(nm_);
  weight_.resize(nm_);
  for (int k = 0; k < nm_; ++k) {
    phi_.col(k) = modes_[k].shape;
    lambda_[k] = modes_[k].lambda;
    weight_[k] = modes_[k].overdamped() ? 1.0 : 2.0;
  }
  inv_lambda_ = lambda_.cwiseInverse();
  e_.resize(nm_);
  c0_.resize(nm_);
  c1_.resize(nm_);
  for (int k = 0; k < nm_; ++k) {
    cd p1, p2;
    const cd z = lambda_[k] * dt;
    phi_functions(z, p1, p2);
    e_[k] = std::exp(z);
    c1_[k] = dt * p2;
    c0_[k] = dt * (p1 - p2);
  }
  g_ = set_.residual ? Eigen::VectorXcd(c1_ + inv_lambda_) : c1_;
  wc_ = weight_.cast<cd>();
  wg_ = wc_.cwiseProduct(g_);

  if (set_.residual) {
    kstat_.compute(t.stiffness());
    if (kstat_.info() != Eigen::Success)
      throw NumericalError("modal solver: the track stiffness K is singular (residual correction)");
  }

  // 2. Vehicle: Newmark as in NewmarkSolver.
  nc_ = NewmarkConstants(set_.time);
  const Vehicle& v = m_.vehicle;
  const int nw = m_.wheels();
  kv_.compute(v.stiffness + nc_.a1 * v.damping + nc_.a0 * v.mass);
  if (kv_.info() != Eigen::Success) throw NumericalError("modal solver: vehicle effective stiffness is singular");
  Eigen::MatrixXd B(v.dofs(), nw);
  for (int j = 0; j < nw; ++j) B.col(j) = v.wheels[j].contact;
  hv_ = kv_.solve(B);
  vv_ = B.transpose() * hv_;

  zs_.assign(nw, Eigen::Matrix<double, Eigen::Dynamic, 4>());
  phie_.assign(nw, Eigen::Matrix<cd, Eigen::Dynamic, 4>());
  element_.assign(nw, -1);
  n_.resize(nm_, nw);
  hertz_.resize(nw);
  for (int j = 0; j < nw; ++j) hertz_[j] = m_.hertz_coefficient[j];
  at_.resize(nw);
  compliance_.resize(nw, nw);
  dhat_.resize(nw);
}

double ModalSolver::highest_mode_frequency() const {
  double f = 0;
  for (const ComplexMode& m : modes_) f = std::max(f, m.natural_frequency());
  return f;
}

void ModalSolver::set_output_dofs(std::vector<int> dofs) {
  for (int d : dofs)
    if (d < 0 || d >= m_.track.dofs()) throw std::logic_error("ModalSolver::set_output_dofs: DOF out of range");
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  out_ = std::move(dofs);
  all_dofs_ = out_.empty();
  phi_out_.resize(static_cast<Eigen::Index>(out_.size()), nm_);
  for (std::size_t i = 0; i < out_.size(); ++i) phi_out_.row(static_cast<Eigen::Index>(i)) = phi_.row(out_[i]);
}

void ModalSolver::enter_element(int j) {
  const RailInterpolation& a = at_[j];
  phie_[j].setZero(nm_, 4);
  for (int k = 0; k < 4; ++k)
    if (a.dofs[k] >= 0) phie_[j].col(k) = phi_.row(a.dofs[k]).transpose();
  if (set_.residual) {
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(m_.track.dofs(), 4);
    for (int k = 0; k < 4; ++k)
      if (a.dofs[k] >= 0) unit(a.dofs[k], k) = 1.0;
    zs_[j] = kstat_.solve(unit);
  }
  element_[j] = a.element;
}

void ModalSolver::start(const CoupledState& initial) {
  const int nw = m_.wheels();
  const Track& t = m_.track;
  check_state_sizes(m_, initial, "ModalSolver::start");
  started_ = true;
  s_ = initial;
  t_start_ = initial.time;
  steps_ = 0;
  std::fill(element_.begin(), element_.end(), -1);
  // Projection of the state [u₀; v₀] on the modes (bi-orthogonality ψ_kᵀ[[C, M], [M, 0]]ψ_l = δ_kl).
  const Eigen::VectorXd cm = t.damping() * initial.track_u + t.mass() * initial.track_v;
  const Eigen::VectorXd mu = t.mass() * initial.track_u;
  eta_ = phi_.transpose() * cm.cast<cd>() + lambda_.cwiseProduct(phi_.transpose() * mu.cast<cd>());
  // Wheel points, modal load and residual at t₀.
  for (int j = 0; j < nw; ++j) {
    at_[j] = m_.wheel_point(j, s_.time);
  }
  // The element set-up of step() (positions at t₀).
  for (int j = 0; j < nw; ++j) {
    enter_element(j);
    n_.col(j).noalias() = phie_[j] * at_[j].w.cast<cd>();
  }
  p0_.noalias() = n_ * initial.force.cast<cd>();
  p1_ = p0_;
  res_prev_.resize(0);
  s_.track_u.setConstant(nan);
  s_.track_v.setConstant(nan);
  s_.track_a.setConstant(nan);
  fill_track(initial.force);
  res_prev_ = res_now_;
  if (all_dofs_) {
    // At the initial time the given state is kept as it is (the modal
    // representation reproduces a static state to round-off).
    s_.track_u = initial.track_u;
    s_.track_v = initial.track_v;
    s_.track_a = initial.track_a;
  }
}

void ModalSolver::fill_track(const Eigen::VectorXd& P) {
  const Track& t = m_.track;
  const int nw = m_.wheels();
  // Modal parts: u = Re Σ w φ (η + p/λ) (+ K⁻¹f), v = Re Σ w λ φ η (+ residual rate),
  // a = Re Σ w λ φ (λη + p). The residual displacement is Re Σ w φ p/λ + K⁻¹ f.
  Eigen::VectorXcd &xu = xu_, &xv = xv_, &xa = xa_, &xr = xr_;
  xu = wc_.cwiseProduct(eta_);
  xv = xu.cwiseProduct(lambda_);
  xa = xv.cwiseProduct(lambda_) + wc_.cwiseProduct(lambda_.cwiseProduct(p1_));
  if (set_.residual) {
    xr = wc_.cwiseProduct(p1_.cwiseProduct(inv_lambda_));
  } else {
    xr.setZero(nm_);
  }
  // Static part K⁻¹ f at DOF d: Σ_j (Zs_j.row(d) · w_j) P_j.
  auto stat = [&](int d) {
    double s = 0;
    if (!set_.residual) return 0.0;
    for (int j = 0; j < nw; ++j) s += zs_[j].row(d).dot(at_[j].w) * P[j];
    return s;
  };
  const double dt = set_.time.time_step;
  if (all_dofs_) {
    const int n = t.dofs();
    res_now_ = (phi_ * xr).real();
    if (set_.residual)
      for (int j = 0; j < nw; ++j) res_now_.noalias() += zs_[j] * (at_[j].w * P[j]);
    s_.track_u = (phi_ * xu).real() + res_now_;
    s_.track_v = (phi_ * xv).real();
    if (res_prev_.size() == n) s_.track_v += (res_now_ - res_prev_) / dt;
    s_.track_a = (phi_ * xa).real();
  } else {
    const Eigen::Index no = static_cast<Eigen::Index>(out_.size());
    res_now_.noalias() = (phi_out_ * xr).real();
    for (Eigen::Index i = 0; i < no; ++i) res_now_[i] += stat(out_[static_cast<std::size_t>(i)]);
    Eigen::VectorXd &u = ou_, &v = ov_, &a = oa_;
    u.noalias() = (phi_out_ * xu).real();
    u += res_now_;
    v.noalias() = (phi_out_ * xv).real();
    if (res_prev_.size() == no) v += (res_now_ - res_prev_) / dt;
    a.noalias() = (phi_out_ * xa).real();
    for (Eigen::Index i = 0; i < no; ++i) {
      const int d = out_[static_cast<std::size_t>(i)];
      s_.track_u[d] = u[i];
      s_.track_v[d] = v[i];
      s_.track_a[d] = a[i];
    }
    // Displacement of the wheels' element DOFs (the rail under the wheels).
    for (int j = 0; j < nw; ++j)
      for (int k = 0; k < 4; ++k) {
        const int d = at_[j].dofs[k];
        if (d < 0) continue;
        s_.track_u[d] = (phie_[j].col(k).transpose() * xu).real().value() +
                        (phie_[j].col(k).transpose() * xr).real().value() + stat(d);
      }
  }
}

void ModalSolver::step() {
  if (!started_) throw std::logic_error("ModalSolver::step() called before start()");
  const Track& t = m_.track;
  const Vehicle& v = m_.vehicle;
  const int nw = m_.wheels();
  const double t1 = t_start_ + static_cast<double>(++steps_) * set_.time.time_step;

  // Track entries of the previous wheel elements that are not output DOFs: no longer computed.
  if (!all_dofs_)
    for (int j = 0; j < nw; ++j)
      for (int k = 0; k < 4; ++k) {
        const int d = at_[j].dofs[k];
        if (d >= 0 && !std::binary_search(out_.begin(), out_.end(), d)) s_.track_u[d] = nan;
      }

  // 1. Wheel points at t₁; mode values n_jk = N_jᵀ φ_k; element data on entering an element.
  for (int j = 0; j < nw; ++j) {
    at_[j] = m_.wheel_point(j, t1);
    if (at_[j].element != element_[j]) enter_element(j);
    n_.col(j).noalias() = phie_[j] * at_[j].w.cast<cd>();
  }

  // 2. Free modal response η̂ = e^{λh} η₀ + c0 p₀ (no load at t₁ yet).
  hat_ = e_.cwiseProduct(eta_) + c0_.cwiseProduct(p0_);

  // Vehicle history response (Newmark).
  tmp_v_ = v.load + v.mass * (nc_.a0 * s_.vehicle_u + nc_.a2 * s_.vehicle_v + nc_.a3 * s_.vehicle_a) +
           v.damping * (nc_.a1 * s_.vehicle_u + nc_.a4 * s_.vehicle_v + nc_.a5 * s_.vehicle_a);
  qhat_ = kv_.solve(tmp_v_);

  // 3. Contact at the new time level.
  for (int i = 0; i < nw; ++i) {
    const double w_free = (wc_.cwiseProduct(n_.col(i)).transpose() * hat_).real().value();
    dhat_[i] = v.wheels[i].contact.dot(qhat_) - w_free - m_.irregularity(i, t1);
    for (int j = 0; j <= i; ++j) {
      double a = (wg_.cwiseProduct(n_.col(i)).transpose() * n_.col(j)).real().value();
      if (set_.residual)
        for (int k = 0; k < 4; ++k)
          if (at_[i].dofs[k] >= 0) a += at_[i].w[k] * zs_[j].row(at_[i].dofs[k]).dot(at_[j].w);
      a += 0.5 * (t.bubble(at_[i], at_[j]) + t.bubble(at_[j], at_[i]));
      a += 0.5 * (vv_(i, j) + vv_(j, i));
      compliance_(i, j) = compliance_(j, i) = a;
    }
  }
  delta_ = s_.compression;
  const ContactSpring* springs = m_.contact_springs.empty() ? nullptr : m_.contact_springs.data();  // [contact] law
  const ContactSolveResult cr =
      solve_contact(compliance_, dhat_, hertz_, delta_, set_.time.contact_iterations, springs);
  iterations_ = cr.iterations;
  if (!cr.converged) throw NumericalError(fmt::format("contact Newton iteration did not converge at t = {} s", t1));
  s_.force.resize(nw);
  for (int j = 0; j < nw; ++j)
    s_.force[j] = springs ? contact_force(springs[j], delta_[j]).force : hertz_force(hertz_[j], delta_[j]).force;
  const Eigen::VectorXd& P = s_.force;

  // 4. Modal update with the load at t₁; vehicle as Newmark.
  p1_.noalias() = n_ * P.cast<cd>();
  eta_ = hat_ + c1_.cwiseProduct(p1_);
  qhat_.noalias() -= hv_ * P;
  work_v_ = nc_.a0 * (qhat_ - s_.vehicle_u) - nc_.a2 * s_.vehicle_v - nc_.a3 * s_.vehicle_a;
  s_.vehicle_v += set_.time.time_step * ((1.0 - set_.time.gamma) * s_.vehicle_a + set_.time.gamma * work_v_);
  s_.vehicle_a.swap(work_v_);
  s_.vehicle_u.swap(qhat_);
  s_.time = t1;
  s_.compression.swap(delta_);
  res_prev_.swap(res_now_);
  fill_track(P);
  p0_.swap(p1_);
  p1_ = p0_;  // (fill_track used p1 = the load at t₁)
  if (!P.allFinite() || !eta_.allFinite() || !s_.vehicle_u.allFinite())
    throw NumericalError(fmt::format("the solution is not finite at t = {} s", t1));
}

}  // namespace raildyn
