#pragma once
// Runs of an assembled model for the wheel-contact tests (issue 18 §2):
// the wheel filter over the rigid profile made by hand, and the wheel's total
// contact force per step.

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "raildyn/excitation/wheel_envelope.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn::testing {

/// contact_filter = "wheel" with the contact point taken from the undeformed
/// surface also across the gaps (the rigid-profile filter of session 14): each
/// wheel's envelope of the same surface, given no gaps, so that the solver has
/// no pieces to choose between.
inline void make_rigid_filter(CoupledModel& m) {
  for (std::size_t j = 0; j < m.contact_point.size(); ++j) {
    const WheelEnvelope& old = *m.contact_point[j];
    auto e = std::make_shared<WheelEnvelope>(old.surface(), old.radius(), old.half_width(), old.step());
    m.contact_point[j] = e;
    m.excitation.rail_per_wheel[j] = {e};
  }
}

/// The sum of the contact forces [N] at every step of the case's duration
/// (t = 0, the static state, first), with the case's time settings.
inline std::vector<double> total_forces(const CaseSpec& c, const CoupledModel& m) {
  IntegratorSettings s;
  s.time = c.time;
  s.scheme = c.scheme;
  const auto integ = make_integrator(m, s);
  integ->start(static_equilibrium(m));
  std::vector<double> f{integ->state().force.sum()};
  const long n = std::lround(c.duration / c.time.time_step);
  for (long k = 0; k < n; ++k) {
    integ->step();
    f.push_back(integ->state().force.sum());
  }
  return f;
}

/// The largest |a_i − b_i| over the common length.
inline double worst_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double w = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) w = std::max(w, std::abs(a[i] - b[i]));
  return w;
}

}  // namespace raildyn::testing
