#pragma once
/// @file
/// Error types of raildyn. Input errors (bad user input), numerical failures
/// and faults of the operating system or environment are distinct so that the
/// CLI can map them to distinct exit codes (2 input, 3 numerical failure,
/// 4 system fault; docs/errors.md) and the Python bindings to ValueError /
/// RuntimeError. Nothing in the library aborts or asserts on input.

#include <stdexcept>
#include <string>

namespace raildyn {

/// Bad user input. The message is complete and user-facing, e.g.
/// `case.toml:14: track.pad.stiffness = -2e8: must be > 0 [N/m]`.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numerical failure during a run (divergence, Newton non-convergence).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A fault of the operating system or the environment, not of the input and
/// not a bug: a disk full or over quota, a folder that cannot be created or
/// written (permission, read-only file system), a helper program (Python for
/// `raildyn plot`) missing or failing. The message names the file or program
/// and what the system said, e.g. `writing timeseries.csv failed: No space
/// left on device`. Exit code 4.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace raildyn
