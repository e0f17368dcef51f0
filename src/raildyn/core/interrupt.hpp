#pragma once
/// @file
/// Cooperative interruption of long computations (SIGINT / SIGTERM in the
/// CLI, docs/errors.md). A signal handler calls request_stop(); the time loop
/// of run() reads stop_requested() once per step (a relaxed atomic load:
/// nothing measurable) and stops after the step in progress, returning what it
/// has computed with RunSummary::interrupted set. The library never installs
/// signal handlers itself.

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
/// second signal of either kind ends the process at once (default action).
void install_stop_handlers();

}  // namespace raildyn
