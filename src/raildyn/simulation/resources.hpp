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
  double steps = 0;          ///< time steps (a double: may exceed any integer type)
  double dofs = 0;           ///< track + vehicle DOFs
  double memory_bytes = 0;   ///< model + solver + post-processing history
  double disk_bytes = 0;     ///< the recorded time series (CSV text)
  double wall_s = 0;         ///< time stepping on one core of a current PC
};

/// Estimate from the spec. Memory: ~1 kB per DOF (sparse M, C, K, the band
/// factor, state vectors), plus 8 B per step and wheel with [postprocess];
/// disk: 18 B per number of each recorded row; wall: 15 ns per DOF and step
/// plus 2 µs per wheel and step (the flagship case measures 12.6 ns per DOF
/// and step, README), so the estimate errs on the long side.
ResourceEstimate estimate_resources(const CaseSpec& spec);

struct ResourceLimits {
  double memory_bytes = 8.0 * (1ull << 30);  ///< 8 GiB
  double disk_bytes = 20.0 * (1ull << 30);   ///< 20 GiB
  double steps = 1e9;
  double wall_s = 3600;                       ///< 1 h
};

/// @throws InputError naming the estimate, the limit and what to change (and
/// `--allow-large` to run anyway) if an estimate exceeds its limit; `what`
/// prefixes the message (e.g. the case file).
void check_resources(const CaseSpec& spec, const std::string& what, const ResourceLimits& limits = {});

}  // namespace raildyn
