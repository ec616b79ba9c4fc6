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

namespace multiarm::planning::path_modification {

namespace ob = ::ompl::base;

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
    for (const int j : repair::revoluteJointIndices(scene)) {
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
  smoothing::CompositeSmoothingRequest rest;
  rest.waypoints = waypoints;
  rest.profile = profile;
  rest.stops = stops;
  double makespan = 0.0;
  try {
    const smoothing::CompositeSmoothingResult timed = smoothing::smoothCompositePath(scene, rest);
    if (!timed.ok) return std::numeric_limits<double>::infinity();
    for (const auto& t : timed.robots) makespan = std::max(makespan, t.endTime());
  } catch (const Error&) {
    return std::numeric_limits<double>::infinity();
  }
  return makespan;
}

}  // namespace

types::PlanResult planPathModification(fixed_paths::PlanContext& context, const repair::PathModificationOptions& pm) {
  const scene::Scene& scene = context.scene();
  const types::PlanOptions& options = context.options();
  const types::Deadline& deadline = context.deadline();
  types::PhaseClock& clock = context.clock();
  types::PlanStatistics& stats = context.statistics();
  if (!(pm.planning_margin_m >= 0.0) || !std::isfinite(pm.planning_margin_m)) {
    throw Error("path modification option planning_margin_m: " + formatValue(pm.planning_margin_m) + " (must be >= 0)");
  }
  // Fixed paths (the same as time adjustment's, built once per plan() call: profiled, or a
  // single-arm detour where a profiled path hits the static scene) and their classification.
  const fixed_paths::FixedPathsResult& fixed_paths = context.fixedPaths();
  context.classification();
  types::PlanResult result = context.newResult(types::Strategy::PathModification);
  result.report.method = options.planner;
  clock.skip();
  if (deadline.passed()) {  // before the collision model and the planner's setup are built
    result.status = fixed_paths.ok() ? types::PlanStatus::Failed : types::planStatus(fixed_paths.outcome);
    result.reason = fixed_paths.ok() ? types::timeLimitReason(deadline, "path modification (setup)")
                                     : "fixed paths: " + fixed_paths.reason;
    return result;
  }

  collision::CollisionWorld& world = context.world();
  ompl::SpaceInformationOptions padded;
  padded.safety_distance = scene.safetyDistance() + pm.planning_margin_m;
  ob::SpaceInformationPtr si = ompl::makeSpaceInformation(world, padded);
  pinHeldWrists(scene, context.problem(), si);
  clock.lap(result.report, "setup");
  const types::CertificationSettings certification = context.certification();
  auto certify = [&](const trajectory::RobotTrajectories& trajectories, bool check_jerk = false) {
    types::CertificationSettings settings = certification;
    settings.check_jerk = settings.check_jerk || check_jerk;
    const certification::CertificationResult c = certification::certifyTrajectories(world, trajectories, settings);
    stats.addQueries("certification", c.distance_queries);
    result.report.min_clearance_m = c.min_clearance_m;
    return c;
  };
  long planner_queries = 0;  // of the space informations already replaced
  auto plannerQueries = [&]() {
    long checks = 0;
    if (auto vc = std::dynamic_pointer_cast<ompl::CompositeValidityChecker>(si->getStateValidityChecker())) {
      checks += static_cast<long>(vc->checkCount());
    }
    if (auto mv = std::dynamic_pointer_cast<ompl::CertifiedMotionValidator>(si->getMotionValidator())) {
      checks += static_cast<long>(mv->distanceQueries());
    }
    return checks;
  };
  auto finish = [&]() {
    stats.addQueries("path_modification", planner_queries + plannerQueries());
    if (result.solved()) {
      types::fillTrajectoryMetrics(scene, result.trajectories, result.report, kMetricsStep);
      clock.lap(result.report, "metrics");
    }
    return result;
  };
  // A phase begun (or a result found) past the deadline: failed, naming the phase.
  auto timedOut = [&](const std::string& phase) {
    result.status = types::PlanStatus::Failed;
    result.reason = types::timeLimitReason(deadline, phase);
    result.trajectories.clear();
    return finish();
  };

  if (!fixed_paths.ok()) {
    result.status = types::planStatus(fixed_paths.outcome);
    result.reason = "fixed paths: " + fixed_paths.reason;
    return finish();
  }
  const trajectory::RobotTrajectories fixed = fixed_paths.trajectories();
  const std::string path_note = fixed_paths.note(options.profile);
  const repair::SynchronousPath original = repair::sampleSynchronous(scene, fixed, pm.path_samples);
  clock.lap(result.report, "paths");
  if (deadline.passed()) return timedOut("path modification (before the planner)");

  // Conflict windows, local repairs, fallback.
  repair::PathModificationOptions repair_options = pm;
  if (pm.hold_revolute_joints) {
    for (const int j : repair::revoluteJointIndices(scene)) repair_options.hold_joints.push_back(j);
  }
  const ompl::OmplSeedScope seed(options.seed);
  const ob::PlannerTerminationCondition ptc = ompl::timeLimitCondition(deadline);
  repair::PathModificationResult modified = repair::modifyPath(si, original, options.planner, ptc, repair_options);
  if (!modified.solved && pm.planning_margin_m > 0.0 && !ptc()) {
    // Without the margin (e.g. a start closer than safety distance + margin).
    planner_queries += plannerQueries();
    si = ompl::makeSpaceInformation(world);
    pinHeldWrists(scene, context.problem(), si);
    modified = repair::modifyPath(si, original, options.planner, ptc, repair_options);
  }
  if (!modified.solved && deadline.passed()) {
    clock.lap(result.report, "path_modification");
    return timedOut("path modification (" + options.planner + "): " + modified.reason);
  }
  if (!modified.solved) {
    clock.lap(result.report, "path_modification");
    result.status = types::PlanStatus::Failed;
    result.reason = modified.reason;
    return finish();
  }
  const int rests_flowed = modified.windows.empty() ? 0 : repair::flowThroughRests(*si, modified.waypoints);
  clock.lap(result.report, "path_modification");
  if (deadline.passed()) return timedOut("path modification (a path was found, not yet smoothed and certified)");

  // Nothing to change: the fixed trajectories themselves, when they certify.
  if (modified.windows.empty()) {
    const certification::CertificationResult c = certify(fixed);
    clock.lap(result.report, "certification");
    if (c.timed_out) return timedOut("the certification of the fixed paths");
    if (c.certified || !options.certification.enabled) {
      result.status = types::PlanStatus::Solved;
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
    smoothing::BlendedTimingRequest blend;
    blend.waypoints = modified.waypoints;
    const int shortcut = pm.shortcut_waypoints ? repair::shortcutWaypoints(*si, blend.waypoints, deadline) : 0;
    blend.tolerance = pm.blend_tolerance;
    blend.scaling = pm.scaling;
    blend.deadline = deadline;
    if (pm.smooth_timing) {
      blend.max_duration =
          smoothing::kSmoothTimingAllowance *
          restAtCornersMakespan(scene, blend.waypoints, std::vector<char>(blend.waypoints.size(), 1), options.profile);
    }
    const smoothing::BlendedTimingResult blended =
        smoothing::blendAndCertify(scene, blend, [&](const trajectory::RobotTrajectories& trajectories) {
          if (!options.certification.enabled) {
            smoothing::SmoothingVerdict v;
            v.ok = true;
            return v;
          }
          return smoothing::verdictOf(certify(trajectories, true));
        });
    clock.lap(result.report, "blending_and_certification");
    if (blended.ok) {
      result.status = types::PlanStatus::Solved;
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
  smoothing::CompositeSmoothingRequest request;
  request.waypoints = modified.waypoints;
  request.profile = options.profile;
  request.stops = repair::restAtPlannerCorners(modified);
  const smoothing::TrajectoryCertifier certifier = [&](const trajectory::RobotTrajectories& trajectories) {
    if (!options.certification.enabled) {
      smoothing::SmoothingVerdict v;
      v.ok = true;
      return v;
    }
    return smoothing::verdictOf(certify(trajectories));
  };
  const smoothing::CertifiedSmoothingResult smooth =
      smoothing::smoothAndCertify(scene, request, certifier, pm.max_smoothing_refinements);
  clock.lap(result.report, "smoothing_and_certification");
  result.profile = smoothing::smoothingProfileName(smooth.smoothing);
  if (!smooth.ok && deadline.passed())
    return timedOut("smoothing and certification (last attempt: " + smooth.reason + ")");
  if (!smooth.ok) {
    result.status = types::PlanStatus::Failed;
    result.reason = "smoothing: " + smooth.reason;
    return finish();
  }
  result.status = types::PlanStatus::Solved;
  result.trajectories = smooth.smoothing.robots;
  result.report.certified = options.certification.enabled;
  result.report.method = options.planner + (modified.fallback ? " start-to-goal fallback" : " local repair") + ", " +
                         std::to_string(smooth.refinements) + " smoothing refinements" +
                         (path_note.empty() ? "" : "; " + path_note) + blend_note;
  return finish();
}

types::PlanResult planPathModification(const scene::Scene& scene, const scene::Problem& problem,
                                       const types::PlanOptions& options, const repair::PathModificationOptions& pm) {
  fixed_paths::PlanContext context(scene, problem, options);
  types::PlanResult result = planPathModification(context, pm);
  context.finish(result);
  return result;
}

repair::PathModificationOptions pathModificationOptions(const types::PlanOptions& options) {
  repair::PathModificationOptions pm;
  pm.blend_tolerance = options.blend_tolerance;
  pm.scaling = options.path_modification_scaling;
  pm.smooth_timing = options.smooth_path_timing;
  return pm;
}

types::PlanResult planPathModification(fixed_paths::PlanContext& context) {
  return planPathModification(context, pathModificationOptions(context.options()));
}

types::PlanResult planPathModification(const scene::Scene& scene, const scene::Problem& problem,
                                       const types::PlanOptions& options) {
  return planPathModification(scene, problem, options, pathModificationOptions(options));
}

}  // namespace multiarm::planning::path_modification
