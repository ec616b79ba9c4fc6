#include "multiarm/planning/certification/verify_trajectories.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"

namespace multiarm::planning::certification {

Violation jointViolation(const scene::Robot& robot, int joint, double t, const std::string& what, double value,
                         double limit) {
  Violation v;
  v.robot = robot.name;
  v.joint = robot.jointNames()[static_cast<std::size_t>(joint)];
  v.t = t;
  v.what = what;
  v.value = value;
  v.limit = limit;
  return v;
}

void CheckOutcome::fail(Violation v) {
  if (violations == 0) first = std::move(v);
  ++violations;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void checkShape(const scene::Scene& scene, const std::vector<SampledTrajectory>& trajectories) {
  if (trajectories.size() != static_cast<std::size_t>(scene.robotCount())) {
    throw Error("verifyTrajectories: " + std::to_string(trajectories.size()) + " trajectories for the " +
                std::to_string(scene.robotCount()) + " robots of scene '" + scene.name() + "'");
  }
  for (std::size_t r = 0; r < trajectories.size(); ++r) {
    const SampledTrajectory& s = trajectories[r];
    const scene::Robot& robot = scene.robots()[r];
    const std::string where = "verifyTrajectories: robot '" + robot.name + "'";
    if (s.t.empty()) throw Error(where + ": no samples");
    if (s.positions.size() != s.t.size() || s.velocities.size() != s.t.size() || s.accelerations.size() != s.t.size()) {
      throw Error(where + ": " + std::to_string(s.t.size()) + " times but " + std::to_string(s.positions.size()) +
                  " positions, " + std::to_string(s.velocities.size()) + " velocities, " +
                  std::to_string(s.accelerations.size()) + " accelerations");
    }
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      for (const Eigen::VectorXd* v : {&s.positions[k], &s.velocities[k], &s.accelerations[k]}) {
        if (v->size() != robot.dof()) {
          throw Error(where + ": sample " + std::to_string(k) + " has " + std::to_string(v->size()) + " values for " +
                      std::to_string(robot.dof()) + " joints");
        }
      }
    }
  }
}

/// Position of a robot at time t: linear between its own samples, held before the first and
/// after the last. (The real motion deviates from this chord by at most A h²/8 per joint, which
/// the collision check adds as padding.)
Eigen::VectorXd chordAt(const SampledTrajectory& s, double t) {
  if (t <= s.t.front()) return s.positions.front();
  if (t >= s.t.back()) return s.positions.back();
  const auto it = std::upper_bound(s.t.begin(), s.t.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - s.t.begin()) - 1;
  const double u = (t - s.t[i]) / (s.t[i + 1] - s.t[i]);
  return s.positions[i] + u * (s.positions[i + 1] - s.positions[i]);
}

/// Largest displacement of a robot point away from its chord within the own sample interval
/// containing [t0, t1] (0 outside the robot's time range).
double chordPadding(const scene::Robot& robot, const SampledTrajectory& s, double t0, double t1) {
  if (t1 <= s.t.front() || t0 >= s.t.back()) return 0.0;
  const auto it = std::upper_bound(s.t.begin(), s.t.end(), t0);
  const std::size_t i = static_cast<std::size_t>(it - s.t.begin()) - 1;
  const double h = s.t[i + 1] - s.t[i];
  const Eigen::VectorXd deviation = robot.acceleration * (h * h / 8.0);
  return robotMotionBoundForDelta(robot, deviation);
}

/// Limits and continuity of one robot; false when its time stamps do not increase.
bool checkRobot(const scene::Robot& robot, const SampledTrajectory& s, double t_begin, double t_end,
                const VerificationSettings& settings, TrajectoryVerification& out) {
  const double tol = settings.position_tolerance, rel = settings.limit_tolerance;
  bool times_ok = true;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const double t = s.t[k];
    for (int j = 0; j < robot.dof(); ++j) {
      const double q = s.positions[k][j], v = s.velocities[k][j], a = s.accelerations[k][j];
      if (q < robot.lower[j] - tol) {
        out.position_limits.fail(jointViolation(robot, j, t, "below lower limit", q, robot.lower[j]));
      }
      if (q > robot.upper[j] + tol) {
        out.position_limits.fail(jointViolation(robot, j, t, "above upper limit", q, robot.upper[j]));
      }
      if (std::abs(v) > robot.velocity[j] * (1.0 + rel)) {
        out.velocity_limits.fail(jointViolation(robot, j, t, "|velocity| above limit", v, robot.velocity[j]));
      }
      if (std::abs(a) > robot.acceleration[j] * (1.0 + rel)) {
        out.acceleration_limits.fail(
            jointViolation(robot, j, t, "|acceleration| above limit", a, robot.acceleration[j]));
      }
    }
    if (k == 0) continue;
    const double h = t - s.t[k - 1];
    if (!(h > 0.0)) {
      Violation v;
      v.robot = robot.name;
      v.t = t;
      v.what = "time does not increase (previous t = " + formatValue(s.t[k - 1]) + ")";
      out.continuity.fail(v);
      times_ok = false;
      continue;
    }
    for (int j = 0; j < robot.dof(); ++j) {
      const double A = robot.acceleration[j] * (1.0 + rel);
      const double dv = s.velocities[k][j] - s.velocities[k - 1][j];
      if (std::abs(dv) > A * h + tol) {
        out.continuity.fail(
            jointViolation(robot, j, t, "velocity jump |Δv| larger than acceleration limit × Δt", dv, A * h));
      }
      const double dq = s.positions[k][j] - s.positions[k - 1][j];
      const double mismatch = dq - 0.5 * (s.velocities[k][j] + s.velocities[k - 1][j]) * h;
      if (std::abs(mismatch) > A * h * h / 4.0 + tol) {
        out.continuity.fail(
            jointViolation(robot, j, t, "position step inconsistent with the velocities", mismatch, A * h * h / 4.0));
      }
    }
  }
  // A robot whose samples end (or begin) while others still move must be at rest there.
  for (const auto& [k, t_other, what] :
       {std::tuple{s.t.size() - 1, t_end, "moving at its last sample before the trajectory ends"},
        std::tuple{std::size_t{0}, t_begin, "moving at its first sample after the trajectory begins"}}) {
    if (s.t[k] == t_other) continue;
    for (int j = 0; j < robot.dof(); ++j) {
      if (std::abs(s.velocities[k][j]) > tol) {
        out.continuity.fail(jointViolation(robot, j, s.t[k], what, s.velocities[k][j], 0.0));
      }
    }
  }
  return times_ok;
}

