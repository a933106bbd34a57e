// SPDX-License-Identifier: MIT
// bdd/sim/parallel.hpp -- independent jobs on a pool of threads, results independent of the count.
#ifndef BDD_SIM_PARALLEL_HPP
#define BDD_SIM_PARALLEL_HPP

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace bdd::sim {

/// Runs job(i) for every i in [0, count) on `threads` threads (0: all cores), each taking the next
/// index from a shared counter. Jobs write their results to slots of their own, so what a caller
/// reduces afterwards (in index order) does not depend on the thread count. After each job,
/// progress(jobs done) is called, serialised. A job that throws stops the grid: the first exception
/// is kept, the other threads take no further jobs, and it is rethrown once every thread has joined
/// (an exception leaving a thread's function would terminate the process).
template <typename Job, typename Progress>
void parallel_for(std::uint64_t count, unsigned threads, const Job& job, const Progress& progress) {
  std::atomic<std::uint64_t> next{0}, done{0};
  std::mutex progress_lock, failure_lock;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::uint64_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_lock);
        if (!failure) failure = std::current_exception();
        next.store(count);
        return;
      }
      const std::uint64_t now = done.fetch_add(1) + 1;
      std::lock_guard<std::mutex> lock(progress_lock);
      progress(now);
    }
  };
  unsigned n = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  n = static_cast<unsigned>(std::min<std::uint64_t>(n, std::max<std::uint64_t>(1, count)));
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace bdd::sim

#endif  // BDD_SIM_PARALLEL_HPP
