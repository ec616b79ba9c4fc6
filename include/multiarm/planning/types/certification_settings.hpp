#pragma once
/// @file
/// Settings of the continuous-time certification (certification/certification.hpp): a type of
/// the planning vocabulary, held by PlanOptions and by the certifier's callers in every layer.

#include <cstdint>

#include "multiarm/planning/types/deadline.hpp"

namespace multiarm::planning::types {

/// Continuous-time certification of returned trajectories (see certification.hpp).
struct CertificationSettings {
  bool enabled = true;            ///< false only for experiments; an uncertified plan is never "solved" otherwise
  double min_time_step_s = 1e-5;  ///< smallest step; a clearance needing less is a violation [s]
  double max_time_step_s = 0.25;  ///< largest step even far from everything [s]
  /// Relative tolerance on velocity/acceleration limits (peak ≤ limit·(1 + tol)).
  double limit_tolerance = 1e-6;
  /// Tolerance on position limits and continuity [m or rad].
  double position_tolerance = 1e-9;
  /// Check every joint's jerk against the robot's jerk limits (exact peaks): set for the
  /// time-optimal profile, which enforces them; the thesis polynomials only report them.
  bool check_jerk = false;
  /// Sampling step of the tool orientation check against the robots' tool tolerances [s]
  /// (tool_orientation.hpp); only robots with a finite tolerance are constrained.
  double orientation_step_s = 1e-3;
  /// The planning call's deadline (PlanContext::deadline()): past it the certification stops,
  /// not certified (CertificationResult::timed_out). Default: never.
  Deadline deadline;
  /// Threads checking robot groups in parallel (certification.hpp); the verdict does not depend on it.
  /// A planning call sets it from PlanOptions::threads (certificationFor(), fixedPathsRequest()).
  int threads = 1;
  /// Robots certified, bit r = robot r of the scene (as CollisionRequest::robots). A robot outside
  /// the mask is not posed and its trajectory is not read (any placeholder will do): one robot
  /// against the obstacles in the plan's own world, without a one-robot world. Default: all.
  std::uint64_t robots = ~std::uint64_t{0};
};

}  // namespace multiarm::planning::types