void checkEndpoints(const scene::Scene& scene, const scene::Problem& problem,
                    const std::vector<SampledTrajectory>& trajectories, double tol, CheckOutcome& out) {
  for (std::size_t r = 0; r < trajectories.size(); ++r) {
    const scene::Robot& robot = scene.robots()[r];
    const SampledTrajectory& s = trajectories[r];
    const auto& task = problem.arms[r];
    for (int j = 0; j < robot.dof(); ++j) {
      if (std::abs(s.positions.front()[j] - task.start[j]) > tol) {
        out.fail(jointViolation(robot, j, s.t.front(), "first position differs from the problem's start",
                                s.positions.front()[j], task.start[j]));
      }
      if (std::abs(s.positions.back()[j] - task.goal[j]) > tol) {
        out.fail(jointViolation(robot, j, s.t.back(), "last position differs from the problem's goal",
                                s.positions.back()[j], task.goal[j]));
      }
    }
  }
}

/// Every sample valid, then every chord between consecutive sample times certified free.
void checkCollisions(const scene::Scene& scene, const std::vector<SampledTrajectory>& trajectories,
                     CollisionVerification& out) {
  collision::CollisionWorld world(scene);
  std::vector<double> times;
  for (const SampledTrajectory& s : trajectories) times.insert(times.end(), s.t.begin(), s.t.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  auto composite = [&](double t) {
    Eigen::VectorXd q(scene.totalDof());
    for (std::size_t r = 0; r < trajectories.size(); ++r) {
      q.segment(scene.robots()[r].offset, scene.robots()[r].dof()) = chordAt(trajectories[r], t);
    }
    return q;
  };
  auto pairOf = [&](const scene::BodyRef& a, const scene::BodyRef& b) {
    return std::array<std::string, 2>{world.bodyName(a), world.bodyName(b)};
  };
  out.samples = times.size();
  Eigen::VectorXd previous;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Eigen::VectorXd q = composite(times[k]);
    const collision::CollisionResult c = world.collide(q);
    if (!c.valid()) {
      Violation v;
      v.t = times[k];
      v.what = c.in_collision ? "collision at a sample" : "closer than the safety distance at a sample";
      v.pair = pairOf(c.first_a, c.first_b);
      out.fail(v);
    }
    if (k > 0) {
      SegmentCertificationRequest request;
      request.from_start = true;
      for (std::size_t r = 0; r < trajectories.size(); ++r) {
        request.padding =
            std::max(request.padding, chordPadding(scene.robots()[r], trajectories[r], times[k - 1], times[k]));
      }
      const SegmentCertificationResult s = certifySegment(world, previous, q, request);
      ++out.segments_certified;
      out.distance_queries += s.distance_queries;
      out.min_robot_distance_m = std::min(out.min_robot_distance_m, s.min_robot_distance);
      out.min_self_distance_m = std::min(out.min_self_distance_m, s.min_self_distance);
      out.min_obstacle_distance_m = std::min(out.min_obstacle_distance_m, s.min_obstacle_distance);
      if (!s.free()) {
        Violation v;
        v.t = times[k - 1] + s.blocked_at * (times[k] - times[k - 1]);
        v.what = std::string("segment between samples not certified free (") + toString(s.status) + ", padding " +
                 formatValue(request.padding) + " m)";
        v.segment_t = std::array<double, 2>{times[k - 1], times[k]};
        out.fail(v);
      }
    } else {
      const collision::DistanceResult d = world.distance(q);
      ++out.distance_queries;
      out.min_robot_distance_m = d.robot_robot.distance;
      out.min_self_distance_m = d.self.distance;
      out.min_obstacle_distance_m = d.obstacle.distance;
    }
    previous = q;
  }
}

}  // namespace

