#include "multiarm/planning/fixed_paths/profiled_paths.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/smoothing/blended_timing.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/blended_path.hpp"
#include "multiarm/trajectory/time_optimal.hpp"
#include "multiarm/trajectory/time_scaling.hpp"

namespace multiarm::planning::fixed_paths {
namespace {

namespace tr = multiarm::trajectory;

/// Initial durations before scaling: the slowest joint's bang-bang time times this margin.
constexpr double kDurationMargin = 1.5;
constexpr double kMinDuration = 1e-3;  ///< [s]

/// A segment's initial duration: max over joints of the time at the velocity limit and the
/// bang-bang time at the acceleration limit.
double limitDuration(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& vmax,
                     const Eigen::VectorXd& amax) {
  double d = kMinDuration;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double dq = std::abs(b[j] - a[j]);
    d = std::max({d, dq / vmax[j], 2.0 * std::sqrt(dq / amax[j])});
  }
  return kDurationMargin * d;
}

/// Peak velocity and acceleration of the quintic smoothstep 10u³ − 15u⁴ + 6u⁵ per unit
/// displacement and duration: v̂ = 15/8 Δ/T, â = 10/√3 Δ/T².
constexpr double kSmoothstepPeakVelocity = 15.0 / 8.0;
constexpr double kSmoothstepPeakAcceleration = 5.773502691896258;

/// Why @p t cannot be a fixed path of @p robot, or "" when it can: it leaves the robot's position
/// limits (exact extrema), or it starts or ends with a non-zero acceleration. Robots are at rest
/// before and after their motion (and time adjustment may hold one at its start), so C2
/// continuity across those rests needs zero end accelerations, which a clamped cubic spline
/// without free end points does not impose.
std::string unusableBecause(const tr::JointTrajectory& t, const scene::Robot& robot) {
  constexpr double kLimitTolerance = 1e-9;         // [m or rad]
  constexpr double kAccelerationTolerance = 1e-9;  // [m/s² or rad/s²]
  for (int j = 0; j < t.dof(); ++j) {
    const tr::ValueRange range = t.joint(j).range();
    const double below = robot.lower[j] - range.min, above = range.max - robot.upper[j];
    if (std::max(below, above) > kLimitTolerance) {
      const double value = below >= above ? range.min : range.max;
      const double at_time = below >= above ? range.min_time : range.max_time;
      return robot.jointNames()[static_cast<size_t>(j)] + " reaches " + formatValue(value) +
             " at t = " + formatValue(at_time) + " s, outside its limits [" + formatValue(robot.lower[j]) + ", " +
             formatValue(robot.upper[j]) + "]";
    }
  }
  const tr::JointState first = t.evaluate(t.startTime()), last = t.evaluate(t.endTime());
  for (int j = 0; j < t.dof(); ++j) {
    for (const tr::JointState* end : {&first, &last}) {
      const double a = end->accelerations[j];
      if (std::abs(a) > kAccelerationTolerance) {
        return robot.jointNames()[static_cast<size_t>(j)] + (end == &first ? " starts" : " ends") +
               " with an acceleration of " + formatValue(a) + " (it must start and end at rest)";
      }
    }
  }
  return "";
}

/// Rest at every knot: each knot-to-knot segment a quintic smoothstep, straight in joint space
/// (so within the limits, as the knots are), at least @p given long and as short as the
/// robot's velocity and acceleration limits allow.
tr::JointTrajectory restAtKnots(const std::vector<Eigen::VectorXd>& knots, const std::vector<double>& given,
                                const scene::Robot& robot) {
  const int K = static_cast<int>(knots.size());
  std::vector<double> times{0.0};
  for (int k = 0; k + 1 < K; ++k) {
    double T = kMinDuration;
    if (static_cast<size_t>(k) < given.size()) T = std::max(T, given[static_cast<size_t>(k)]);
    for (int j = 0; j < robot.dof(); ++j) {
      const double dq = std::abs(knots[static_cast<size_t>(k) + 1][j] - knots[static_cast<size_t>(k)][j]);
      T = std::max({T, kSmoothstepPeakVelocity * dq / robot.velocity[j],
                    std::sqrt(kSmoothstepPeakAcceleration * dq / robot.acceleration[j])});
    }
    times.push_back(times.back() + T);
  }
  std::vector<tr::PiecewisePolynomial> joints;
  for (int j = 0; j < robot.dof(); ++j) {
    std::vector<Eigen::VectorXd> coefficients;
    for (int k = 0; k + 1 < K; ++k) {
      const double T = times[static_cast<size_t>(k) + 1] - times[static_cast<size_t>(k)];
      const double a = knots[static_cast<size_t>(k)][j];
      const double d = knots[static_cast<size_t>(k) + 1][j] - a;
      Eigen::VectorXd c(6);
      c << a, 0.0, 0.0, 10.0 * d / (T * T * T), -15.0 * d / (T * T * T * T), 6.0 * d / (T * T * T * T * T);
      coefficients.push_back(std::move(c));
    }
    joints.emplace_back(times, std::move(coefficients));
  }
  return tr::JointTrajectory(std::move(joints));
}

/// Blend tolerance of the time-optimal fixed paths at their knots [joint units]: the antenna
/// leaves the lift-off / set-down knot by at most this much (the fixed path is then certified
/// against the static scene like every other).
constexpr double kKnotBlendTolerance = 0.02;

/// The time-optimal, jerk-limited motion through @p knots (blended inside kKnotBlendTolerance)
/// under the robot's velocity, acceleration and jerk limits; a robot whose knots are all equal
/// rests (restAtKnots).
tr::JointTrajectory timeOptimalThroughKnots(const std::vector<Eigen::VectorXd>& knots, const scene::Robot& robot) {
  bool moves = false;
  for (const auto& k : knots) moves |= (k - knots.front()).cwiseAbs().maxCoeff() > 1e-12;
  if (!moves) return restAtKnots(knots, {}, robot);
  std::vector<Eigen::VectorXd> inset = knots;
  smoothing::insetFromLimits(inset, robot.lower, robot.upper);
  tr::BlendedPathRequest path_request;
  path_request.waypoints.resize(robot.dof(), static_cast<Eigen::Index>(knots.size()));
  for (size_t k = 0; k < knots.size(); ++k) path_request.waypoints.col(static_cast<Eigen::Index>(k)) = inset[k];
  path_request.tolerance = kKnotBlendTolerance;
  tr::TimeOptimalRequest limits;
  limits.max_velocity = robot.velocity;
  limits.max_acceleration = robot.acceleration;
  if (robot.jerk.size() == robot.dof()) limits.max_jerk = robot.jerk;
  return tr::timeOptimalTrajectory(tr::BlendedPath(path_request), limits).trajectory;
}

}  // namespace

