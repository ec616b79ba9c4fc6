#pragma once
/// @file
/// A small fork-join loop on std::thread: the tasks 0..count-1 run on up to `threads` threads
/// (the calling thread is worker 0), each task once. Results are made independent of the thread
/// count by the callers: a task writes only its own slot (indexed by the task, never by the
/// worker) and uses the worker index only to pick a per-thread resource (a CollisionWorld copy,
/// which must not be queried from two threads at once). The helper threads are kept parked
/// between calls (a process-wide pool that grows when calls nest or run at once), so a call
/// costs a wake-up (a few µs), not a thread start (20-60 µs): a plan makes many short loops.

#include <functional>

namespace multiarm {

/// The threads a request for @p requested means: requested itself when > 0, else every core
/// (std::thread::hardware_concurrency(), at least 1). @throws multiarm::Error when negative.
int resolveThreads(int requested);

/// Runs @p task(index, worker) for index = 0..count-1 on min(threads, count) workers, worker in
/// [0, workers). Returns when all have run. When a task throws, the tasks not yet started are
/// skipped and, once the running ones have finished, the exception of the lowest-indexed failing
/// task is rethrown.
void parallelFor(int count, int threads, const std::function<void(int index, int worker)>& task);

}  // namespace multiarm
