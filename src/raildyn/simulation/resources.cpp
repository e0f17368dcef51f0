#include "raildyn/simulation/resources.hpp"

#include <fmt/format.h>

#include <cmath>

#include "raildyn/core/error.hpp"
#include "raildyn/simulation/plausibility.hpp"

namespace raildyn {

namespace {

std::string bytes(double b) {
  if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.3g} GiB", b / (1024.0 * 1024 * 1024));
  if (b >= 1024.0 * 1024) return fmt::format("{:.3g} MiB", b / (1024.0 * 1024));
  return fmt::format("{:.3g} kB", b / 1024.0);
}

std::string duration(double s) {
  if (s >= 2 * 86400) return fmt::format("{:.3g} days", s / 86400);
  if (s >= 2 * 3600) return fmt::format("{:.3g} h", s / 3600);
  if (s >= 120) return fmt::format("{:.3g} min", s / 60);
  return fmt::format("{:.3g} s", s);
}

}  // namespace

ResourceEstimate estimate_resources(const CaseSpec& spec) {
  ResourceEstimate e;
  const double dt = spec.time.time_step;
  e.steps = dt > 0 ? std::ceil(spec.duration / dt - 1e-9) : 0;
  const double supports = static_cast<double>(spec.track.supports.size());
  const double elements =
      supports * std::max(spec.track.elements_per_bay, 1) + static_cast<double>(spec.track.extra_nodes.size()) + 1;
  double support_dofs = 0;
  for (const SupportSpec& s : spec.track.supports) support_dofs += s.ballast_mass > 0 ? 2 : 1;
  const double wheels = static_cast<double>(spec.vehicle.wheels.size());
  double vehicle_dofs = spec.vehicle.half_car ? 6 : 0;
  for (const WheelSpec& w : spec.vehicle.wheels) vehicle_dofs += 2 + static_cast<double>(w.modes.size());
  e.dofs = 2 * (elements + 1) + support_dofs + vehicle_dofs;
  e.memory_bytes = 1024 * e.dofs;
  if (spec.postprocess.enabled) e.memory_bytes += 8 * e.steps * wheels;
  const double channels = 1 + 5 * wheels + [&] {
    double n = 0;
    for (const ProbeSpec& p : spec.output.probes) n += static_cast<double>(p.quantities.size());
    return n;
  }();
  e.disk_bytes = 18 * channels * (e.steps / std::max(spec.output.every, 1) + 1);
  e.wall_s = e.steps * (wall_per_dof_and_step(e.dofs) * e.dofs + 2e-6 * wheels);
  return e;
}

double wall_per_dof_and_step(double dofs) {
  constexpr double small = 2e4, large = 2e5, fast = 15e-9, slow = 45e-9;
  if (dofs <= small) return fast;
  if (dofs >= large) return slow;
  return fast * std::pow(slow / fast, std::log(dofs / small) / std::log(large / small));
}

void check_resources(const CaseSpec& spec, const std::string& what, const ResourceLimits& limits) {
  const ResourceEstimate e = estimate_resources(spec);
  const std::string size =
      fmt::format("{:.4g} steps of {:.3g} s, about {:.3g} DOFs", e.steps, spec.time.time_step, e.dofs);
  const std::string insist = "or pass --allow-large to run it anyway";
  if (e.steps > limits.steps)
    throw InputError(
        fmt::format("{}: {} steps (duration {:.4g} s / time_step {:.3g} s) exceed the limit {:.3g}; "
                    "check solver.duration / solver.distance and solver.time_step, {}",
                    what, e.steps, spec.duration, spec.time.time_step, limits.steps, insist));
  if (e.memory_bytes > limits.memory_bytes)
    throw InputError(fmt::format(
        "{}: the run would need about {} of memory ({}{}), above the limit {}; shorten "
        "the track or lower track.elements_per_bay{}, {}",
        what, bytes(e.memory_bytes), size,
        spec.postprocess.enabled ? ", post-processing history 8 B per step and wheel" : "", bytes(limits.memory_bytes),
        spec.postprocess.enabled ? " or the duration ([postprocess] keeps every step)" : "", insist));
  if (e.disk_bytes > limits.disk_bytes)
    throw InputError(
        fmt::format("{}: the time series would take about {} of disk ({:.4g} rows), above the limit {}; "
                    "record fewer rows with output.every = {:.0f} or more, {}",
                    what, bytes(e.disk_bytes), e.steps / std::max(spec.output.every, 1), bytes(limits.disk_bytes),
                    std::ceil(std::max(spec.output.every, 1) * e.disk_bytes / limits.disk_bytes), insist));
  if (e.wall_s > limits.wall_s)
    throw InputError(fmt::format(
        "{}: the run would take about {} ({}; estimate {:.3g} ns per DOF and step), above "
        "the limit {}; use a larger solver.time_step, a shorter duration or a shorter track, "
        "{}",
        what, duration(e.wall_s), size, 1e9 * wall_per_dof_and_step(e.dofs), duration(limits.wall_s), insist));
  check_critical_speed(spec, what);
}

}  // namespace raildyn
