#include "multiarm/planning/path_modification/path_modification.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/fixed_paths/plan_context.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"
#include "multiarm/planning/ompl/time_limit.hpp"
#include "multiarm/planning/smoothing/blended_timing.hpp"
#include "multiarm/planning/smoothing/composite_smoothing.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning {

namespace ob = ompl::base;

namespace {

// Antennas held (issue #15): a robot with a tool tolerance keeps each wrist joint in the planner's
// sampling bounds between the values the problem gives it (start, knots, goal; pinned where they
// agree), so that no sampled state tilts its tool further than the problem does; holding the
// wrists after planning (repair's hold_joints) is only best effort. Validity still uses the joint limits
// (CompositeSpace::satisfiesBounds).
void pinHeldWrists(const scene::Scene& scene, const scene::Problem& problem, const ob::SpaceInformationPtr& si) {
  auto* space = si->getStateSpace()->as<ob::RealVectorStateSpace>();
  ob::RealVectorBounds bounds = space->getBounds();
  bool pinned = false;
  for (std::size_t r = 0; r < scene.robots().size(); ++r) {
    const scene::Robot& robot = scene.robots()[r];
    if (!std::isfinite(robot.tool_tilt_tolerance) && !std::isfinite(robot.tool_yaw_tolerance)) continue;
    const scene::ArmTask& arm = problem.arms[r];
    for (const int j : revoluteJointIndices(scene)) {
      const int k = j - robot.offset;
      if (k < 0 || k >= robot.dof()) continue;
      // Pinned where start, knots and goal agree; else kept between the values they take (a
      // wrist sampled over its whole range tilts the antenna past the tolerance: random pairs
      // whose goal wrist differed by 0.01 rad failed 6 times in 8 that way).
      double lo = std::min(arm.start[k], arm.goal[k]), hi = std::max(arm.start[k], arm.goal[k]);
      for (const auto* knot : {&arm.lift_off, &arm.set_down}) {
        if (*knot) lo = std::min(lo, (**knot)[k]), hi = std::max(hi, (**knot)[k]);
      }
      auto& low = bounds.low[static_cast<std::size_t>(j)];
      auto& high = bounds.high[static_cast<std::size_t>(j)];
      low = std::max(low, lo);
      high = std::min(high, hi);
      pinned = true;
    }
  }
  if (pinned) space->setBounds(bounds);
}

/// Sampling step of the report's path lengths [s] (every knot is sampled too): the motions
/// last tens of seconds, and the lengths are figures for comparison, not part of any
/// guarantee. Between knots the paths are nearly straight (rest-to-rest detour segments are
/// exactly straight in joint space): on crossing, head_on and san_diego, seeds 1-10, the
/// lengths at 0.2 s differ from those at 1 ms by at most 3e-5 (relative).
constexpr double kMetricsStep = 0.2;

/// The makespan of @p waypoints timed resting where @p stops says (uncertified) [s]: the smooth
/// blended timing's budget. Infinite when that timing cannot be built (the blended timing is
/// then time-optimal).
double restAtCornersMakespan(const scene::Scene& scene, const std::vector<Eigen::VectorXd>& waypoints,
                             const std::vector<char>& stops, trajectory::ProfileType profile) {
  CompositeSmoothingRequest rest;
  rest.waypoints = waypoints;
  rest.profile = profile;
  rest.stops = stops;
  double makespan = 0.0;
  try {
    const CompositeSmoothingResult timed = smoothCompositePath(scene, rest);
    if (!timed.ok) return std::numeric_limits<double>::infinity();
    for (const auto& t : timed.robots) makespan = std::max(makespan, t.endTime());
  } catch (const Error&) {
    return std::numeric_limits<double>::infinity();
  }
  return makespan;
}

}  // namespace

