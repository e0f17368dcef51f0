#include "raildyn/track/sleeper_void.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "raildyn/track/beam_element.hpp"

namespace raildyn {

bool distributed_void(const TrackSpec& spec, const SupportModel& seat) {
  return spec.rails == 2 && spec.sleeper.model == SleeperModel::beam && spec.sleeper.distributed_ballast &&
         (seat.ballast_gap.has_value() || seat.void_unsupported);
}

VoidSpan void_span(const TrackSpec& spec, const SupportModel& seat, int rail) {
  const double half = 0.5 * spec.sleeper.length;
  const double lo = rail == 0 ? -half : 0.0, hi = rail == 0 ? 0.0 : half;  // the seat's half of the sleeper
  if (!seat.void_length) return {lo, hi};
  const double y = (rail == 0 ? -0.5 : 0.5) * spec.rail_seat_spacing;
  const double a = std::clamp(y - 0.5 * *seat.void_length, lo, hi), b = std::clamp(y + 0.5 * *seat.void_length, lo, hi);
  return {a, std::max(a, b)};
}

namespace {

// 4-point Gauss–Legendre on [0, 1]: exact to degree 7.
constexpr std::array<double, 4> kAbscissa = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                             0.9305681557970263};
constexpr std::array<double, 4> kWeight = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                           0.1739274225687269};

void sample(const SleeperSpec& sl, const std::vector<double>& y, int e, double a, double b,
            std::vector<LayerPoint>& out) {
  const double y0 = y[static_cast<std::size_t>(e)], l = y[static_cast<std::size_t>(e) + 1] - y0;
  const RailSection section = sl.section_at(0.5 * (y0 + y[static_cast<std::size_t>(e) + 1]));
  // The shear parameter of add_sleeper_beam's layer (the section's EI, κGA).
  const double phi = shear_parameter(section, l);
  for (std::size_t q = 0; q < 4; ++q) {
    const double yq = a + (b - a) * kAbscissa[q];
    out.push_back(LayerPoint{e, beam_shape((yq - y0) / l, l, phi).w, kWeight[q] * (b - a)});
  }
}

}  // namespace

std::vector<LayerPoint> layer_points(const SleeperSpec& sleeper, const std::vector<double>& nodes, VoidSpan span) {
  std::vector<LayerPoint> out;
  for (std::size_t e = 0; e + 1 < nodes.size(); ++e) {
    const double a = std::max(span.from, nodes[e]), b = std::min(span.to, nodes[e + 1]);
    if (b > a) sample(sleeper, nodes, static_cast<int>(e), a, b, out);
  }
  return out;
}

std::vector<LayerNode> layer_nodes(const std::vector<double>& nodes, VoidSpan span) {
  std::vector<double> share(nodes.size(), 0.0);
  for (std::size_t e = 0; e + 1 < nodes.size(); ++e) {
    const double a = std::max(span.from, nodes[e]), b = std::min(span.to, nodes[e + 1]);
    if (!(b > a)) continue;
    const double l = nodes[e + 1] - nodes[e], xa = (a - nodes[e]) / l, xb = (b - nodes[e]) / l;
    const double second = 0.5 * (xb * xb - xa * xa) * l;  // ∫ ξ dy over [a, b]: the hat of node e + 1
    share[e] += (b - a) - second;
    share[e + 1] += second;
  }
  std::vector<LayerNode> out;
  for (std::size_t j = 0; j < nodes.size(); ++j)
    if (share[j] > 0) out.push_back(LayerNode{static_cast<int>(j), share[j]});
  return out;
}

Eigen::Matrix4d layer_part(const SleeperSpec& sleeper, const std::vector<double>& nodes, int element, double a,
                           double b) {
  std::vector<LayerPoint> p;
  sample(sleeper, nodes, element, a, b, p);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (const LayerPoint& q : p) m += q.length * q.shape * q.shape.transpose();
  return m;
}

}  // namespace raildyn
