#include "multiarm/planning/fixed_paths/fixed_paths.hpp"

#include <ompl/base/PlannerTerminationCondition.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/time_limit.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/repair/path_repair.hpp"
#include "multiarm/planning/smoothing/composite_smoothing.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::fixed_paths {
namespace {

namespace ob = ::ompl::base;
namespace tr = multiarm::trajectory;

/// Samples of the profiled path that a detour keeps where the path is free: a colliding
/// stretch of a 24 s scan is then replaced by a window of a few seconds, not by a whole leg.
constexpr int kDetourPathSamples = 17;
/// Clearance a detour keeps from the obstacles where it can [m].
constexpr double kDetourPadding = 0.02;
/// Share of PlanOptions::time_limit_s given to the detours of all robots together.
constexpr double kDetourBudgetShare = 0.25;

std::string knotName(std::size_t k, std::size_t count) {
  if (k == 0) return "start";
  if (k + 1 == count) return "goal";
  if (count == 4) return k == 1 ? "lift_off" : "set_down";
  return "knot " + std::to_string(k);
}

/// The composite vector of @p world's scene with robot @p r at @p q and the other robots' entries
/// NaN (they are outside the queries' robot masks, so never posed or read).
Eigen::VectorXd robotAlone(const collision::CollisionWorld& world, int r, const Eigen::VectorXd& q) {
  const scene::Robot& robot = world.scene().robots()[static_cast<std::size_t>(r)];
  Eigen::VectorXd out = Eigen::VectorXd::Constant(world.scene().totalDof(), std::numeric_limits<double>::quiet_NaN());
  out.segment(robot.offset, robot.dof()) = q;
  return out;
}

/// The first knot of @p task that puts robot @p r of @p world (the plan's world; the other robots
/// are not posed) in collision with the static scene or itself, as "its lift_off:
/// transmitter/antenna touches sand"; "" when every knot is free.
std::string knotCollision(collision::CollisionWorld& world, int r, const scene::ArmTask& task) {
  const std::vector<Eigen::VectorXd> knots = task.knots();
  collision::CollisionRequest alone;
  alone.robots = std::uint64_t{1} << r;
  for (std::size_t k = 0; k < knots.size(); ++k) {
    const collision::CollisionResult c = world.collide(robotAlone(world, r, knots[k]), alone);
    if (c.in_collision) {
      return "its " + knotName(k, knots.size()) + " is in collision: " + world.bodyName(c.first_a) + " touches " +
             world.bodyName(c.first_b);
    }
  }
  return "";
}

/// What robot @p r of @p world (alone: the other robots are not posed) is closest to at time
/// @p t of @p trajectory, as "loader/gripper runs into press at t = 4.33 s" (the certifier's
/// violation may only say the clearance got too small to certify, without the bodies).
std::string closestAt(collision::CollisionWorld& world, int r, const tr::JointTrajectory& trajectory, double t) {
  collision::DistanceRequest alone;
  alone.robots = std::uint64_t{1} << r;
  const collision::DistanceResult d = world.distance(robotAlone(world, r, trajectory.evaluate(t).positions), alone);
  const collision::PairDistance& p = d.obstacle.distance <= d.self.distance ? d.obstacle : d.self;
  std::ostringstream o;
  o.precision(3);
  // The certifier stops where the clearance is too small to step past (a hair before contact).
  constexpr double kContact = 1e-4;  // [m]
  o << world.bodyName(p.a) << (p.distance > kContact ? " comes within " : " runs into ");
  if (p.distance > kContact) o << p.distance << " m of ";
  o << world.bodyName(p.b) << " at t = " << t << " s";
  return o.str();
}

}  // namespace

const char* toString(FixedPathKind kind) {
  switch (kind) {
    case FixedPathKind::Profiled:
      return "profiled";
    case FixedPathKind::RestAtKnots:
      return "rest-at-knots";
    case FixedPathKind::StaticDetour:
      return "static-detour";
    case FixedPathKind::TipPath:
      return "tip-path";
  }
  return "?";
}

