#include "multiarm/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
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

  // Runs @p job, then @p finished, on an idle (or new) helper thread; returns at once.
  void run(std::function<void()> job, std::function<void()> finished) {
    Helper* h = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!idle_.empty()) {
        h = idle_.back();
        idle_.pop_back();
      } else {
        helpers_.push_back(std::make_unique<Helper>());
        h = helpers_.back().get();
        h->thread = std::thread([this, h] { loop(*h); });
      }
    }
    {
      std::lock_guard<std::mutex> lock(h->mutex);
      h->job = std::move(job);
      h->finished = std::move(finished);
    }
    h->wake.notify_one();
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
  struct Helper {
    std::mutex mutex;
    std::condition_variable wake;
    std::function<void()> job, finished;
    bool stop = false;
    std::thread thread;
  };

  void loop(Helper& h) {
    for (;;) {
      std::function<void()> job, finished;
      {
        std::unique_lock<std::mutex> lock(h.mutex);
        h.wake.wait(lock, [&] { return h.stop || static_cast<bool>(h.job); });
        if (h.stop && !h.job) return;
        job = std::move(h.job);
        finished = std::move(h.finished);
        h.job = nullptr;
        h.finished = nullptr;
      }
      job();
      job = nullptr;
      {
        // Idle again after the job (a nested loop inside it must not pick this helper) but before
        // it reports completion: the loop that handed it over may start its next loop at once
        // and should find this helper free.
        std::lock_guard<std::mutex> lock(mutex_);
        idle_.push_back(&h);
      }
      finished();
    }
  }

  std::mutex mutex_;
  std::vector<std::unique_ptr<Helper>> helpers_;
  std::vector<Helper*> idle_;
};

}  // namespace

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
    std::mutex done_mutex;
    std::condition_variable done;
    int running = workers - 1;
    for (int w = 1; w < workers; ++w)
      HelperPool::instance().run([&run, w] { run(w); },
                                 [&] {
                                   std::lock_guard<std::mutex> lock(done_mutex);
                                   if (--running == 0) done.notify_one();
                                 });
    run(0);
    std::unique_lock<std::mutex> lock(done_mutex);
    done.wait(lock, [&] { return running == 0; });
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace multiarm
