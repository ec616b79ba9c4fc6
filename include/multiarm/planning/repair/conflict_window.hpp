#pragma once
/// @file
/// Conflict windows of the synchronous execution of fixed per-robot paths (thesis ch. 4,
/// "trajectory modification methods which modify the given geometric path"): the parts of
/// the motion where robots collide or break Scene::safetyDistance() when every robot follows
/// its own profiled trajectory at once. Path modification replans only those parts.
///
/// The synchronous execution is represented by composite samples at common times; two
/// consecutive samples are joined by the straight composite segment, and a segment is free
/// when the space information's motion validator (the certified one for multiarm plans)
/// accepts it. A window is a maximal run of rejected segments, bounded by two accepted
/// samples: the last free composite state before it (entry) and the first free one after it
/// (exit).

#include <ompl/base/SpaceInformation.h>
#include <vector>

#include "multiarm/planning/repair/synchronous_path.hpp"

namespace multiarm::planning::repair {

/// One conflict window: samples entry < exit, both free; some segment between them is not.
struct ConflictWindow {
  int entry = 0;  ///< index of the last free sample before the conflict
  int exit = 0;   ///< index of the first free sample after it
};

/// Result of findConflictWindows().
struct ConflictWindowResult {
  std::vector<ConflictWindow> windows;  ///< in order, disjoint (a window's exit <= the next's entry)
  bool start_valid = true;              ///< the first sample is a valid state
  bool goal_valid = true;               ///< the last sample is a valid state
  std::vector<char> segment_free;       ///< per segment k (samples k, k+1): accepted by the validator
};

/// Finds the conflict windows of @p path with @p si's state validity checker and motion
/// validator. When the first or last sample is invalid there is no window that could be
/// repaired locally at that end: the flags say so and the windows cover what can be.
ConflictWindowResult findConflictWindows(const ::ompl::base::SpaceInformation& si, const SynchronousPath& path);

}  // namespace multiarm::planning::repair
