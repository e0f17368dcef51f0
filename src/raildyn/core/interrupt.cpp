#include "raildyn/core/interrupt.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace raildyn {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "request_stop() must be async-signal-safe");

/// Folders to remove on a forced exit: a slot is free (0), being written
/// (1) or holds a path (2).
struct CleanupSlot {
  std::atomic<int> state{0};
  char path[4096] = {};
};
CleanupSlot g_cleanup[RemoveOnForcedExit::kMaxFolders];

/// The second signal: remove the registered folders (async-signal-safe calls
/// only), then end the process by the signal's default action.
extern "C" void on_second_signal(int signal) {
  for (CleanupSlot& s : g_cleanup) {
    // Worker threads may still add files while rm runs: try again while the folder exists.
    for (int attempt = 0; attempt < 3 && s.state.load(std::memory_order_acquire) == 2 && access(s.path, F_OK) == 0;
         ++attempt) {
      const pid_t pid = fork();
      if (pid == 0) {
        char rm[] = "rm", rf[] = "-rf", dd[] = "--";
        char* const argv[] = {rm, rf, dd, s.path, nullptr};
        execv("/bin/rm", argv);
        _exit(127);
      }
      if (pid > 0) {
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
      }
    }
  }
  std::signal(signal, SIG_DFL);
  raise(signal);
}

extern "C" void on_stop_signal(int signal) {
  request_stop(signal);
  // The next SIGINT/SIGTERM ends the process now, after removing the registered folders.
  std::signal(SIGINT, on_second_signal);
  std::signal(SIGTERM, on_second_signal);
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

RemoveOnForcedExit::RemoveOnForcedExit(const std::string& folder) noexcept {
  if (folder.empty() || folder.size() >= sizeof(CleanupSlot::path)) return;
  for (int k = 0; k < kMaxFolders; ++k) {
    int expected = 0;
    if (!g_cleanup[k].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;
    std::memcpy(g_cleanup[k].path, folder.c_str(), folder.size() + 1);
    g_cleanup[k].state.store(2, std::memory_order_release);
    slot_ = k;
    return;
  }
}

RemoveOnForcedExit::~RemoveOnForcedExit() {
  if (slot_ >= 0) g_cleanup[slot_].state.store(0, std::memory_order_release);
}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace raildyn
