#pragma once
/// @file
/// Cooperative interruption of long computations (SIGINT / SIGTERM in the
/// CLI, docs/errors.md). A signal handler calls request_stop(); the time loop
/// of run() reads stop_requested() once per step (a relaxed atomic load:
/// nothing measurable) and stops after the step in progress, returning what it
/// has computed with RunSummary::interrupted set. The library never installs
/// signal handlers itself.

#include <string>

namespace raildyn {

/// Asks every running and future computation to stop (async-signal-safe).
/// `signal` is remembered for stop_signal() (0: not from a signal).
void request_stop(int signal = 0) noexcept;

/// True once request_stop() has been called (until clear_stop()).
bool stop_requested() noexcept;

/// The signal passed to request_stop() (0 if none or not from a signal).
int stop_signal() noexcept;

/// Forgets a stop request (tests; a library user starting a new computation).
void clear_stop() noexcept;

/// Installs SIGINT and SIGTERM handlers that call request_stop(signal). A
/// second signal of either kind ends the process at once (default action of
/// that signal, exit status 128 + signal), after removing the folders
/// registered by RemoveOnForcedExit.
void install_stop_handlers();

/// While alive, registers `folder` (e.g. an output folder still under its
/// temporary name, OUT.partial-<pid>) to be removed with all its content if a
/// second SIGINT/SIGTERM ends the process (install_stop_handlers()): a
/// forced exit leaves no half-written folder behind. The removal runs in the
/// signal handler with async-signal-safe calls only (fork + execv of
/// /bin/rm -rf). At most kMaxFolders at a time; further ones are not
/// registered (they are left behind on a forced exit, as without this).
class RemoveOnForcedExit {
 public:
  static constexpr int kMaxFolders = 16;
  /// Paths longer than 4095 bytes are not registered.
  explicit RemoveOnForcedExit(const std::string& folder) noexcept;
  ~RemoveOnForcedExit();
  RemoveOnForcedExit(const RemoveOnForcedExit&) = delete;
  RemoveOnForcedExit& operator=(const RemoveOnForcedExit&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace raildyn
