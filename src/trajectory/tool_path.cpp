#include "multiarm/trajectory/tool_path.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/inverse_kinematics.hpp"
#include "multiarm/trajectory/cartesian_path.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::trajectory {
namespace {

constexpr int kIkIterations = 100;
constexpr double kIkTolerance = 1e-9;          // [m and rad]
constexpr double kMaxTipDrift = 1e-3;          // [m]
constexpr double kMinRamp = 0.5;               // [s]
constexpr double kRampAccelerationPeak = 1.5;  // peak of d/du (3u² − 2u³) = 1.5 at u = 1/2
constexpr double kLimitTolerance = 1e-9;

std::string at(int waypoint) { return "waypoint " + std::to_string(waypoint); }

std::string poseText(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d p = pose.translation();
  return "(" + formatValue(p.x()) + ", " + formatValue(p.y()) + ", " + formatValue(p.z()) + ")";
}

/// Pose error as a twist (ω; v): the rotation vector of R_target R_currentᵀ and the position
/// difference, both in the base frame.
kinematics::SpatialVector poseError(const Eigen::Isometry3d& current, const Eigen::Isometry3d& target) {
  const Eigen::AngleAxisd r(target.linear() * current.linear().transpose());
  kinematics::SpatialVector e;
  e << r.angle() * r.axis(), target.translation() - current.translation();
  return e;
}

/// Joint position putting the tool at @p target: Newton steps q += J⁻¹ e (the resolved rate
/// with a unit step), kept inside the position limits. @throws naming @p waypoint when no such
/// position exists within the limits.
Eigen::VectorXd inverseKinematics(const kinematics::Chain& chain, const Eigen::Isometry3d& target, Eigen::VectorXd q,
                                  const kinematics::ResolvedRateRequest& rate, int waypoint,
                                  const Eigen::Isometry3d& report_frame) {
  const Eigen::VectorXd& lo = chain.lowerLimits();
  const Eigen::VectorXd& hi = chain.upperLimits();
  double error = 0.0;
  for (int it = 0; it < kIkIterations; ++it) {
    const kinematics::SpatialVector e = poseError(kinematics::forwardKinematics(chain, q).tip_pose, target);
    error = e.norm();
    if (error < kIkTolerance) return q;
    q += kinematics::resolvedRate(chain, q, e, rate).joint_velocity;
    q = q.cwiseMax(lo).cwiseMin(hi);
  }
  throw Error(at(waypoint) + " " + poseText(report_frame * target) +
              " is unreachable within the joint limits (closest pose " + formatValue(error) +
              " away in position and orientation)");
}

/// Smooth start/stop of the path's clock: s(t) over [0, T + r] for a path of duration T.
struct ClockRamp {
  double T = 0.0, r = 0.0;
  double end() const { return T + r; }
  /// s, ṡ, s̈ at real time t.
  Eigen::Vector3d operator()(double t) const {
    if (t <= 0.0) return Eigen::Vector3d::Zero();
    if (t >= end()) return Eigen::Vector3d(T, 0.0, 0.0);
    if (t < r) {
      const double u = t / r;
      return Eigen::Vector3d(r * (u * u * u - 0.5 * u * u * u * u), 3 * u * u - 2 * u * u * u, (6 * u - 6 * u * u) / r);
    }
    if (t > T) {
      const Eigen::Vector3d m = (*this)(end() - t);
      return Eigen::Vector3d(T - m[0], m[1], -m[2]);
    }
    return Eigen::Vector3d(t - 0.5 * r, 1.0, 0.0);
  }
};

/// Index of the line (0-based: from waypoint i to i+1) the path is on at path time s.
int lineAt(const CartesianPath& path, double s) {
  const std::vector<double>& k = path.knotTimes();
  int i = 0;
  while (i + 2 < static_cast<int>(k.size()) && s >= k[static_cast<size_t>(i) + 1]) ++i;
  return i;
}

}  // namespace

