#include "multiarm/planning/types/tool_orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/scene/problem.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::types {

namespace {
constexpr double kDegree = 180.0 / M_PI;
constexpr double kTwoPi = 2.0 * M_PI;
/// Longest step of the bounded orientation check [s] and the tilt up to which its heading bound is used [rad].
constexpr double kMaxStep = 0.25;
constexpr double kMaxBoundedTilt = 80.0 / kDegree;
}  // namespace

ToolOrientation toolOrientation(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q) {
  kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(robot.chain);
  return toolOrientation(robot, q, fk);
}

ToolOrientation toolOrientation(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                kinematics::ForwardKinematicsResult& fk) {
  kinematics::forwardKinematics(robot.chain, q, fk);
  const Eigen::Matrix3d R = robot.base.linear() * fk.tip_pose.linear();
  ToolOrientation o;
  o.tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  // Heading of the tool's x axis; when it points (nearly) straight up or down, that of -z's
  // horizontal part would be as arbitrary, so the y axis stands in.
  const Eigen::Vector3d x = R.col(0), y = R.col(1);
  o.heading = std::hypot(x.x(), x.y()) > 1e-6 ? std::atan2(x.y(), x.x()) : std::atan2(-y.x(), y.y());
  return o;
}

double headingChange(double from, double to) {
  double d = std::fmod(to - from, kTwoPi);
  if (d > M_PI) d -= kTwoPi;
  if (d <= -M_PI) d += kTwoPi;
  return d;
}

std::string toolOrientationViolation(const scene::Robot& robot, const ToolOrientation& at, double start_heading) {
  if (at.tilt > robot.tool_tilt_tolerance) {
    return "robot '" + robot.name + "' tool tilted " + formatValue(at.tilt * kDegree) +
           " deg from the vertical (tool_orientation_tolerance_deg " +
           formatValue(robot.tool_tilt_tolerance * kDegree) + ")";
  }
  const double yaw = std::abs(headingChange(start_heading, at.heading));
  if (yaw > robot.tool_yaw_tolerance) {
    return "robot '" + robot.name + "' tool turned " + formatValue(yaw * kDegree) +
           " deg about the vertical (tool_yaw_tolerance_deg " + formatValue(robot.tool_yaw_tolerance * kDegree) + ")";
  }
  return {};
}

std::string problemToolOrientationViolation(const scene::Scene& scene, const scene::Problem& problem) {
  if (static_cast<int>(problem.arms.size()) != scene.robotCount()) {
    throw Error("problem '" + problem.name + "' has " + std::to_string(problem.arms.size()) + " arms, the scene '" +
                scene.source() + "' has " + std::to_string(scene.robotCount()) + " robots");
  }
  for (int r = 0; r < scene.robotCount(); ++r) {
    const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
    if (!std::isfinite(robot.tool_tilt_tolerance) && !std::isfinite(robot.tool_yaw_tolerance)) continue;
    const std::vector<Eigen::VectorXd> knots = problem.arms[static_cast<std::size_t>(r)].knots();
    if (knots.empty() || knots.front().size() != robot.dof()) {
      throw Error("problem '" + problem.name + "': robot '" + robot.name + "' knots do not have " +
                  std::to_string(robot.dof()) + " entries");
    }
    const double heading = toolOrientation(robot, knots.front()).heading;
    for (std::size_t k = 0; k < knots.size(); ++k) {
      const std::string v = toolOrientationViolation(robot, toolOrientation(robot, knots[k]), heading);
      if (v.empty()) continue;
      const std::string where = k == 0 ? "start" : k + 1 == knots.size() ? "goal" : "knot " + std::to_string(k);
      return "problem '" + problem.name + "': at its " + where + ", " + v;
    }
  }
  return {};
}

