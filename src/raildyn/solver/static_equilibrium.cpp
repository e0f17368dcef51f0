#include "raildyn/solver/static_equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn {

namespace {

Eigen::VectorXd load_vector(const Track& track, const RailInterpolation& p) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(track.dofs());
  for (int k = 0; k < 4; ++k)
    if (p.dofs[k] >= 0) f[p.dofs[k]] += p.w[k];
  return f;
}

}  // namespace

CoupledState static_equilibrium(const CoupledModel& m, double time) {
  const Track& track = m.track;
  const Vehicle& veh = m.vehicle;
  const int nt = track.dofs(), nv = veh.dofs(), nw = m.wheels();

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> kt(track.stiffness());
  if (kt.info() != Eigen::Success) throw NumericalError("static equilibrium: track stiffness matrix is singular");

  std::vector<RailInterpolation> at(nw);
  Eigen::MatrixXd N(nt, nw), B(nv, nw);
  Eigen::VectorXd r(nw), C(nw);
  for (int j = 0; j < nw; ++j) {
    at[j] = track.rail_at(m.wheel_x(j, time));
    N.col(j) = load_vector(track, at[j]);
    B.col(j) = veh.wheels[j].contact;
    r[j] = m.irregularity(j, time);
    C[j] = m.hertz_coefficient[j];
  }
  const Eigen::MatrixXd G = kt.solve(N);  // track response to unit contact forces
  Eigen::MatrixXd H = N.transpose() * G;  // rail compliance at the contacts
  for (int i = 0; i < nw; ++i)
    for (int j = 0; j < nw; ++j) H(i, j) += track.bubble(at[i], at[j]);

  // Start: wheels share the vehicle's total load equally.
  const double share = veh.load.sum() / nw;
  if (!(share > 0)) throw NumericalError("static equilibrium: the vehicle has no downward load");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nv), delta(nw);
  for (int j = 0; j < nw; ++j) delta[j] = hertz_compression(C[j], share);

  const int n = nv + nw;
  Eigen::VectorXd res(n), P(nw), D(nw);
  Eigen::MatrixXd J(n, n);
  bool converged = false;
  for (int it = 0; it < 200 && !converged; ++it) {
    for (int j = 0; j < nw; ++j) {
      const HertzForce h = hertz_force(C[j], delta[j]);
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
    for (int j = 0; j < nw; ++j)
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
    s.force[j] = hertz_force(C[j], delta[j]).force;
    if (!(s.force[j] > 0))
      throw NumericalError(fmt::format("static equilibrium: wheel '{}' carries no load", veh.wheels[j].name));
  }
  s.compression = delta;
  s.track_u = G * s.force;
  s.track_v = s.track_a = Eigen::VectorXd::Zero(nt);
  s.vehicle_u = q;
  s.vehicle_v = s.vehicle_a = Eigen::VectorXd::Zero(nv);
  return s;
}

}  // namespace raildyn