ToolPathResult followToolPath(const kinematics::Chain& chain, const ToolPathRequest& request) {
  const auto& w = request.waypoints;
  const int m = static_cast<int>(w.size()) - 1;
  if (m < 1) throw Error("tool path: needs at least 2 waypoints, got " + std::to_string(w.size()));
  if (!(request.speed > 0.0) || !std::isfinite(request.speed))
    throw Error("tool path: speed must be positive, got " + formatValue(request.speed));
  if (!(request.angular_speed > 0.0) || !std::isfinite(request.angular_speed))
    throw Error("tool path: angular_speed must be positive, got " + formatValue(request.angular_speed));
  if (!(request.dt > 0.0) || !std::isfinite(request.dt))
    throw Error("tool path: dt must be positive, got " + formatValue(request.dt));

  struct {
    Eigen::VectorXd start, goal;
    double ramp = 0.0, blend = 0.0, max_tip_error = 0.0;
    CartesianToJointResult samples;
  } out;  // the result's parts; the joint trajectory is made last
  // Lines: uniform motion, as long as the slower of translation and rotation needs.
  std::vector<double> lengths, durations;
  for (int i = 1; i <= m; ++i) {
    const double L = (w[static_cast<size_t>(i)].translation() - w[static_cast<size_t>(i) - 1].translation()).norm();
    const double angle =
        Eigen::AngleAxisd(w[static_cast<size_t>(i) - 1].linear().transpose() * w[static_cast<size_t>(i)].linear())
            .angle();
    const double T = std::max(L / request.speed, angle / request.angular_speed);
    if (!(T > 0.0))
      throw Error(at(i) + " " + poseText(request.report_frame * w[static_cast<size_t>(i)]) + " repeats " + at(i - 1));
    lengths.push_back(L);
    durations.push_back(T);
  }
  // Blend: a length, as a half-width in time τ = blend / speed (eqs. 3.65–3.72).
  const double shortest = *std::min_element(lengths.begin(), lengths.end());
  out.blend = m == 1 ? 0.0 : request.blend.value_or(kDefaultBlendFraction * shortest);
  if (m > 1) {
    if (!(out.blend > 0.0) || !std::isfinite(out.blend)) {
      throw Error("tool path: blend = " + formatValue(out.blend) +
                  " m: must be positive with interior waypoints (a corner without a blend needs an infinite "
                  "acceleration)");
    }
    for (int i = 1; i <= m; ++i) {
      const bool end_line = i == 1 || i == m;
      const double room =
          end_line ? durations[static_cast<size_t>(i) - 1] : 0.5 * durations[static_cast<size_t>(i) - 1];
      if (out.blend / request.speed > room + 1e-12) {
        throw Error("tool path: blend = " + formatValue(out.blend) + " m does not fit the line from " + at(i - 1) +
                    " to " + at(i) + " (" + formatValue(room * request.speed) + " m of room at " +
                    formatValue(request.speed) + " m/s)");
      }
    }
  }
  const CartesianPath path(w, durations, out.blend / request.speed);

  // The clock ramp: the tool leaves and reaches rest within the prismatic acceleration limits.
  double a_min = INFINITY;
  if (request.acceleration_limits) {
    if (request.acceleration_limits->size() != chain.dof()) {
      throw Error("tool path: acceleration_limits has " + std::to_string(request.acceleration_limits->size()) +
                  " entries, chain " + chain.source() + " has " + std::to_string(chain.dof()) + " joints");
    }
    for (int j = 0; j < chain.dof(); ++j)
      if (chain.dofJoints()[static_cast<size_t>(j)].prismatic)
        a_min = std::min(a_min, (*request.acceleration_limits)[j]);
  }
  // Default: at most the path's duration (a short path then ramps harder; the limit checks below
  // say so if that is too hard).
  out.ramp = request.ramp.value_or(std::min(
      path.duration(),
      std::max(kMinRamp, std::isfinite(a_min) ? 1.2 * kRampAccelerationPeak * request.speed / a_min : kMinRamp)));
  if (!(out.ramp > 0.0) || out.ramp > path.duration() + 1e-12) {
    throw Error("tool path: ramp = " + formatValue(out.ramp) + " s must be positive and at most the path's " +
                formatValue(path.duration()) + " s");
  }
  const ClockRamp clock{path.duration(), out.ramp};
  const auto tip_at = [&](double t) {
    const Eigen::Vector3d s = clock(t);
    CartesianState c = path.evaluate(s[0]);
    c.t = t;
    c.linear_acceleration = s[2] * c.linear_velocity + s[1] * s[1] * c.linear_acceleration;
    c.angular_acceleration = s[2] * c.angular_velocity + s[1] * s[1] * c.angular_acceleration;
    c.linear_velocity *= s[1];
    c.angular_velocity *= s[1];
    return c;
  };

  // Start: the inverse kinematics of F_0; then the resolved rate along the path.
  Eigen::VectorXd seed =
      request.seed.value_or(0.5 * (chain.lowerLimits().cwiseMax(-1e3) + chain.upperLimits().cwiseMin(1e3)));
  if (seed.size() != chain.dof()) {
    throw Error("tool path: seed has " + std::to_string(seed.size()) + " entries, expected " +
                std::to_string(chain.dof()));
  }
  for (int i = 0; i <= m; ++i) {  // every waypoint must be reachable on its own
    const Eigen::VectorXd q =
        inverseKinematics(chain, w[static_cast<size_t>(i)], seed, request.rate, i, request.report_frame);
    if (i == 0) out.start = q;
  }
  CartesianToJointRequest follow;
  follow.q0 = out.start;
  follow.dt = request.dt;
  follow.rate = request.rate;
  follow.start_tolerance = 1e-6;
  out.samples = cartesianToJoint(chain, tip_at, 0.0, clock.end(), follow);
  const kinematics::TipPathResult& J = out.samples.joints;
  const auto lineOfStep = [&](int k) {
    const int i = lineAt(path, clock(out.samples.times[static_cast<size_t>(k)])[0]);
    return "between " + at(i) + " " + poseText(request.report_frame * w[static_cast<size_t>(i)]) + " and " + at(i + 1) +
           " " + poseText(request.report_frame * w[static_cast<size_t>(i) + 1]) +
           ", at t = " + formatValue(out.samples.times[static_cast<size_t>(k)]) + " s";
  };
  if (!J.reachable || J.damped) {
    int k = J.first_unreachable_step;
    if (k < 0) {  // damped but reachable: the first step whose Jacobian was near singular
      for (k = 0; k + 1 < static_cast<int>(J.positions.size()); ++k) {
        if (kinematics::resolvedRate(chain, J.positions[static_cast<size_t>(k)],
                                     out.samples.tip[static_cast<size_t>(k)].twist(), request.rate)
                .damped)
          break;
      }
    }
    throw Error("the tool path passes a singular pose " + lineOfStep(std::max(0, k)) +
                " (the resolved rate θ̇ = J⁻¹ V cannot follow it)");
  }

  // The joint trajectory: the C2 cubic spline through positions integrated from the resolved-rate
  // velocities θ̇(k) of eq. 5.3 (θ̇(N) = 0: the clock is at rest there) by the trapezoid rule,
  // θ(k+1) = θ(k) + dt (θ̇(k) + θ̇(k+1)) / 2, the second-order form of eq. 5.4 (its Euler step
  // drifts ~1 mm from the tool path over a few metres at dt = 10 ms, this one ~10 µm); from rest
  // to rest with zero end accelerations (two free points, ProfileRequest::spline_end_accelerations),
  // since certification asks every fixed path for continuous accelerations.
  const int N = static_cast<int>(J.positions.size()) - 1;
  std::vector<Eigen::VectorXd> v(J.velocities.begin(), J.velocities.end());
  v.push_back(Eigen::VectorXd::Zero(chain.dof()));
  ProfileRequest spline;
  spline.type = ProfileType::CubicSpline;
  spline.spline_end_accelerations = true;
  spline.knots.resize(chain.dof(), N + 1);
  spline.durations.resize(N);
  spline.knots.col(0) = out.start;
  for (int k = 0; k < N; ++k) {
    const double h = out.samples.times[static_cast<size_t>(k) + 1] - out.samples.times[static_cast<size_t>(k)];
    spline.durations[k] = h;
    spline.knots.col(k + 1) =
        spline.knots.col(k) + 0.5 * h * (v[static_cast<size_t>(k)] + v[static_cast<size_t>(k) + 1]);
  }
  const JointTrajectory trajectory = solveProfile(spline);
  out.goal = spline.knots.col(N);

  // Limits, exactly (velocity extrema at the roots of the acceleration, acceleration extrema at
  // the segment ends: the segments are cubics), then drift from the tool path.
  const Eigen::VectorXd& lo = chain.lowerLimits();
  const Eigen::VectorXd& hi = chain.upperLimits();
  const auto stepAt = [&](double t) {
    const auto it = std::upper_bound(out.samples.times.begin(), out.samples.times.end(), t);
    return std::max(0, std::min(N, static_cast<int>(it - out.samples.times.begin()) - 1));
  };
  for (int j = 0; j < chain.dof(); ++j) {
    const std::string joint = chain.jointNames()[static_cast<size_t>(j)];
    const PiecewisePolynomial& p = trajectory.joint(j);
    for (int s = 0; s < p.segmentCount(); ++s) {
      const Eigen::VectorXd& c = p.coefficients(s);
      const double T = p.segmentDuration(s), t0 = p.segmentStart(s);
      for (int order = 0; order <= 2; ++order) {
        std::vector<double> xs = poly::realRootsIn(poly::derivative(c, order + 1), 0.0, T);
        xs.push_back(0.0);
        xs.push_back(T);
        for (double x : xs) {
          const double value = poly::evaluate(poly::derivative(c, order), x);
          const int k = stepAt(t0 + x);
          if (order == 0 && (value < lo[j] - kLimitTolerance || value > hi[j] + kLimitTolerance)) {
            throw Error("the tool path takes " + joint + " to " + formatValue(value) + ", outside its limits [" +
                        formatValue(lo[j]) + ", " + formatValue(hi[j]) + "], " + lineOfStep(k));
          }
          if (order == 1 && std::abs(value) > chain.velocityLimits()[j] * (1 + 1e-9)) {
            throw Error("the tool path needs " + formatValue(std::abs(value)) + " on " + joint +
                        ", above its velocity limit " + formatValue(chain.velocityLimits()[j]) + ", " + lineOfStep(k) +
                        " (lower the speed)");
          }
          if (order == 2 && request.acceleration_limits &&
              std::abs(value) > (*request.acceleration_limits)[j] * (1 + 1e-9)) {
            throw Error("the tool path needs " + formatValue(std::abs(value)) + " on " + joint +
                        ", above its acceleration limit " + formatValue((*request.acceleration_limits)[j]) + ", " +
                        lineOfStep(k) + " (lower the speed, or lengthen the blend or the ramp)");
          }
        }
      }
    }
  }
  kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(chain);
  for (int k = 0; k <= N; ++k) {
    kinematics::forwardKinematics(chain, trajectory.evaluate(out.samples.times[static_cast<size_t>(k)]).positions, fk);
    out.max_tip_error = std::max(out.max_tip_error,
                                 (fk.tip_pose.translation() - out.samples.tip[static_cast<size_t>(k)].position).norm());
  }
  if (out.max_tip_error > kMaxTipDrift) {
    throw Error("the joint motion drifts " + formatValue(out.max_tip_error) + " m from the tool path (more than " +
                formatValue(kMaxTipDrift) + " m; a smaller dt follows it closer)");
  }
  return ToolPathResult{out.start,  out.goal,         out.ramp, out.blend, std::move(out.samples),
                        trajectory, out.max_tip_error};
}

}  // namespace multiarm::trajectory