tr::JointTrajectory profiledTrajectory(const scene::Scene& scene, const scene::Problem& problem, int r,
                                       tr::ProfileType profile, std::string* fallback_reason) {
  if (static_cast<int>(problem.arms.size()) != scene.robotCount()) {
    throw Error("problem '" + problem.name + "' has " + std::to_string(problem.arms.size()) + " arms, the scene '" +
                scene.source() + "' has " + std::to_string(scene.robotCount()) + " robots");
  }
  if (r < 0 || r >= scene.robotCount()) {
    throw Error("problem '" + problem.name + "': robot index " + std::to_string(r) + " out of range");
  }
  const scene::Robot& robot = scene.robots()[static_cast<size_t>(r)];
  const scene::ArmTask& task = problem.arms[static_cast<size_t>(r)];
  const std::vector<Eigen::VectorXd> knots = task.knots();
  const int K = static_cast<int>(knots.size());
  for (const auto& k : knots) {
    if (k.size() != robot.dof()) {
      throw Error("problem '" + problem.name + "': robot '" + robot.name + "' knot has " + std::to_string(k.size()) +
                  " entries, expected " + std::to_string(robot.dof()));
    }
  }
  if (task.tip_path) {  // the motion is given as tool waypoints, followed when the scene was loaded
    if (fallback_reason) fallback_reason->clear();
    return task.tip_path->joints;
  }
  if (profile == tr::ProfileType::TimeOptimal) {  // the fastest motion: given durations are not kept
    if (fallback_reason) fallback_reason->clear();
    return timeOptimalThroughKnots(knots, robot);
  }
  tr::ProfileRequest req;
  req.type = (K == 4) ? profile : tr::ProfileType::CubicSpline;
  // Through interior knots the spline starts and ends at rest (two free points); with two knots
  // there is nothing to pass through and the rest-to-rest quintic below is the motion.
  req.spline_end_accelerations = req.type == tr::ProfileType::CubicSpline && K > 2;
  req.knots.resize(robot.dof(), K);
  for (int k = 0; k < K; ++k) req.knots.col(k) = knots[static_cast<size_t>(k)];
  std::vector<double> d;
  if (task.durations && K == 4) {
    d.assign(task.durations->begin(), task.durations->end());
  } else {
    for (int k = 0; k + 1 < K; ++k) {
      d.push_back(limitDuration(knots[static_cast<size_t>(k)], knots[static_cast<size_t>(k) + 1], robot.velocity,
                                robot.acceleration));
    }
  }
  if (req.type == tr::ProfileType::FiveCubic) {
    req.durations.resize(5);
    req.durations << d[0], d[1] / 3.0, d[1] / 3.0, d[1] / 3.0, d[2];
  } else {
    req.durations = Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
  }
  tr::TimeScalingRequest limits;
  limits.max_velocity = robot.velocity;
  limits.max_acceleration = robot.acceleration;
  limits.allow_speed_up = !task.durations.has_value();
  tr::JointTrajectory profiled = tr::scaleUniformly(tr::solveProfile(req), limits).trajectory;
  std::string why = unusableBecause(profiled, robot);
  if (!why.empty()) {
    why = "the " + tr::profileTypeName(req.type) + " profile through " + std::to_string(K) + " knots: " + why;
    profiled = restAtKnots(knots, d, robot);
  }
  if (fallback_reason) *fallback_reason = why;
  return profiled;
}

tr::RobotTrajectories profiledTrajectories(const scene::Scene& scene, const scene::Problem& problem,
                                           tr::ProfileType profile) {
  tr::RobotTrajectories out;
  for (int r = 0; r < scene.robotCount(); ++r) out.push_back(profiledTrajectory(scene, problem, r, profile));
  return out;
}

}  // namespace multiarm::planning::fixed_paths
