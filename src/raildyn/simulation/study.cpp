#include "raildyn/simulation/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "raildyn/core/error.hpp"
#include "raildyn/core/interrupt.hpp"

namespace raildyn {

const char* case_status_name(CaseStatus s) {
  switch (s) {
    case CaseStatus::ok: return "ok";
    case CaseStatus::numerical_error: return "numerical_error";
    case CaseStatus::input_error: return "input_error";
    case CaseStatus::interrupted: return "interrupted";
  }
  return "";
}

std::vector<CaseResult> run_cases(const std::vector<const CaseSpec*>& cases, int threads, const CaseHooks& hooks) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  std::vector<CaseResult> results(cases.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex failure_mutex;
  std::exception_ptr failure;

  auto worker = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= cases.size()) return;
      try {
        CaseResult& r = results[i];
        if (stop_requested()) {  // SIGINT/SIGTERM: start no further case
          r.status = CaseStatus::interrupted;
          r.message = "not run: the study was interrupted";
          if (hooks.done) hooks.done(i, r);
          continue;
        }
        {
          std::unique_ptr<Recorder> recorder = hooks.recorder ? hooks.recorder(i) : nullptr;
          try {
            r.summary = run(*cases[i], recorder.get());
            if (r.summary.interrupted) {
              r.status = CaseStatus::interrupted;
              r.message = fmt::format("interrupted at t = {:.6g} s", r.summary.interrupted_at);
            }
          } catch (const NumericalError& e) {
            r.status = CaseStatus::numerical_error;
            r.message = e.what();
          } catch (const InputError& e) {
            r.status = CaseStatus::input_error;
            r.message = e.what();
          }
        }
        if (hooks.done) hooks.done(i, r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };

  const std::size_t n =
      std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(cases.size(), 1));
  if (n <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(n);
    for (std::size_t k = 0; k < n; ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace raildyn