FixedPathsRequest fixedPathsRequest(const types::PlanOptions& options, int robot_count) {
  FixedPathsRequest r;
  r.profile = options.profile;
  r.planner = options.planner;
  r.seed = options.seed;
  r.certification = options.certification;
  r.certification.threads = resolveThreads(options.threads);  // the robots' paths side by side
  r.detour_time_limit_s = kDetourBudgetShare * options.time_limit_s / std::max(1, robot_count);
  return r;
}

tr::RobotTrajectories FixedPathsResult::trajectories() const {
  tr::RobotTrajectories out;
  out.reserve(paths.size());
  for (const FixedPath& p : paths) out.push_back(p.trajectory);
  return out;
}

std::string FixedPathsResult::note(tr::ProfileType profile) const {
  const std::string name = tr::profileTypeName(profile);
  std::string detours, rests;
  for (const FixedPath& p : paths) {
    if (p.kind == FixedPathKind::StaticDetour) {
      detours += (detours.empty() ? "static detour for " : "; static detour for ") + p.robot + " (" + p.static_hit +
                 " on the " + name + " path)";
    } else if (p.kind == FixedPathKind::RestAtKnots) {
      rests += (rests.empty() ? "" : ", ") + p.robot;
    }
  }
  if (!rests.empty()) rests = "rest-at-knots paths for " + rests + " (" + profileFallbackReason() + ")";
  return detours + (!detours.empty() && !rests.empty() ? "; " : "") + rests;
}

std::string FixedPathsResult::profileUsed(tr::ProfileType profile) const {
  std::string rests, detours, tips;
  int count = 0;
  for (const FixedPath& p : paths) {
    if (p.kind == FixedPathKind::StaticDetour) detours += (detours.empty() ? "" : ", ") + p.robot;
    if (p.kind == FixedPathKind::TipPath) tips += (tips.empty() ? "" : ", ") + p.robot;
    if (p.kind != FixedPathKind::RestAtKnots) continue;
    rests += (rests.empty() ? "" : ", ") + p.robot;
    ++count;
  }
  if (count > 0 && count == static_cast<int>(paths.size())) return toString(FixedPathKind::RestAtKnots);
  std::string out;
  if (!tips.empty()) out = "tip-path for " + tips;
  if (!detours.empty()) out += (out.empty() ? "" : "; ") + std::string("static detour for ") + detours;
  if (!rests.empty()) out += (out.empty() ? "" : "; ") + std::string("rest-at-knots for ") + rests;
  return tr::profileTypeName(profile) + (out.empty() ? "" : " (" + out + ")");
}

std::string FixedPathsResult::profileFallbackReason() const {
  std::string out;
  for (const FixedPath& p : paths) {
    if (p.kind == FixedPathKind::RestAtKnots) out += (out.empty() ? "" : "; ") + p.robot + ": " + p.fallback_reason;
  }
  return out;
}

FixedPathsResult fixedPaths(const scene::Scene& scene, const scene::Problem& problem,
                            const FixedPathsRequest& request) {
  collision::CollisionWorld world(scene);
  return fixedPaths(world, problem, request);
}