ToolOrientationCheck checkToolOrientation(const scene::Scene& scene, const trajectory::RobotTrajectories& trajectories,
                                          double step_s, std::uint64_t robots) {
  if (static_cast<int>(trajectories.size()) != scene.robotCount()) {
    throw Error("tool orientation check: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(scene.robotCount()) + " robots of scene '" + scene.source() + "'");
  }
  if (!(step_s > 0.0) || !std::isfinite(step_s))
    throw Error("tool orientation check: step " + formatValue(step_s) + " s (must be > 0)");
  ToolOrientationCheck check;
  double end = 0.0;
  auto checked = [&](int r) { return robots == ~std::uint64_t{0} || (r < 64 && (robots >> r & 1u) != 0); };
  for (int r = 0; r < scene.robotCount(); ++r)
    if (checked(r)) end = std::max(end, trajectories[static_cast<size_t>(r)].endTime());
  for (int r = 0; r < scene.robotCount(); ++r) {
    if (!checked(r)) {
      check.robots.emplace_back();
      continue;
    }
    const scene::Robot& robot = scene.robots()[static_cast<size_t>(r)];
    const trajectory::JointTrajectory& traj = trajectories[static_cast<size_t>(r)];
    if (traj.dof() != robot.dof()) {
      throw Error("tool orientation check: robot '" + robot.name + "' trajectory has " + std::to_string(traj.dof()) +
                  " joints, expected " + std::to_string(robot.dof()));
    }
    ToolOrientationStats stats;
    kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(robot.chain);
    const double start_heading = toolOrientation(robot, traj.evaluate(traj.startTime()).positions, fk).heading;
    // The tool turns no faster than ω = Σ of the revolute joints' peak speeds (exact), and its
    // heading no faster than ω / cos(tilt) while the tilt is below 80° (beyond, every step).
    const Eigen::VectorXd peak = traj.peakVelocities();
    double omega = 0.0;
    for (int j = 0; j < robot.dof(); ++j) {
      if (!robot.chain.dofJoints()[static_cast<std::size_t>(j)].prismatic) omega += peak[j];
    }
    const bool constrained = std::isfinite(robot.tool_tilt_tolerance) || std::isfinite(robot.tool_yaw_tolerance);
    // The tool's rotation is a function of the revolute joints alone (a prismatic joint's frame
    // only adds a translation), bit for bit: while they hold the same values (a wrist at rest,
    // e.g. all along the sand pool's plans) the orientation of the sample before is reused.
    std::vector<int> revolute;
    for (int j = 0; j < robot.dof(); ++j)
      if (!robot.chain.dofJoints()[static_cast<std::size_t>(j)].prismatic) revolute.push_back(j);
    Eigen::VectorXd q(robot.dof()), q_before(robot.dof());
    bool have_before = false;
    ToolOrientation o;
    const double t_end = std::max(end, traj.endTime());
    for (double t = traj.startTime();;) {
      // The values JointTrajectory::evaluate gives (the same call per joint).
      double v_unused = 0.0, a_unused = 0.0;
      bool same = have_before;
      for (int j : revolute) {
        traj.joint(j).evaluate(t, q[j], v_unused, a_unused);
        same = same && std::memcmp(&q[j], &q_before[j], sizeof(double)) == 0;
      }
      if (!same) {
        for (int j = 0; j < robot.dof(); ++j)
          if (robot.chain.dofJoints()[static_cast<std::size_t>(j)].prismatic)
            traj.joint(j).evaluate(t, q[j], v_unused, a_unused);
        o = toolOrientation(robot, q, fk);
        q_before = q;
        have_before = true;
      }
      const double yaw = std::abs(headingChange(start_heading, o.heading));
      if (o.tilt > stats.worst_tilt) stats.worst_tilt = o.tilt, stats.worst_tilt_time = t;
      if (yaw > stats.worst_yaw) stats.worst_yaw = yaw, stats.worst_yaw_time = t;
      const std::string v = toolOrientationViolation(robot, o, start_heading);
      if (!v.empty() && (check.ok || t < check.first_violation_time_s)) {
        check.ok = false;
        check.first_violation_time_s = t;
        check.violation = v + " at t = " + formatValue(t) + " s";
      }
      if (t >= t_end) break;
      // Unconstrained robots (the report's figures) and fast wrists: every step_s; otherwise as
      // far as the margins to the tolerances last at the bound, at least step_s.
      double h = step_s;
      if (constrained && v.empty()) {
        const double slow_heading = o.tilt < kMaxBoundedTilt ? std::cos(o.tilt + std::min(omega * kMaxStep, 0.1)) : 0.0;
        double reach = kMaxStep;
        if (omega > 0.0) {
          reach = std::min(reach, (robot.tool_tilt_tolerance - o.tilt) / omega);
          if (slow_heading > 0.0)
            reach = std::min(reach, (robot.tool_yaw_tolerance - yaw) * slow_heading / omega);
          else
            reach = 0.0;
        }
        h = std::max(h, reach);
      }
      t = std::min(t + h, t_end);
    }
    check.robots.push_back(stats);
  }
  return check;
}

}  // namespace multiarm::planning::types
