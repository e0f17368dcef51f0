#include "raildyn/solver/static_equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"

namespace raildyn {

namespace {

Eigen::VectorXd load_vector(const Track& track, const RailLoad& p) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(track.dofs());
  add_rail_load(p, 1.0, f);
  return f;
}

// The static equilibrium of a track with nonlinear supports (docs/theory.md
// §1.9): with Z = K⁻¹ [b_e] the responses to the elements' unit load pairs,
// W = Nᵀ Z and E = bᵀ Z, Newton's method over (q, δ, Δ) solves
//   K_v q + B P − f = 0,   Bᵀ q − H P + W R − r − δ = 0,   Δ − Wᵀ P + E R = 0,
// R = R_e(Δ_e) the static corrections (rate 0). Which voided sleepers touch
// is part of the solution (Newton on the piecewise-smooth laws).
CoupledState with_nonlinear_supports(const CoupledModel& m, double time, const std::vector<NonlinearElement>& el,
                                     const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& kt,
                                     const Eigen::MatrixXd& G, const Eigen::MatrixXd& H, const Eigen::MatrixXd& B,
                                     const Eigen::VectorXd& r, const Eigen::VectorXd& C) {
  const Track& track = m.track;
  const Vehicle& veh = m.vehicle;
  const int nt = track.dofs(), nv = veh.dofs(), nw = m.wheels(), ne = static_cast<int>(el.size());
  Eigen::MatrixXd bvec = Eigen::MatrixXd::Zero(nt, ne);
  for (int e = 0; e < ne; ++e) add_pattern(el[e], 1.0, bvec.col(e));
  const Eigen::MatrixXd Z = kt.solve(bvec);
  const Eigen::MatrixXd W = G.transpose() * bvec;  // = Nᵀ Z (K symmetric)
  Eigen::MatrixXd E = bvec.transpose() * Z;
  E = 0.5 * (E + E.transpose()).eval();
  std::vector<const SupportModel*> model(el.size());
  for (int e = 0; e < ne; ++e) model[e] = &element_model(track, el[e]);

  const double share = veh.load.sum() / nw;
  if (!(share > 0)) throw NumericalError("static equilibrium: the vehicle has no downward load");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nv), delta(nw), P(nw), D(nw), R(ne), DR(ne);
  for (int j = 0; j < nw; ++j) delta[j] = hertz_compression(C[j], share);
  // Start: the linear track's element compressions under the equal shares.
  Eigen::VectorXd dd = W.transpose() * Eigen::VectorXd::Constant(nw, share);

  const int n = nv + nw + ne;
  Eigen::VectorXd res(n);
  Eigen::MatrixXd J(n, n);
  bool converged = false;
  int it = 0;
  Eigen::Index worst = 0;
  for (; it < 200 && !converged; ++it) {
    for (int j = 0; j < nw; ++j) {
      const HertzForce h = hertz_force(C[j], delta[j]);
      P[j] = h.force;
      D[j] = h.stiffness;
    }
    for (int e = 0; e < ne; ++e) {
      const StepLawValue v = step_correction(*model[e], el[e].kind, 0.0, 0.0, dd[e]);
      R[e] = v.force;
      DR[e] = v.slope;
    }
    res.head(nv) = veh.stiffness * q + B * P - veh.load;
    res.segment(nv, nw) = B.transpose() * q - H * P + W * R - r - delta;
    res.tail(ne) = dd - W.transpose() * P + E * R;
    J.setZero();
    J.block(0, 0, nv, nv) = veh.stiffness;
    J.block(0, nv, nv, nw) = B * D.asDiagonal();
    J.block(nv, 0, nw, nv) = B.transpose();
    J.block(nv, nv, nw, nw) = -H * D.asDiagonal();
    J.block(nv, nv, nw, nw).diagonal().array() -= 1.0;
    J.block(nv, nv + nw, nw, ne) = W * DR.asDiagonal();
    J.block(nv + nw, nv, ne, nw) = -W.transpose() * D.asDiagonal();
    J.block(nv + nw, nv + nw, ne, ne) = E * DR.asDiagonal();
    J.block(nv + nw, nv + nw, ne, ne).diagonal().array() += 1.0;
    const Eigen::VectorXd step = -J.partialPivLu().solve(res);
    double alpha = 1.0;
    for (int j = 0; j < nw; ++j)
      if (delta[j] + alpha * step[nv + j] < 0.1 * delta[j]) alpha = 0.9 * delta[j] / -step[nv + j];
    q += alpha * step.head(nv);
    delta += alpha * step.segment(nv, nw);
    dd += alpha * step.tail(ne);
    const double wheel_step = step.segment(nv, nw).cwiseAbs().maxCoeff();
    const double element_step = step.tail(ne).cwiseAbs().maxCoeff(&worst);
    converged = alpha == 1.0 && wheel_step <= 1e-15 + 1e-12 * delta.cwiseAbs().maxCoeff() &&
                element_step <= 1e-15 + 1e-12 * dd.cwiseAbs().maxCoeff();
  }
  if (!converged)
    throw NumericalError(fmt::format(
        "static equilibrium: the Newton iteration of the contact and the nonlinear supports did not converge in {} "
        "iterations (the last update was largest at {})",
        it, describe(track, el[static_cast<std::size_t>(worst)])));