FixedPathsResult fixedPaths(collision::CollisionWorld& world, const scene::Problem& problem,
                            const FixedPathsRequest& request) {
  const scene::Scene& scene = world.scene();
  ompl::checkPlannerName(request.planner, "option planner");
  if (!(request.detour_time_limit_s > 0.0) || !std::isfinite(request.detour_time_limit_s)) {
    throw Error("fixed paths: detour_time_limit_s = " + formatValue(request.detour_time_limit_s) +
                " (must be a positive number of seconds)");
  }
  FixedPathsResult out;
  types::CertificationSettings certification = request.certification;
  certification.deadline = request.deadline;
  auto timedOut = [&](const std::string& robot) {
    out.outcome = types::Outcome::GaveUp;
    out.reason = types::timeLimitReason(request.deadline, "the fixed path of robot " + robot);
    return out;
  };
  // A start, knot or goal that breaks a tool tolerance (issue #15) admits no motion either.
  if (const std::string broken = types::problemToolOrientationViolation(scene, problem); !broken.empty()) {
    out.outcome = types::Outcome::Impossible;
    out.reason = broken;
    return out;
  }
  // Each robot's profiled path and its check against the static scene, independent of the other
  // robots': made side by side on certification.threads threads (world copies), then taken in
  // robot order below as one after the other would be (an error is raised at its robot's turn).
  struct Profiled {
    std::optional<FixedPath> path;
    certification::CertificationResult check;
    std::exception_ptr error;
  };
  auto profile = [&](collision::CollisionWorld& w, int r, Profiled& p) {
    try {
      std::string fallback;
      FixedPath path(scene.robots()[static_cast<std::size_t>(r)].name,
                     profiledTrajectory(scene, problem, r, request.profile, &fallback));
      path.kind = fallback.empty() ? FixedPathKind::Profiled : FixedPathKind::RestAtKnots;
      path.fallback_reason = std::move(fallback);
      if (problem.arms[static_cast<std::size_t>(r)].tip_path.has_value()) path.kind = FixedPathKind::TipPath;
      // The robot alone with the obstacles (the other robots are the coordination's business),
      // in the plan's world: the others are outside the certification's robot mask.
      if (request.certification.enabled)
        p.check = certification::certifyRobotTrajectory(w, r, path.trajectory, certification);
      p.path.emplace(std::move(path));
    } catch (...) {
      p.error = std::current_exception();
    }
  };
  std::vector<Profiled> profiles(static_cast<std::size_t>(scene.robotCount()));
  const int workers = std::clamp(certification.threads, 1, std::max(1, scene.robotCount()));
  if (workers > 1) {
    std::vector<std::unique_ptr<collision::CollisionWorld>> copies;
    for (int w = 1; w < workers; ++w) copies.push_back(std::make_unique<collision::CollisionWorld>(world));
    parallelFor(scene.robotCount(), workers, [&](int r, int worker) {
      if (request.deadline.passed()) return;  // left to its turn below, which gives up
      profile(worker == 0 ? world : *copies[static_cast<std::size_t>(worker - 1)], r,
              profiles[static_cast<std::size_t>(r)]);
    });
  }
  for (int r = 0; r < scene.robotCount(); ++r) {
    if (request.deadline.passed()) return timedOut(scene.robots()[static_cast<std::size_t>(r)].name);
    Profiled& made = profiles[static_cast<std::size_t>(r)];
    if (!made.path && !made.error) profile(world, r, made);
    if (made.error) std::rethrow_exception(made.error);
    FixedPath path = std::move(*made.path);
    const bool tip_path = problem.arms[static_cast<std::size_t>(r)].tip_path.has_value();
    if (!request.certification.enabled) {
      out.paths.push_back(std::move(path));
      continue;
    }
    const certification::CertificationResult& profiled = made.check;
    out.distance_queries += profiled.distance_queries;
    if (profiled.timed_out) return timedOut(path.robot);
    if (profiled.collision_free) {
      out.paths.push_back(std::move(path));
      continue;
    }
    if (tip_path) {  // a tool path is the motion asked for: it is not replanned around obstacles
      out.outcome = types::Outcome::Impossible;
      out.reason = "robot " + path.robot + ": its tip_path " +
                   closestAt(world, r, path.trajectory, profiled.first_violation_time_s) +
                   " (a tool path is followed as given, never replanned)";
      return out;
    }
    const scene::ArmTask& task = problem.arms[static_cast<std::size_t>(r)];
    const std::string knot = knotCollision(world, r, task);
    if (!knot.empty()) {
      out.outcome = types::Outcome::Impossible;
      out.reason = "robot " + path.robot + ": " + knot + " (no motion can start, pass or end there)";
      return out;
    }

    // Single-arm plan against the static scene: repair only the stretches of the profiled path
    // that the certified validator rejects, in the robot's own joint space.
    path.static_hit = closestAt(world, r, path.trajectory, profiled.first_violation_time_s);
    // The detour is planned in the robot's own joint space (the OMPL space of a one-robot
    // scene): the only place a second collision model is built, and only for this robot.
    const scene::Scene alone = scene.withRobots({r});
    collision::CollisionWorld alone_world(alone);
    const repair::SynchronousPath original = repair::sampleSynchronous(alone, {path.trajectory}, kDetourPathSamples);
    const ompl::OmplSeedScope seed(request.seed);
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        ompl::timeLimitCondition(std::min(request.detour_time_limit_s, request.deadline.remaining_s())),
        ompl::timeLimitCondition(request.deadline));
    // Plan keeping kDetourPadding from the obstacles (a shortcut detour otherwise grazes the
    // obstacle it goes round); without it when the path has to run closer (e.g. a pick from a
    // table a few millimetres below the gripper).
    ompl::SpaceInformationOptions padded;
    padded.certified.padding = kDetourPadding;
    repair::PathModificationResult detour =
        repair::modifyPath(ompl::makeSpaceInformation(alone_world, padded), original, request.planner, ptc);
    path.planner_calls = detour.planner_calls;
    if (!detour.solved && !ptc()) {
      detour = repair::modifyPath(ompl::makeSpaceInformation(alone_world), original, request.planner, ptc);
      path.planner_calls += detour.planner_calls;
    }
    if (!detour.solved && request.deadline.passed()) return timedOut(path.robot);
    if (!detour.solved) {
      out.reason = "robot " + path.robot + ": " + path.static_hit + " on its " + tr::profileTypeName(request.profile) +
                   " path, and no single-arm plan around the obstacles: " + detour.reason;
      return out;
    }
    // The monotone quintic through the waypoints, resting at the detour's corners so that it
    // follows the certified polyline there; if smoothing still cuts into an obstacle, rest
    // everywhere (the certified polyline exactly). Not the clamped cubic spline: it starts and
    // ends at rest but with an acceleration, and a fixed path must start and end with zero
    // acceleration, since the coordination may hold the robot at its start (a delay) or goal.
    smoothing::CompositeSmoothingRequest smoothing;
    smoothing.waypoints = detour.waypoints;
    smoothing.profile = tr::ProfileType::CubicSpline;
    smoothing.monotone = true;
    smoothing.per_segment_scaling = true;  // the detour's slow corners must not slow the whole path
    smoothing.stops = repair::restAtPlannerCorners(detour);
    const smoothing::TrajectoryCertifier certify = [&](const tr::RobotTrajectories& trajectories) {
      const certification::CertificationResult c =
          certification::certifyTrajectories(alone_world, trajectories, certification);
      out.distance_queries += c.distance_queries;
      return smoothing::verdictOf(c);
    };
    smoothing::CertifiedSmoothingResult smooth = smoothing::smoothAndCertify(alone, smoothing, certify);
    if (!smooth.ok && request.deadline.passed()) return timedOut(path.robot);
    if (!smooth.ok) {
      smoothing.stops.assign(detour.waypoints.size(), 1);
      smoothing.monotone = true;
      smooth = smoothing::smoothAndCertify(alone, smoothing, certify, 0);
    }
    if (!smooth.ok && request.deadline.passed()) return timedOut(path.robot);
    if (!smooth.ok) {
      out.reason =
          "robot " + path.robot + ": the single-arm detour around the obstacles does not certify: " + smooth.reason;
      return out;
    }
    path.trajectory = smooth.smoothing.robots.front();
    path.kind = FixedPathKind::StaticDetour;
    path.smoothing_refinements = smooth.refinements;
    out.paths.push_back(std::move(path));
  }
  out.outcome = types::Outcome::Done;
  return out;
}

}  // namespace multiarm::planning::fixed_paths
