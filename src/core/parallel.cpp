#include "multiarm/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "multiarm/core/error.hpp"

namespace multiarm {

int resolveThreads(int requested) {
  if (requested < 0) throw Error("threads must be >= 0 (0: every core), got " + std::to_string(requested));
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallelFor(int count, int threads, const std::function<void(int index, int worker)>& task) {
  if (count <= 0) return;
  const int workers = std::clamp(threads, 1, count);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  auto run = [&](int worker) {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      // After a failure the tasks not yet started are skipped: the call fails anyway.
      if (failed.load()) continue;
      try {
        task(i, worker);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        failed.store(true);
      }
    }
  };
  if (workers == 1) {
    run(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(workers - 1));
    for (int w = 1; w < workers; ++w) pool.emplace_back(run, w);
    run(0);
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace multiarm
