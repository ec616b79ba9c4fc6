#include "multiarm/planning/smoothing/blended_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/blended_path.hpp"
#include "multiarm/trajectory/time_optimal.hpp"

namespace multiarm::planning::smoothing {

namespace tr = multiarm::trajectory;

namespace {

/// A blend scale below this is dropped (the corner becomes a stop): four halvings.
constexpr double kSmallestScale = 1.0 / 16.0;

Eigen::VectorXd compositeJerk(const scene::Scene& scene) {
  Eigen::VectorXd j(scene.totalDof());
  for (const auto& r : scene.robots()) {
    j.segment(r.offset, r.dof()) =
        r.jerk.size() == r.dof() ? r.jerk : Eigen::VectorXd(r.acceleration / tr::kDefaultJerkTime);
  }
  return j;
}

}  // namespace

void insetFromLimits(std::vector<Eigen::VectorXd>& waypoints, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper) {
  for (std::size_t k = 1; k + 1 < waypoints.size(); ++k) {
    Eigen::VectorXd& w = waypoints[k];
    for (Eigen::Index j = 0; j < w.size(); ++j) {
      if (upper[j] - lower[j] > 2.0 * kBlendLimitInset) {
        w[j] = std::clamp(w[j], lower[j] + kBlendLimitInset, upper[j] - kBlendLimitInset);
      }
    }
  }
}

namespace {

/// The composite BlendedPath through @p waypoints (interior ones inset from the limits).
/// @throws multiarm::Error as BlendedPath, or on a waypoint of the wrong size.
tr::BlendedPath compositePath(const scene::Scene& scene, const std::vector<Eigen::VectorXd>& waypoints,
                              double tolerance, const Eigen::VectorXd& scale) {
  const int K = static_cast<int>(waypoints.size());
  tr::BlendedPathRequest path_request;
  path_request.waypoints.resize(scene.totalDof(), K);
  for (int k = 0; k < K; ++k) {
    if (waypoints[static_cast<size_t>(k)].size() != scene.totalDof()) {
      throw Error("blended timing: waypoint " + std::to_string(k) + " has " +
                  std::to_string(waypoints[static_cast<size_t>(k)].size()) + " entries, the scene has " +
                  std::to_string(scene.totalDof()) + " joints");
    }
  }
  std::vector<Eigen::VectorXd> inset = waypoints;
  insetFromLimits(inset, scene.compositeLower(), scene.compositeUpper());
  for (int k = 0; k < K; ++k) path_request.waypoints.col(k) = inset[static_cast<size_t>(k)];
  path_request.tolerance = tolerance;
  path_request.blend_scale = scale;
  return tr::BlendedPath(path_request);
}

/// Joint speed below which a smooth timing is screened for stops [unit/s]: ten times the stop speed.
constexpr double kScreenSpeed = 10.0 * types::kStopSpeed;

/// A screen for interior stops that costs a few evaluations per piece instead of
/// countInteriorStops()' 1 ms samples (half of blendedTiming's cost before): true when every
/// robot provably keeps a share of the path's speed and moves at each output knot between its
/// first and last. Robot r's joint velocities are q'_r(s) ṡ, and on every piece of a BlendedPath
/// q'_r runs along a straight segment of tangent space (constant on a line, u₁ + h(λ)(u₂ − u₁) on
/// a blend), so |q'_r|∞ ≥ (distance of that segment from 0) / √dof: a robot that never waits or
/// reverses on the path between its first and last motion (the cases that stopped before: on
/// san_diego the transmitter waited at a waypoint and, seed 1, reversed) keeps a floor > 0.
/// Its speed at the knots (every ≥ 0.5 s away from the ends) must clear kScreenSpeed between its
/// first and last motion. False sends the candidate to countInteriorStops().
bool keepsMoving(const scene::Scene& scene, const tr::BlendedPath& path, const tr::RobotTrajectories& robots) {
  const std::vector<double>& b = path.pieceBoundaries();
  std::vector<Eigen::VectorXd> tangent;
  tangent.reserve(b.size());
  for (double s : b) tangent.push_back(path.evaluate(s).dq);
  constexpr double kTiny = 1e-12;
  for (const auto& robot : scene.robots()) {
    const int o = robot.offset, n = robot.dof();
    // Per piece: |q'_r| at both ends and its least value along the piece.
    std::vector<double> at_start, at_end, least;
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
      const Eigen::VectorXd a = tangent[i].segment(o, n), d = tangent[i + 1].segment(o, n) - a;
      const double lambda = d.squaredNorm() > 0.0 ? std::clamp(-a.dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      at_start.push_back(a.norm());
      at_end.push_back((a + d).norm());
      least.push_back((a + lambda * d).norm());
    }
    // Before its first moving piece and after its last the robot has not started or is done;
    // it may start at the first one's start and end at the last one's end. Anywhere else a
    // zero tangent is a wait or a reversal.
    std::size_t first = 0, last = least.size();
    while (first < last && std::max(at_start[first], at_end[first]) <= kTiny) ++first;
    while (last > first && std::max(at_start[last - 1], at_end[last - 1]) <= kTiny) --last;
    for (std::size_t i = first; i < last; ++i) {
      const bool starts = i == first && at_start[i] <= kTiny, ends = i + 1 == last && at_end[i] <= kTiny;
      if (least[i] <= kTiny && !starts && !ends) return false;
    }
    const tr::JointTrajectory& t = robots[static_cast<std::size_t>(&robot - scene.robots().data())];
    const std::vector<double>& knots = t.knots();
    std::vector<double> speed(knots.size());
    for (std::size_t k = 0; k < knots.size(); ++k) speed[k] = t.evaluate(knots[k]).velocities.cwiseAbs().maxCoeff();
    std::size_t moving = 0, stopped = knots.size();
    while (moving < knots.size() && speed[moving] < kScreenSpeed) ++moving;
    while (stopped > moving && speed[stopped - 1] < kScreenSpeed) --stopped;
    for (std::size_t k = moving; k < stopped; ++k)
      if (speed[k] < kScreenSpeed) return false;
  }
  return true;
}

}  // namespace

tr::RobotTrajectories blendedTiming(const scene::Scene& scene, const std::vector<Eigen::VectorXd>& waypoints,
                                    double tolerance, const Eigen::VectorXd& scale, int grid_intervals,
                                    const types::LimitScaling& scaling, double max_duration, double* acceleration_share,
                                    const types::Deadline& deadline) {
  const tr::BlendedPath path = compositePath(scene, waypoints, tolerance, scale);
  tr::TimeOptimalRequest limits;
  limits.max_velocity = scaling.velocity * scene.compositeVelocity();
  limits.max_acceleration = scaling.acceleration * scene.compositeAcceleration();
  limits.max_jerk = scaling.jerk * compositeJerk(scene);
  limits.grid_intervals = grid_intervals;
  if (acceleration_share) *acceleration_share = 1.0;
  if (max_duration < std::numeric_limits<double>::infinity()) {
    for (const SmoothTiming& family : kSmoothTimings) {
      if (deadline.passed()) return {};
      tr::TimeOptimalRequest smooth = limits;
      smooth.max_acceleration = family.acceleration_share * limits.max_acceleration;
      smooth.path_jerk_share = kSmoothPathJerkShare;
      smooth.min_filter_time = family.min_filter_time;
      smooth.knot_spacing = kSmoothKnotSpacing;
      smooth.grid_intervals = std::min(grid_intervals, kSmoothGridIntervals);
      // Stage 1 alone and the filter's width bound the duration from below (jerk limiting and
      // its caps only add): a member that cannot fit is not built.
      const double filter = std::max(
          smooth.min_filter_time,
          (smooth.max_acceleration.array() / ((1.0 - kSmoothPathJerkShare) * smooth.max_jerk.array())).maxCoeff());
      if (tr::timeOptimalPhaseProfile(path, smooth).duration + filter > max_duration) continue;
      smooth.give_up_beyond = max_duration;  // a round already longer ends that member's rounds
      tr::TimeOptimalResult timed = tr::timeOptimalTrajectory(path, smooth);
      if (timed.gave_up || timed.duration > max_duration) continue;
      // The rest of the budget slows the whole motion down uniformly: velocity / k,
      // acceleration / k², jerk / k³, squared jerk / k⁵ (the same path, so certification
      // sees the same geometry).
      const double k = max_duration / timed.duration;
      tr::RobotTrajectories robots = splitByRobot(scene, k > 1.0 ? timed.trajectory.timeScaled(k) : timed.trajectory);
      // A robot whose own path reverses passes zero velocity; at a low acceleration it stays
      // below the stop speed for >= 10 ms (the transmitter on san_diego seed 2 at 0.35: 67 ms),
      // a stop the time-optimal timing does not make. Only the corners left unblended may stop.
      if (!path.breakPoints().empty() || !keepsMoving(scene, path, robots)) {
        int stops = 0;
        for (const auto& r : robots) {
          if (deadline.passed()) return {};
          stops += types::countInteriorStops(r);
        }
        if (stops > static_cast<int>(path.breakPoints().size()) * scene.robotCount()) continue;
      }
      if (acceleration_share) *acceleration_share = family.acceleration_share;
      return robots;
    }
  }
  if (deadline.passed()) return {};
  return splitByRobot(scene, tr::timeOptimalTrajectory(path, limits).trajectory);
}

BlendedTimingResult blendAndCertify(const scene::Scene& scene, const BlendedTimingRequest& request,
                                    const TrajectoryCertifier& certify) {
  const int K = static_cast<int>(request.waypoints.size());
  if (K < 2) throw Error("blended timing: " + std::to_string(K) + " waypoints (need at least 2)");
  if (!request.stops.empty() && static_cast<int>(request.stops.size()) != K) {
    throw Error("blended timing: stops has " + std::to_string(request.stops.size()) + " entries for " +
                std::to_string(K) + " waypoints");
  }
  if (!(request.max_duration > 0.0)) {
    throw Error("blended timing: max_duration = " + formatValue(request.max_duration) + ": must be > 0");
  }
  BlendedTimingResult out;
  out.blend_scale = Eigen::VectorXd::Ones(K);
  for (int k = 0; k < K; ++k) {
    if (!request.stops.empty() && request.stops[static_cast<size_t>(k)]) out.blend_scale[k] = 0.0;
  }
  (void)compositePath(scene, request.waypoints, request.tolerance, out.blend_scale);  // bad input throws here
  // Each round's timing and certification cost about the motion's duration (samples, pieces):
  // on a long motion a round begun past the deadline would overrun it by seconds.
  const std::string timing_phase = "the blended path's timing";
  while (true) {
    if (request.deadline.passed()) {
      out.robots.clear();
      out.reason = types::timeLimitReason(request.deadline, timing_phase);
      return out;
    }
    try {
      out.robots = blendedTiming(scene, request.waypoints, request.tolerance, out.blend_scale, request.grid_intervals,
                                 request.scaling, request.max_duration, &out.acceleration_share, request.deadline);
    } catch (const Error& e) {
      // The timing cannot be built on this path (e.g. the phase plane closes at an interior
      // point): not a bad input of the plan — the caller falls back to resting at the corners.
      out.robots.clear();
      out.reason = std::string("timing: ") + e.what();
      return out;
    }
    if (out.robots.empty()) {  // the deadline passed while timing
      out.reason = types::timeLimitReason(request.deadline, timing_phase);
      return out;
    }
    out.verdict = certify(out.robots);
    if (out.verdict.ok) {
      out.ok = true;
      out.reason.clear();
      return out;
    }
    if (out.verdict.limit_violation) {
      out.reason = "certification: " + out.verdict.reason;
      return out;
    }
    // The corner nearest (in the composite space) to where it failed, among those still blended.
    Eigen::VectorXd q(scene.totalDof());
    for (const auto& r : scene.robots()) {
      q.segment(r.offset, r.dof()) = out.robots[static_cast<size_t>(&r - scene.robots().data())]
                                         .evaluate(out.verdict.first_violation_time)
                                         .positions;
    }
    int corner = -1;
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 1; k + 1 < K; ++k) {
      if (out.blend_scale[k] == 0.0) continue;
      const double d = (request.waypoints[static_cast<size_t>(k)] - q).norm();
      if (d < nearest) nearest = d, corner = k;
    }
    if (corner < 0) {
      out.reason = "certification fails with every corner unblended: " + out.verdict.reason;
      return out;
    }
    if (request.deadline.passed()) {
      out.reason = "time limit while shrinking blends: " + out.verdict.reason;
      return out;
    }
    out.blend_scale[corner] *= 0.5;
    if (out.blend_scale[corner] < kSmallestScale) out.blend_scale[corner] = 0.0;
    ++out.shrinks;
  }
}

}  // namespace multiarm::planning::smoothing
