#pragma once
/// @file
/// Running many independent time-domain cases in parallel threads (the
/// engine of `raildyn study`, docs/input.md §10).
///
/// Each case is run with run() (case.hpp), by one worker thread, with its own
/// Recorder. Workers take the next case index from a shared counter, so the
/// assignment of cases to threads varies between runs, but every case's
/// computation is the same sequential code on its own data: the results do
/// not depend on the number of threads (bit for bit).
///
/// A numerical failure of one case (NumericalError), or an input problem that
/// only shows during its run (InputError, e.g. a probe on a moving window
/// track), is recorded in that case's result and
/// does not stop the others. Any other exception (e.g. a recorder that cannot
/// write its file) stops the remaining cases and is rethrown by run_cases().

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "raildyn/simulation/case.hpp"

namespace raildyn {

/// interrupted: stopped by request_stop() (core/interrupt.hpp) during its run
/// or before it started.
enum class CaseStatus { ok, numerical_error, input_error, interrupted };

/// "ok", "numerical_error", "input_error", "interrupted".
const char* case_status_name(CaseStatus s);

struct CaseResult {
  CaseStatus status = CaseStatus::ok;
  std::string message;  ///< the error message if status != ok
  RunSummary summary;   ///< valid if status == ok
};

/// Optional per-case callbacks, called from the worker threads (concurrently
/// for different cases; never twice for one case).
struct CaseHooks {
  /// Creates the recorder of case i (nullptr: no time series), before its run.
  std::function<std::unique_ptr<Recorder>(std::size_t i)> recorder;
  /// Called after case i has finished (its recorder already destroyed).
  std::function<void(std::size_t i, const CaseResult&)> done;
};

/// Runs every case with `threads` ≥ 1 worker threads (at most one per case)
/// and returns the results in the order of `cases`.
/// @throws InputError if threads < 1; rethrows the first exception other
/// than the per-case failures listed above (the remaining cases are not run).
std::vector<CaseResult> run_cases(const std::vector<const CaseSpec*>& cases, int threads, const CaseHooks& hooks = {});

}  // namespace raildyn
