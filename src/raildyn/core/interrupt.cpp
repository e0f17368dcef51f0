#include "raildyn/core/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace raildyn {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "request_stop() must be async-signal-safe");

extern "C" void on_stop_signal(int signal) {
  request_stop(signal);
  // The next SIGINT/SIGTERM takes the default action (end the process now).
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void request_stop(int signal) noexcept {
  g_signal.store(signal, std::memory_order_relaxed);
  g_stop.store(true, std::memory_order_relaxed);
}

bool stop_requested() noexcept { return g_stop.load(std::memory_order_relaxed); }

int stop_signal() noexcept { return g_signal.load(std::memory_order_relaxed); }

void clear_stop() noexcept {
  g_stop.store(false, std::memory_order_relaxed);
  g_signal.store(0, std::memory_order_relaxed);
}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace raildyn