PlanResult planPathModification(PlanContext& context, const PathModificationOptions& pm) {
  const scene::Scene& scene = context.scene();
  const PlanOptions& options = context.options();
  const Deadline& deadline = context.deadline();
  PhaseClock& clock = context.clock();
  PlanStatistics& stats = context.statistics();
  if (!(pm.planning_margin_m >= 0.0) || !std::isfinite(pm.planning_margin_m)) {
    throw Error("path modification option planning_margin_m: " + formatValue(pm.planning_margin_m) + " (must be >= 0)");
  }
  // Fixed paths (the same as time adjustment's, built once per plan() call: profiled, or a
  // single-arm detour where a profiled path hits the static scene) and their classification.
  const FixedPathsResult& fixed_paths = context.fixedPaths();
  context.classification();
  PlanResult result = context.newResult(Strategy::PathModification);
  result.report.method = options.planner;
  clock.skip();
  if (deadline.passed()) {  // before the collision model and the planner's setup are built
    result.status = fixed_paths.ok() ? PlanStatus::Failed : planStatus(fixed_paths.outcome);
    result.reason = fixed_paths.ok() ? timeLimitReason(deadline, "path modification (setup)")
                                     : "fixed paths: " + fixed_paths.reason;
    return result;
  }

  collision::CollisionWorld& world = context.world();
  SpaceInformationOptions padded;
  padded.safety_distance = scene.safetyDistance() + pm.planning_margin_m;
  ob::SpaceInformationPtr si = makeSpaceInformation(world, padded);
  pinHeldWrists(scene, context.problem(), si);
  clock.lap(result.report, "setup");
  const CertificationSettings certification = context.certification();
  auto certify = [&](const trajectory::RobotTrajectories& trajectories, bool check_jerk = false) {
    CertificationSettings settings = certification;
    settings.check_jerk = settings.check_jerk || check_jerk;
    const CertificationResult c = certifyTrajectories(world, trajectories, settings);
    stats.addQueries("certification", c.distance_queries);
    result.report.min_clearance_m = c.min_clearance_m;
    return c;
  };
  long planner_queries = 0;  // of the space informations already replaced
  auto plannerQueries = [&]() {
    long checks = 0;
    if (auto vc = std::dynamic_pointer_cast<CompositeValidityChecker>(si->getStateValidityChecker())) {
      checks += static_cast<long>(vc->checkCount());
    }
    if (auto mv = std::dynamic_pointer_cast<CertifiedMotionValidator>(si->getMotionValidator())) {
      checks += static_cast<long>(mv->distanceQueries());
    }
    return checks;
  };
  auto finish = [&]() {
    stats.addQueries("path_modification", planner_queries + plannerQueries());
    if (result.solved()) {
      fillTrajectoryMetrics(scene, result.trajectories, result.report, kMetricsStep);
      clock.lap(result.report, "metrics");
    }
    return result;
  };
  // A phase begun (or a result found) past the deadline: failed, naming the phase.
  auto timedOut = [&](const std::string& phase) {
    result.status = PlanStatus::Failed;
    result.reason = timeLimitReason(deadline, phase);
    result.trajectories.clear();
    return finish();
  };

  if (!fixed_paths.ok()) {
    result.status = planStatus(fixed_paths.outcome);
    result.reason = "fixed paths: " + fixed_paths.reason;
    return finish();
  }
  const trajectory::RobotTrajectories fixed = fixed_paths.trajectories();
  const std::string path_note = fixed_paths.note(options.profile);
  const SynchronousPath original = sampleSynchronous(scene, fixed, pm.path_samples);
  clock.lap(result.report, "paths");
  if (deadline.passed()) return timedOut("path modification (before the planner)");

  // Conflict windows, local repairs, fallback.
  PathModificationOptions repair_options = pm;
  if (pm.hold_revolute_joints) {
    for (const int j : revoluteJointIndices(scene)) repair_options.hold_joints.push_back(j);
  }
  const OmplSeedScope seed(options.seed);
  const ob::PlannerTerminationCondition ptc = timeLimitCondition(deadline);
  PathModificationResult modified = modifyPath(si, original, options.planner, ptc, repair_options);
  if (!modified.solved && pm.planning_margin_m > 0.0 && !ptc()) {
    // Without the margin (e.g. a start closer than safety distance + margin).
    planner_queries += plannerQueries();
    si = makeSpaceInformation(world);
    pinHeldWrists(scene, context.problem(), si);
    modified = modifyPath(si, original, options.planner, ptc, repair_options);
  }
  if (!modified.solved && deadline.passed()) {
    clock.lap(result.report, "path_modification");
    return timedOut("path modification (" + options.planner + "): " + modified.reason);
  }
  if (!modified.solved) {
    clock.lap(result.report, "path_modification");
    result.status = PlanStatus::Failed;
    result.reason = modified.reason;
    return finish();
  }
  const int rests_flowed = modified.windows.empty() ? 0 : flowThroughRests(*si, modified.waypoints);
  clock.lap(result.report, "path_modification");
  if (deadline.passed()) return timedOut("path modification (a path was found, not yet smoothed and certified)");

  // Nothing to change: the fixed trajectories themselves, when they certify.
  if (modified.windows.empty()) {
    const CertificationResult c = certify(fixed);
    clock.lap(result.report, "certification");
    if (c.timed_out) return timedOut("the certification of the fixed paths");
    if (c.certified || !options.certification.enabled) {
      result.status = PlanStatus::Solved;
      result.trajectories = fixed;
      result.report.certified = c.certified;
      if (!path_note.empty()) result.report.method += " (nothing to repair); " + path_note;
      return finish();
    }
  }

  // Corner blending (issue #15): the repaired composite path through a BlendedPath, timed
  // time-optimal and jerk-limited, certified (jerk included); failing blends are shrunk.
  std::string blend_note;
  if (pm.blend_tolerance > 0.0) {
    BlendedTimingRequest blend;
    blend.waypoints = modified.waypoints;
    const int shortcut = pm.shortcut_waypoints ? shortcutWaypoints(*si, blend.waypoints) : 0;
    blend.tolerance = pm.blend_tolerance;
    blend.scaling = pm.scaling;
    blend.deadline = deadline;
    if (pm.smooth_timing) {
      blend.max_duration =
          kSmoothTimingAllowance *
          restAtCornersMakespan(scene, blend.waypoints, std::vector<char>(blend.waypoints.size(), 1), options.profile);
    }
    const BlendedTimingResult blended =
        blendAndCertify(scene, blend, [&](const trajectory::RobotTrajectories& trajectories) {
          if (!options.certification.enabled) {
            SmoothingVerdict v;
            v.ok = true;
            return v;
          }
          return verdictOf(certify(trajectories, true));
        });
    clock.lap(result.report, "blending_and_certification");
    if (blended.ok) {
      result.status = PlanStatus::Solved;
      result.trajectories = blended.robots;
      result.profile = trajectory::profileTypeName(trajectory::ProfileType::TimeOptimal);
      result.report.certified = options.certification.enabled;
      result.report.method = options.planner + (modified.fallback ? " start-to-goal fallback" : " local repair") +
                             ", blended corners, " +
                             (shortcut ? std::to_string(shortcut) + " waypoints shortcut away, " : std::string()) +
                             std::to_string(blended.shrinks) + " blend shrinks" +
                             (blended.acceleration_share < 1.0
                                  ? ", smooth timing at " + formatValue(blended.acceleration_share) +
                                        " of the acceleration limits within " + formatValue(blend.max_duration) + " s"
                                  : std::string()) +
                             (rests_flowed ? ", " + std::to_string(rests_flowed) + " rests flowed" : "") +
                             (path_note.empty() ? "" : "; " + path_note);
      return finish();
    }
    // Not certified within the time limit: the stop-at-corner smoothing below.
    if (deadline.passed()) return timedOut("blending (last attempt: " + blended.reason + ")");
    blend_note = "; blended corners not certified (" + blended.reason + ")";
  }

  // Smoothing with shared waypoint times, certification, midpoint refinement.
  CompositeSmoothingRequest request;
  request.waypoints = modified.waypoints;
  request.profile = options.profile;
  request.stops = restAtPlannerCorners(modified);
  const TrajectoryCertifier certifier = [&](const trajectory::RobotTrajectories& trajectories) {
    if (!options.certification.enabled) {
      SmoothingVerdict v;
      v.ok = true;
      return v;
    }
    return verdictOf(certify(trajectories));
  };
  const CertifiedSmoothingResult smooth = smoothAndCertify(scene, request, certifier, pm.max_smoothing_refinements);
  clock.lap(result.report, "smoothing_and_certification");
  result.profile = smoothingProfileName(smooth.smoothing);
  if (!smooth.ok && deadline.passed())
    return timedOut("smoothing and certification (last attempt: " + smooth.reason + ")");
  if (!smooth.ok) {
    result.status = PlanStatus::Failed;
    result.reason = "smoothing: " + smooth.reason;
    return finish();
  }
  result.status = PlanStatus::Solved;
  result.trajectories = smooth.smoothing.robots;
  result.report.certified = options.certification.enabled;
  result.report.method = options.planner + (modified.fallback ? " start-to-goal fallback" : " local repair") + ", " +
                         std::to_string(smooth.refinements) + " smoothing refinements" +
                         (path_note.empty() ? "" : "; " + path_note) + blend_note;
  return finish();
}

PlanResult planPathModification(const scene::Scene& scene, const scene::Problem& problem, const PlanOptions& options,
                                const PathModificationOptions& pm) {
  PlanContext context(scene, problem, options);
  PlanResult result = planPathModification(context, pm);
  context.finish(result);
  return result;
}

PathModificationOptions pathModificationOptions(const PlanOptions& options) {
  PathModificationOptions pm;
  pm.blend_tolerance = options.blend_tolerance;
  pm.scaling = options.path_modification_scaling;
  pm.smooth_timing = options.smooth_path_timing;
  return pm;
}

PlanResult planPathModification(PlanContext& context) {
  return planPathModification(context, pathModificationOptions(context.options()));
}

PlanResult planPathModification(const scene::Scene& scene, const scene::Problem& problem, const PlanOptions& options) {
  return planPathModification(scene, problem, options, pathModificationOptions(options));
}

}  // namespace multiarm::planning
