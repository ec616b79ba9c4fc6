#include "multiarm/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "multiarm/core/error.hpp"

namespace multiarm {

int resolveThreads(int requested) {
  if (requested < 0) throw Error("threads must be >= 0 (0: every core), got " + std::to_string(requested));
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

// Helper threads kept parked between loops. A plan makes a dozen or more short parallel loops (map
// levels, schedules, certification groups): starting threads for each cost 20-60 µs per thread
// on this machine, which is the size of a whole loop of the crossing's map. A helper is handed to
// one loop at a time and returns to the idle list when its part is done; a loop that finds none
// idle (nested loops, loops of plans made at once) starts a new one, so no loop ever waits for
// another to free a helper.
class HelperPool {
 public:
  static HelperPool& instance() {
    static HelperPool pool;
    return pool;
  }

  // Runs @p job on an idle (or new) helper thread and returns at once; false (job not run) when
  // none is idle and maxHelpers() run already (helpers starved on a loaded machine pile up
  // otherwise). A loop's caller does every task no helper took, so it need not have any.
  bool run(std::function<void()> job) {
    Helper* h = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!idle_.empty()) {
        h = idle_.back();
        idle_.pop_back();
      } else if (helpers_.size() >= maxHelpers()) {
        return false;
      } else {
        auto helper = std::make_unique<Helper>();
        h = helper.get();
        // A thread that cannot start leaves no helper behind: the caller does the tasks itself.
        try {
          h->thread = std::thread([this, h] { loop(*h); });
        } catch (const std::system_error&) {
          return false;
        }
        helpers_.push_back(std::move(helper));
      }
    }
    {
      std::lock_guard<std::mutex> lock(h->mutex);
      h->job = std::move(job);
    }
    h->wake.notify_one();
    return true;
  }

  ~HelperPool() {
    std::vector<Helper*> all;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& h : helpers_) all.push_back(h.get());
    }
    for (Helper* h : all) {
      {
        std::lock_guard<std::mutex> lock(h->mutex);
        h->stop = true;
      }
      h->wake.notify_one();
    }
    for (Helper* h : all) h->thread.join();
  }

 private:
  // Enough for a loop nested in another on every core; a loop on a loaded machine whose helpers
  // have not woken up yet from the previous loop does its tasks itself rather than start more.
  static std::size_t maxHelpers() {
    static const std::size_t most = std::max<std::size_t>(8, 2 * std::thread::hardware_concurrency());
    return most;
  }
  struct Helper {
    std::mutex mutex;
    std::condition_variable wake;
    std::function<void()> job;
    bool stop = false;
    std::thread thread;
  };

  void loop(Helper& h) {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lock(h.mutex);
        h.wake.wait(lock, [&] { return h.stop || static_cast<bool>(h.job); });
        if (h.stop && !h.job) return;
        job = std::move(h.job);
        h.job = nullptr;
      }
      job();
      job = nullptr;
      // Idle again only after the job: a loop nested inside it must not pick this helper.
      std::lock_guard<std::mutex> lock(mutex_);
      idle_.push_back(&h);
    }
  }

  std::mutex mutex_;
  std::vector<std::unique_ptr<Helper>> helpers_;
  std::vector<Helper*> idle_;
};

// What the threads of one parallelFor share. Held by the helpers too: a helper that wakes after
// every task has been taken (the caller does them all when the helpers are slow to start, e.g. on
// a loaded machine) still reads `next`, after parallelFor has returned.
struct Loop {
  explicit Loop(int n, const std::function<void(int, int)>& f)
      : count(n), task(&f), errors(static_cast<std::size_t>(n)) {}
  const int count;
  const std::function<void(int, int)>* task;  // only called for a task taken, so never after the return
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  // The lowest task that failed (count: none). Only tasks above it are skipped, so the error
  // rethrown — the lowest failing task's — is the same for any thread count and timing.
  std::atomic<int> first_failed{count};
  std::vector<std::exception_ptr> errors;
  std::mutex mutex;
  std::condition_variable finished;

  void run(int worker) {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      // After a failure the tasks above it not yet started are skipped: the call fails anyway.
      if (i < first_failed.load()) {
        try {
          (*task)(i, worker);
        } catch (...) {
          errors[static_cast<std::size_t>(i)] = std::current_exception();
          int seen = first_failed.load();
          while (i < seen && !first_failed.compare_exchange_weak(seen, i)) {
          }
        }
      }
      if (done.fetch_add(1) + 1 == count) {
        std::lock_guard<std::mutex> lock(mutex);
        finished.notify_all();
      }
    }
  }
};

}  // namespace

void parallelFor(int count, int threads, const std::function<void(int index, int worker)>& task) {
  if (count <= 0) return;
  const int workers = std::clamp(threads, 1, count);
  const auto loop = std::make_shared<Loop>(count, task);
  // The caller waits for the tasks, not for the helpers: one that never got a task is not waited for.
  for (int w = 1; w < workers; ++w)
    if (!HelperPool::instance().run([loop, w] { loop->run(w); })) break;
  loop->run(0);
  {
    std::unique_lock<std::mutex> lock(loop->mutex);
    loop->finished.wait(lock, [&] { return loop->done.load() == count; });
  }
  for (const std::exception_ptr& e : loop->errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace multiarm