TrajectoryVerification verifyTrajectories(const scene::Scene& scene, const std::vector<SampledTrajectory>& trajectories,
                                          const VerificationSettings& settings) {
  checkShape(scene, trajectories);
  const scene::Problem* problem = settings.problem ? &scene.problem(*settings.problem) : nullptr;
  TrajectoryVerification out;
  double t_begin = kInf, t_end = -kInf;
  for (const SampledTrajectory& s : trajectories) {
    t_begin = std::min(t_begin, s.t.front());
    t_end = std::max(t_end, s.t.back());
  }
  out.duration_s = t_end - t_begin;
  bool times_ok = true;
  for (std::size_t r = 0; r < trajectories.size(); ++r) {
    times_ok = checkRobot(scene.robots()[r], trajectories[r], t_begin, t_end, settings, out) && times_ok;
  }
  if (problem) {
    out.endpoints_checked = true;
    checkEndpoints(scene, *problem, trajectories, settings.endpoint_tolerance, out.endpoints);
  }
  if (times_ok) {
    checkCollisions(scene, trajectories, out.collision);
  } else {
    out.collision.skipped = "time stamps do not increase";
  }
  // Tool orientation at every sample (issue #15).
  for (std::size_t r = 0; r < trajectories.size(); ++r) {
    const scene::Robot& robot = scene.robots()[r];
    kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(robot.chain);
    const SampledTrajectory& st = trajectories[r];
    const double heading = types::toolOrientation(robot, st.positions.front(), fk).heading;
    double tilt = 0.0, yaw = 0.0;
    for (std::size_t k = 0; k < st.t.size(); ++k) {
      const types::ToolOrientation o = types::toolOrientation(robot, st.positions[k], fk);
      tilt = std::max(tilt, o.tilt);
      yaw = std::max(yaw, std::abs(types::headingChange(heading, o.heading)));
      const std::string broken = types::toolOrientationViolation(robot, o, heading);
      if (!broken.empty()) {
        Violation v;
        v.robot = robot.name;
        v.t = st.t[k];
        v.what = broken;
        const bool tilted = o.tilt > robot.tool_tilt_tolerance;
        v.value = (tilted ? o.tilt : std::abs(types::headingChange(heading, o.heading))) * 180.0 / M_PI;
        v.limit = (tilted ? robot.tool_tilt_tolerance : robot.tool_yaw_tolerance) * 180.0 / M_PI;
        out.tool_orientation.fail(v);
      }
    }
    out.worst_tilt_deg.push_back(tilt * 180.0 / M_PI);
    out.worst_yaw_deg.push_back(yaw * 180.0 / M_PI);
  }
  out.ok = out.position_limits.ok() && out.velocity_limits.ok() && out.acceleration_limits.ok() &&
           out.continuity.ok() && out.endpoints.ok() && times_ok && out.collision.ok() && out.tool_orientation.ok();
  return out;
}

}  // namespace multiarm::planning::certification
