#include "raildyn/simulation/channels.hpp"

#include <fmt/format.h>

#include "raildyn/core/error.hpp"

namespace raildyn {

namespace {

struct WheelChannelName {
  WheelChannel channel;
  std::string_view prefix, unit;
};
constexpr WheelChannelName kWheelNames[] = {
    {WheelChannel::position, "x", "m"},
    {WheelChannel::force, "F", "N"},
    {WheelChannel::wheel_displacement, "zw", "m"},
    {WheelChannel::rail_displacement, "zr", "m"},
    {WheelChannel::compression, "delta", "m"},
};

}  // namespace

std::string wheel_channel(WheelChannel c, std::string_view wheel) {
  for (const WheelChannelName& n : kWheelNames)
    if (n.channel == c) return fmt::format("{}_{}_{}", n.prefix, wheel, n.unit);
  return {};
}

std::string_view probe_suffix(ProbeQuantity q) {
  switch (q) {
    case ProbeQuantity::displacement: return "u_m";
    case ProbeQuantity::velocity: return "v_m_per_s";
    case ProbeQuantity::acceleration: return "a_m_per_s2";
  }
  return "";
}

std::string probe_channel(std::string_view probe, ProbeQuantity q) {
  return fmt::format("{}_{}", probe, probe_suffix(q));
}

std::vector<std::string> channel_names(const std::vector<std::string>& wheels, const std::vector<ProbeSpec>& probes) {
  std::vector<std::string> names{std::string(kTimeChannel)};
  for (const std::string& w : wheels)
    for (WheelChannel c : kWheelChannels) names.push_back(wheel_channel(c, w));
  for (const ProbeSpec& p : probes)
    for (ProbeQuantity q : p.quantities) names.push_back(probe_channel(p.name, q));
  return names;
}

int probe_support_dof(const Track& track, const ProbeSpec& p) {
  const int k = track.nearest_support(p.x);
  return p.target == ProbeTarget::sleeper ? track.sleeper_dof(k) : track.ballast_dof(k);
}

TimeSeriesRow::TimeSeriesRow(const CaseSpec& spec, const CoupledModel& model) : m_(model) {
  std::vector<std::string> wheels;
  for (const auto& w : model.vehicle.wheels) wheels.push_back(w.name);
  names_ = channel_names(wheels, spec.output.probes);
  for (const ProbeSpec& p : spec.output.probes) {
    for (ProbeQuantity q : p.quantities) {
      Probe c{q, p.target == ProbeTarget::rail, {}, -1};
      if (c.rail) {
        c.at = model.track.rail_at(p.x);
      } else {
        c.dof = probe_support_dof(model.track, p);
        if (c.dof < 0) throw InputError(fmt::format("probe '{}': the track has no ballast mass", p.name));
      }
      probes_.push_back(c);
    }
  }
  row_.resize(names_.size());
}

const std::vector<double>& TimeSeriesRow::operator()(const CoupledState& s, const std::vector<RailInterpolation>& at) {
  std::size_t k = 0;
  row_[k++] = s.time;
  for (int j = 0; j < m_.wheels(); ++j) {
    row_[k++] = m_.global_x(j, s.time);
    row_[k++] = s.force[j];
    row_[k++] = s.vehicle_u[m_.vehicle.wheels[j].body_dof];
    double zr = m_.track.rail_value(s.track_u, at[j]);
    for (int i = 0; i < m_.wheels(); ++i) zr += m_.track.bubble(at[j], at[i]) * s.force[i];
    row_[k++] = zr;
    row_[k++] = s.compression[j];
  }
  for (const Probe& c : probes_) {
    const Eigen::VectorXd& x = c.quantity == ProbeQuantity::displacement ? s.track_u
                               : c.quantity == ProbeQuantity::velocity   ? s.track_v
                                                                         : s.track_a;
    row_[k++] = c.rail ? m_.track.rail_value(x, c.at) : x[c.dof];
  }
  return row_;
}

}  // namespace raildyn
