#pragma once
/// @file
/// The one small thread pool of raildyn: independent items (frequencies,
/// hammer hits, …) handed out in chunks to a few workers.
///
/// Results must not depend on the thread count: the body writes item i's
/// result into slot i only, and per-worker state (a factorisation workspace)
/// must not carry anything from one item into the next that changes a result.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace raildyn {

/// Runs `worker(claim)` on min(threads, ⌈n/chunk⌉) threads (on the calling
/// thread alone if that is ≤ 1). Inside, `claim(begin, end)` hands out the next
/// chunk [begin, end) of [0, n) and returns false when none is left or another
/// worker has failed. The first exception thrown by a worker is rethrown here
/// after all workers stopped. A worker sets up its own state once (e.g. a copy
/// of a matrix and its symbolic factorisation) and then loops over claims.
template <class Worker>
void parallel_workers(std::size_t n, std::size_t chunk, int threads, const Worker& worker) {
  chunk = std::max<std::size_t>(chunk, 1);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto claim = [&](std::size_t& begin, std::size_t& end) {
    if (stop) return false;
    begin = next.fetch_add(chunk);
    if (begin >= n) return false;
    end = std::min(n, begin + chunk);
    return true;
  };
  auto run = [&]() {
    try {
      worker(claim);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const auto workers =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), std::max<std::size_t>(chunks, 1));
  if (workers <= 1) {
    run();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (std::size_t t = 0; t < workers; ++t) pool.emplace_back(run);
    for (auto& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
}

/// Runs body(begin, end) over [0, n) in chunks of `chunk` shared by `threads`
/// workers (parallel_workers without per-worker state).
template <class Body>
void parallel_chunks(std::size_t n, std::size_t chunk, int threads, const Body& body) {
  parallel_workers(n, chunk, threads, [&](const auto& claim) {
    for (std::size_t b = 0, e = 0; claim(b, e);) body(b, e);
  });
}

}  // namespace raildyn