  CoupledState s;
  s.time = time;
  s.force.resize(nw);
  for (int j = 0; j < nw; ++j) {
    s.force[j] = hertz_force(C[j], delta[j]).force;
    if (!(s.force[j] > 0))
      throw NumericalError(fmt::format("static equilibrium: wheel '{}' carries no load", veh.wheels[j].name));
  }
  for (int e = 0; e < ne; ++e) R[e] = step_correction(*model[e], el[e].kind, 0.0, 0.0, dd[e]).force;
  s.compression = delta;
  s.track_u = G * s.force - Z * R;
  s.track_v = s.track_a = Eigen::VectorXd::Zero(nt);
  s.vehicle_u = q;
  s.vehicle_v = s.vehicle_a = Eigen::VectorXd::Zero(nv);
  return s;
}

/// K of the track, with non-reflecting ends (docs/theory.md §7.4) plus their
/// static stiffness Z_end(0) on the end DOFs: the track continues at rest
/// beyond them.
Eigen::SparseMatrix<double> static_stiffness(const Track& track) {
  if (track.spec().nonreflecting_ends.empty()) return track.stiffness();
  const NonreflectingEnds ends(track);
  std::vector<Eigen::Triplet<double>> z;
  for (int side = 0; side < 2; ++side) {
    const Eigen::MatrixXd k = ends.static_stiffness(side, kNonreflectingFar);
    const std::vector<int>& d = ends.dofs(side);
    for (std::size_t a = 0; a < d.size(); ++a)
      for (std::size_t b = 0; b < d.size(); ++b)
        z.emplace_back(d[a], d[b], k(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
  }
  Eigen::SparseMatrix<double> extra(track.dofs(), track.dofs());
  extra.setFromTriplets(z.begin(), z.end());
  return track.stiffness() + extra;
}

}  // namespace

CoupledState static_equilibrium(const CoupledModel& m, double time) {
  const Track& track = m.track;
  const Vehicle& veh = m.vehicle;
  const int nt = track.dofs(), nv = veh.dofs(), nw = m.wheels();

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> kt(static_stiffness(track));
  if (kt.info() != Eigen::Success) throw NumericalError("static equilibrium: track stiffness matrix is singular");

  std::vector<RailLoad> at(nw);
  Eigen::MatrixXd N(nt, nw), B(nv, nw);
  Eigen::VectorXd r(nw), C(nw);
  for (int j = 0; j < nw; ++j) {
    at[j] = m.wheel_load(j, time);
    N.col(j) = load_vector(track, at[j]);
    B.col(j) = veh.wheels[j].contact;
    r[j] = m.irregularity(j, time);
    C[j] = m.hertz_coefficient[j];
  }
  const Eigen::MatrixXd G = kt.solve(N);  // track response to unit contact forces
  Eigen::MatrixXd H = N.transpose() * G;  // rail compliance at the contacts
  for (int i = 0; i < nw; ++i)
    for (int j = 0; j < nw; ++j) H(i, j) += rail_load_bubble(track, at[i], at[j]);
  const std::vector<NonlinearElement> elements = nonlinear_elements(track);
  if (!elements.empty()) return with_nonlinear_supports(m, time, elements, kt, G, H, B, r, C);

  // Start: wheels share the vehicle's total load equally. A model with its own
  // contact springs (the distributed contact, theory §2.2: one-sided linear
  // springs, some of which carry nothing) uses their laws; Newton on the
  // piecewise-linear laws starts with every spring in contact.
  const ContactSpring* springs = m.contact_springs.empty() ? nullptr : m.contact_springs.data();
  const double share = veh.load.sum() / nw;
  if (!(share > 0)) throw NumericalError("static equilibrium: the vehicle has no downward load");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nv), delta(nw);
  for (int j = 0; j < nw; ++j)
    delta[j] = springs && springs[j].law != ContactLaw::hertz
                   ? springs[j].offset + share / springs[j].k
                   : hertz_compression(springs ? springs[j].c_h : C[j], share);
  auto law = [&](int j, double d) { return springs ? contact_force(springs[j], d) : hertz_force(C[j], d); };

  const int n = nv + nw;
  Eigen::VectorXd res(n), P(nw), D(nw);
  Eigen::MatrixXd J(n, n);
  bool converged = false;
  for (int it = 0; it < 200 && !converged; ++it) {
    for (int j = 0; j < nw; ++j) {
      const HertzForce h = law(j, delta[j]);
      P[j] = h.force;
      D[j] = h.stiffness;
    }
    res.head(nv) = veh.stiffness * q + B * P - veh.load;
    res.tail(nw) = B.transpose() * q - H * P - r - delta;
    J.setZero();
    J.topLeftCorner(nv, nv) = veh.stiffness;
    J.topRightCorner(nv, nw) = B * D.asDiagonal();
    J.bottomLeftCorner(nw, nv) = B.transpose();
    J.bottomRightCorner(nw, nw) = -H * D.asDiagonal();
    J.bottomRightCorner(nw, nw).diagonal().array() -= 1.0;
    const Eigen::VectorXd step = -J.partialPivLu().solve(res);
    // Keep every compression positive: shrink the step if needed.
    double alpha = 1.0;
    for (int j = 0; j < nw && !springs; ++j)
      if (delta[j] + alpha * step[nv + j] < 0.1 * delta[j]) alpha = 0.9 * delta[j] / -step[nv + j];
    q += alpha * step.head(nv);
    delta += alpha * step.tail(nw);
    converged = alpha == 1.0 && step.tail(nw).cwiseAbs().maxCoeff() <= 1e-15 + 1e-12 * delta.cwiseAbs().maxCoeff();
  }
  if (!converged) throw NumericalError("static equilibrium: Newton iteration did not converge");

  CoupledState s;
  s.time = time;
  s.force.resize(nw);
  for (int j = 0; j < nw; ++j) {
    s.force[j] = law(j, delta[j]).force;
    if (!springs && !(s.force[j] > 0))
      throw NumericalError(fmt::format("static equilibrium: wheel '{}' carries no load", veh.wheels[j].name));
  }
  if (springs && !(s.force.sum() > 0)) throw NumericalError("static equilibrium: no contact spring carries load");
  s.compression = delta;
  s.track_u = G * s.force;
  s.track_v = s.track_a = Eigen::VectorXd::Zero(nt);
  s.vehicle_u = q;
  s.vehicle_v = s.vehicle_a = Eigen::VectorXd::Zero(nv);
  return s;
}

}  // namespace raildyn
