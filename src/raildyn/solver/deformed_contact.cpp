#include "raildyn/solver/deformed_contact.hpp"

#include <algorithm>

namespace raildyn {

ContactChoice deformed_contact(const CoupledModel& m, int j, double x, const Eigen::VectorXd& u,
                               const std::vector<RailInterpolation>& at, const Eigen::VectorXd& force) {
  const WheelEnvelope* e = j < static_cast<int>(m.contact_point.size()) ? m.contact_point[j].get() : nullptr;
  if (!e) return {x, 0.0};
  const std::vector<WheelEnvelope::Contact> pieces = e->pieces(x);
  if (pieces.size() == 1) return {pieces.front().point, 0.0};
  const int rail = m.wheel_rail(j);
  double envelope = pieces.front().depth;
  for (const WheelEnvelope::Contact& p : pieces) envelope = std::min(envelope, p.depth);
  std::size_t chosen = 0;
  double lowest = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const RailInterpolation a = m.track.rail_at(pieces[p].point - m.origin, rail);
    double w = m.track.rail_value(u, a);
    for (std::size_t i = 0; i < at.size() && i < static_cast<std::size_t>(force.size()); ++i)
      w += m.track.bubble(a, at[i]) * force[static_cast<Eigen::Index>(i)];
    const double v = pieces[p].depth + w;
    if (p == 0 || v < lowest) {
      lowest = v;
      chosen = p;
    }
  }
  return {pieces[chosen].point, pieces[chosen].depth - envelope};
}

bool has_deformed_contact(const CoupledModel& m) {
  for (const auto& e : m.contact_point)
    if (e && e->has_gaps()) return true;
  return false;
}

}  // namespace raildyn
