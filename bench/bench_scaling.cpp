// Scaling of the time step with the track size (issue 7 target 3; never
// asserted: the machine is shared). The flagship model (DIFF track A, vehicle
// model B, one wheel at 100 km/h, Δt = 2e-5 s) on a smooth rail of
//   25, 50, 100, 200, 400, 800 bays at 6 elements per bay, and
//   100 bays at 2, 4, 6, 8 elements per bay.
// Each configuration: assembled once, then 2000 steps from static equilibrium
// timed (steady_clock, the solver's step() only), repeated 5 times; the median
// time per step is printed with the track DOFs, and a least-squares line
// t = c0 + c1 · DOF through all configurations gives the constant c1
// (ns per DOF per step) and the fixed cost c0.
//
//   build/bench/bench_scaling            a table
//   build/bench/bench_scaling --json     one JSON line per configuration (scripts/bench.sh)
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/newmark.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "yardstick.hpp"

namespace {

constexpr int kSteps = 2000, kRepeats = 5;

std::string case_text(int bays, int elements_per_bay) {
  return fmt::format(R"(
title = "scaling: {0} bays, {1} elements per bay"
[track]
bays = {0}
spacing = "0.65 m"
elements_per_bay = {1}
ends = "clamped"
[track.rail]
model = "timoshenko"
bending_stiffness = "6.4 MN m^2"
mass_per_length = "60 kg/m"
shear_stiffness = "250 MN"
rotary_inertia = "0.24 kg m"
[track.pad]
stiffness = "120 MN/m"
damping = "25 kN s/m"
[track.sleeper]
mass = "125 kg"
[track.ballast]
stiffness = "100 MN/m"
damping = "82 kN s/m"
[vehicle]
model = "B"
speed = "100 km/h"
position = "{2} m"
[vehicle.wheel]
mass = "567.5 kg"
static_load = "66.2 kN"
radius = "0.44 m"
contact_mass = "3 kg"
contact_stiffness = "3500 MN/m"
contact_damping = "155 kN s/m"
[contact]
rail_transverse_radius = "0.3 m"
youngs_modulus = "210 GPa"
poisson_ratio = 0.3
[solver]
time_step = "2e-5 s"
distance = "1.2 m"
)",
                     bays, elements_per_bay, 0.3 * bays * 0.65);
}

struct Point {
  int bays, elements_per_bay, dofs;
  double seconds_per_step;  // median
};

Point measure(int bays, int elements_per_bay) {
  const raildyn::CaseSpec spec = raildyn::load_case_text(case_text(bays, elements_per_bay), "scaling.toml").spec;
  const raildyn::CoupledModel model = raildyn::assemble(spec);
  raildyn::NewmarkSolver solver(model, spec.time);
  const raildyn::CoupledState start = raildyn::static_equilibrium(model);
  std::vector<double> t;
  for (int r = 0; r < kRepeats; ++r) {
    solver.start(start);
    const auto t0 = std::chrono::steady_clock::now();
    for (int n = 0; n < kSteps; ++n) solver.step();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kSteps);
  }
  std::nth_element(t.begin(), t.begin() + kRepeats / 2, t.end());
  return {bays, elements_per_bay, model.track.dofs() + model.vehicle.dofs(), t[kRepeats / 2]};
}

}  // namespace

int main(int argc, char** argv) {
  const bool json = argc > 1 && std::strcmp(argv[1], "--json") == 0;
  const raildyn::bench::Yardstick yardstick = raildyn::bench::measure_yardstick();
  std::vector<Point> points;
  for (int bays : {25, 50, 100, 200, 400, 800}) points.push_back(measure(bays, 6));
  for (int e : {2, 4, 8}) points.push_back(measure(100, e));
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.dofs < b.dofs; });
  // Least squares t = c0 + c1 n.
  double sn = 0, st = 0, snn = 0, snt = 0;
  for (const Point& p : points) {
    sn += p.dofs;
    st += p.seconds_per_step;
    snn += static_cast<double>(p.dofs) * p.dofs;
    snt += p.dofs * p.seconds_per_step;
  }
  const double m = static_cast<double>(points.size());
  const double c1 = (m * snt - sn * st) / (m * snn - sn * sn), c0 = (st - c1 * sn) / m;
  if (json) {
    for (const Point& p : points)
      fmt::print(
          "{{\"name\": \"scaling/bays={}/elements_per_bay={}\", \"wall_s\": {:.6g}, \"steps\": {}, \"dofs\": {}, "
          "\"steps_per_s\": {:.6g}, \"yardstick_us\": {:.6g}, \"yardsticks\": {:.6g}}}\n",
          p.bays, p.elements_per_bay, p.seconds_per_step * kSteps, kSteps, p.dofs, 1.0 / p.seconds_per_step,
          yardstick.wall * 1e6, p.seconds_per_step * kSteps / yardstick.wall);
    return 0;
  }
  fmt::print("yardstick (docs/performance.md): {:.2f} us wall, {:.2f} us cpu\n", yardstick.wall * 1e6,
             yardstick.cpu * 1e6);
  fmt::print("{:>6} {:>8} {:>7} {:>12} {:>16} {:>10} {:>17}\n", "bays", "el/bay", "DOFs", "us/step", "ns/(DOF step)",
             "fit dev", "yardsticks/step");
  double worst = 0;
  for (const Point& p : points) {
    const double fit = c0 + c1 * p.dofs, dev = p.seconds_per_step / fit - 1.0;
    worst = std::max(worst, std::abs(dev));
    fmt::print("{:>6} {:>8} {:>7} {:>12.3f} {:>16.2f} {:>+9.1f}% {:>17.4f}\n", p.bays, p.elements_per_bay, p.dofs,
               p.seconds_per_step * 1e6, p.seconds_per_step * 1e9 / p.dofs, 100 * dev,
               p.seconds_per_step / yardstick.wall);
  }
  fmt::print(
      "least squares: t = {:.3f} us + {:.3f} ns x DOF per step (largest deviation {:.1f} %), median of {} x {} "
      "steps\n",
      c0 * 1e6, c1 * 1e9, 100 * worst, kRepeats, kSteps);
  return 0;
}
