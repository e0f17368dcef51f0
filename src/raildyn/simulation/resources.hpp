#pragma once
/// @file
/// Resource guard of a time-domain run (docs/errors.md): an estimate of the
/// memory, disk, steps and wall time of a case from its spec alone (nothing
/// assembled or allocated), checked against limits before the run, so that a
/// typo such as `duration = "10 s"` for 10 ms or `time_step = "1 ns"` is
/// refused in a second instead of filling the disk or running for days.

#include <string>

#include "raildyn/simulation/case.hpp"

namespace raildyn {

struct ResourceEstimate {
  double steps = 0;         ///< time steps (a double: may exceed any integer type)
  double dofs = 0;          ///< track + vehicle DOFs
  double memory_bytes = 0;  ///< model + solver + post-processing history
  double disk_bytes = 0;    ///< the recorded time series (CSV text)
  double wall_s = 0;        ///< time stepping on one core of a current PC
};

/// Estimate from the spec. Memory: ~1 kB per DOF (sparse M, C, K, the band
/// factor, state vectors), plus 8 B per step and wheel with [postprocess];
/// disk: 18 B per number of each recorded row; wall:
/// wall_per_dof_and_step(DOFs) per DOF and step plus 2 µs per wheel and step.
ResourceEstimate estimate_resources(const CaseSpec& spec);

/// Wall time per DOF and time step [s]: 15 ns up to 2·10⁴ DOFs (the flagship,
/// 1.3·10³ DOFs, measures 12.6 ns, README), 45 ns from 2·10⁵ DOFs on (the
/// flagship with elements_per_bay = 1000, 2·10⁵ DOFs: 79 s measured for 9000
/// steps, issue 21 §2 — the model no longer fits in the caches), log-linear
/// in between, so that the estimate is within 2x of a run on an idle machine.
double wall_per_dof_and_step(double dofs);

struct ResourceLimits {
  double memory_bytes = 8.0 * (1ull << 30);  ///< 8 GiB
  double disk_bytes = 20.0 * (1ull << 30);   ///< 20 GiB
  double steps = 1e9;
  double wall_s = 3600;  ///< 1 h
};

/// @throws InputError naming the estimate, the limit and what to change (and
/// `--allow-large` to run anyway) if an estimate exceeds its limit, or if the
/// speed is above the track's critical speed (check_critical_speed(),
/// simulation/plausibility.hpp); `what` prefixes the message (e.g. the case file).
void check_resources(const CaseSpec& spec, const std::string& what, const ResourceLimits& limits = {});

}  // namespace raildyn
