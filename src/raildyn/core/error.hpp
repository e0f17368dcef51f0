#pragma once
/// @file
/// Error types of raildyn, one per kind of failure, so that the CLI maps
/// exception *types* to exit codes (docs/errors.md) and the Python bindings to
/// exception types:
///   InputError        anything a user can cause: bad input files, options and
///                     parameter values, in every layer (exit 2; ValueError);
///   NumericalError    a numerical failure during a computation (exit 3;
///                     RuntimeError);
///   EnvironmentError  a fault of the operating system or the environment
///                     (disk full, unwritable folder, no usable Python for
///                     plot): exit 4;
///   std::logic_error  a programming error (sizes mismatched by the calling
///                     code, a broken invariant): exit 1, "internal error".
/// Nothing in the library aborts or asserts on input. The lower layers' input
/// errors name the quantity, its value and the valid range; the readers that
/// know the file add file:line:key.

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
