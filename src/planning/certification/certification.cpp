#include "multiarm/planning/certification/certification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/planning/certification/swept_bounds.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::planning::certification {

namespace tr = multiarm::trajectory;

namespace {

std::string fmt(double v) { return formatValue(v); }

/// Longest polynomial (coefficient count) the allocation-free helpers below handle.
constexpr int kMaxCoefficients = 16;

}  // namespace

std::string continuityViolation(const tr::PiecewisePolynomial& p, double pos_tol, double rel_tol, double& at) {
  for (int s = 1; s < p.segmentCount(); ++s) {
    const Eigen::VectorXd& prev = p.coefficients(s - 1);
    const Eigen::VectorXd& next = p.coefficients(s);
    const double d = p.segmentDuration(s - 1);
    for (int order = 0; order <= 2; ++order) {
      const double left = tr::poly::derivativeAt(prev, order, d);
      const double right = tr::poly::derivativeAt(next, order, 0.0);
      const double tol =
          order == 0 ? pos_tol + 1e-12 * std::max(1.0, std::abs(left)) : rel_tol * std::max(1.0, std::abs(left)) + 1e-9;
      if (std::abs(left - right) > tol) {
        at = p.segmentStart(s);
        static const char* names[] = {"position", "velocity", "acceleration"};
        return std::string(names[order]) + " jumps by " + fmt(right - left) + " at t = " + fmt(at) + " s";
      }
    }
  }
  return {};
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Samples per segment of the range bounds (polynomials of more than kMaxCoefficients
/// coefficients take the exact path).
constexpr int kRangeSamples = 16;

/// max |c(x)| over [0, T] is at most the largest |Bernstein coefficient| of c on [0, T] (the
/// curve lies in the convex hull of its Bernstein control points).
double bernsteinBound(const double* c, int n, double T) {
  if (n == 0) return 0.0;
  const int degree = n - 1;
  double a[kMaxCoefficients];
  double power = 1.0;
  for (int k = 0; k < n; ++k, power *= T) a[k] = c[k] * power;
  auto binomial = [](int top, int k) {
    double b = 1.0;
    for (int i = 1; i <= k; ++i) b = b * static_cast<double>(top - k + i) / static_cast<double>(i);
    return b;
  };
  double best = 0.0;
  for (int i = 0; i <= degree; ++i) {
    double b = 0.0;
    for (int k = 0; k <= i; ++k) b += binomial(i, k) / binomial(degree, k) * a[k];
    best = std::max(best, std::abs(b));
  }
  return best;
}

/// Proven enclosure [lo, hi] of the order-th derivative d of segment polynomial c on [0, T],
/// without root finding: d at kRangeSamples + 1 equally spaced points, widened by ½ M h²,
/// h = T / (2 kRangeSamples), M the Bernstein bound of |d''|. An extremum of d inside the
/// segment has d' = 0 there, so the nearest sample (at most h away) differs from it by at most
/// ½ M h² (Taylor); an extremum at an end is a sample. {NaN, NaN} for a polynomial too long.
std::pair<double, double> sampledRange(const Eigen::VectorXd& c, double T, int order) {
  const int n = static_cast<int>(c.size());
  if (n > kMaxCoefficients) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double d[kMaxCoefficients], dd[kMaxCoefficients];
  const int m = tr::poly::derivativeInto(c.data(), n, order, d);
  if (m == 0) return {0.0, 0.0};
  const double first = d[0], last = tr::poly::evaluate(d, m, T);
  if (m <= 2) return {std::min(first, last), std::max(first, last)};  // linear: extrema at the ends
  double lo = std::min(first, last), hi = std::max(first, last);
  for (int i = 1; i < kRangeSamples; ++i) {
    const double v = tr::poly::evaluate(d, m, T * i / kRangeSamples);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const int m2 = tr::poly::derivativeInto(d, m, 2, dd);
  const double h = T / (2.0 * kRangeSamples);
  const double slack = 0.5 * bernsteinBound(dd, m2, T) * h * h;
  return {lo - slack, hi + slack};
}

/// Per-segment upper bounds on one robot's joint speeds and accelerations (sampledRange, or
/// the exact peaks where those are near a limit), and an upper bound on the largest |q_j| each
/// joint takes (the prismatic extents of the motion bound's lever arms).
struct RobotPeaks {
  std::vector<Eigen::VectorXd> velocity;      ///< per segment, per joint [m/s or rad/s]
  std::vector<Eigen::VectorXd> acceleration;  ///< per segment, per joint [m/s² or rad/s²]
  Eigen::VectorXd extent;                     ///< per joint [m or rad]
};

/// Bounds of one robot on one interval of the merged knot grid: the speed of any point of its
/// links [m/s] and its rate of change [m/s²], and the same for the distance of two of its own links.
struct IntervalBound {
  double speed = 0.0, acceleration = 0.0, self_speed = 0.0, self_acceleration = 0.0;
};

/// Every robot's knots (and 0, t_end) merged, and per interval and robot (row-major) its bounds:
/// the motion bound of the segment's joint speed / acceleration bounds; 0 where it rests.
struct SpeedBounds {
  std::vector<double> grid;
  std::vector<IntervalBound> interval;
};

/// Robot r is certified (CertificationSettings::robots).
bool inMask(std::uint64_t robots, int r) { return robots == ~std::uint64_t{0} || (r < 64 && (robots >> r & 1u)); }

SpeedBounds speedBounds(const scene::Scene& sc, const tr::RobotTrajectories& trajectories,
                        const std::vector<RobotPeaks>& peaks, double t_end, std::uint64_t robots) {
  SpeedBounds out;
  out.grid = {0.0, t_end};
  for (int r = 0; r < sc.robotCount(); ++r) {
    if (!inMask(robots, r)) continue;
    const tr::JointTrajectory& traj = trajectories[static_cast<std::size_t>(r)];
    out.grid.insert(out.grid.end(), traj.knots().begin(), traj.knots().end());
  }
  std::sort(out.grid.begin(), out.grid.end());
  out.grid.erase(std::unique(out.grid.begin(), out.grid.end()), out.grid.end());
  const int n = sc.robotCount();
  if (out.grid.size() < 2) return out;
  out.interval.resize((out.grid.size() - 1) * static_cast<std::size_t>(n));
  for (std::size_t m = 0; m + 1 < out.grid.size(); ++m) {
    const double mid = 0.5 * (out.grid[m] + out.grid[m + 1]);
    for (int r = 0; r < n; ++r) {
      if (!inMask(robots, r)) continue;
      const tr::JointTrajectory& traj = trajectories[static_cast<std::size_t>(r)];
      if (mid <= traj.startTime() || mid >= traj.endTime()) continue;  // at rest (clamped)
      // The grid holds this robot's knots, so the interval lies inside one of its segments.
      const std::size_t seg = static_cast<std::size_t>(traj.joint(0).segmentIndex(mid));
      const scene::Robot& robot = sc.robots()[static_cast<std::size_t>(r)];
      const RobotPeaks& rp = peaks[static_cast<std::size_t>(r)];
      IntervalBound& ib = out.interval[m * static_cast<std::size_t>(n) + static_cast<std::size_t>(r)];
      ib.speed = robotDisplacementBound(robot, rp.velocity[seg], rp.extent);
      ib.acceleration = robotDisplacementBound(robot, rp.acceleration[seg], rp.extent);
      ib.self_speed = robotSelfDisplacementBound(sc, r, rp.velocity[seg], rp.extent);
      ib.self_acceleration = robotSelfDisplacementBound(sc, r, rp.acceleration[seg], rp.extent);
    }
  }
  return out;
}

/// Largest h >= 0 with min(c h, a h + b h² / 2) <= m for m > 0, a, b, c >= 0: a distance
/// with margin m whose rate of change is at most c, and at most a + b τ after τ, keeps a
/// positive margin for h (either bound alone proves it, so the larger root).
double allowedStep(double m, double a, double b, double c) {
  const double linear = c > 0.0 ? m / c : kInfinity;
  double quadratic = kInfinity;
  if (!std::isfinite(a)) {
    quadratic = 0.0;
  } else if (a > 0.0 || b > 0.0) {
    quadratic = 2.0 * m / (a + std::sqrt(a * a + 2.0 * b * m));  // root of b h²/2 + a h - m
  }
  return std::max(linear, quadratic);
}

// Distance stepping (see the header) of the robots @p group (scene indices) with the kinds of
// pairs @p request asks for; the robots outside the group are not posed. The group's verdict
// (collision_free, the first violation, timed_out), counts and minimum clearance go to @p out.
void certifyGroup(collision::CollisionWorld& world, const tr::RobotTrajectories& trajectories,
                  const std::vector<RobotPeaks>& peaks, const SpeedBounds& bounds,
                  const types::CertificationSettings& settings, double t_end, bool velocity_continuous,
                  const std::vector<int>& group, collision::DistanceRequest request, CertificationResult& out) {
  auto violate = [&](double t, const std::string& what) {
    out.first_violation_time_s = t;
    out.violation = what;
  };
  out.collision_free = true;
  const scene::Scene& sc = world.scene();
  const int n_robots = sc.robotCount();
  request.robots = 0;
  for (int r : group) request.robots |= std::uint64_t{1} << r;
  const double safety = sc.safetyDistance();
  const double h_max = settings.max_time_step_s;
  Eigen::VectorXd q(sc.totalDof());
  tr::JointState state;
  // Per robot at the current time: point speed A_r and same-robot pair speed As_r from the
  // joint speeds |q̇(t)|, and the window maxima C (speed), B (acceleration) of the intervals.
  std::vector<double> A(static_cast<std::size_t>(n_robots)), As(A), C(A), B(A), Cs(A), Bs(A);
  Eigen::VectorXd abs_velocity;
  std::size_t interval = 0;  // grid interval holding t
  const std::size_t intervals = bounds.grid.size() >= 2 ? bounds.grid.size() - 1 : 0;
  // Window maxima over the grid intervals from `interval` up to and including `last`.
  auto windowUpTo = [&](std::size_t last) {
    std::fill(C.begin(), C.end(), 0.0);
    std::fill(B.begin(), B.end(), 0.0);
    std::fill(Cs.begin(), Cs.end(), 0.0);
    std::fill(Bs.begin(), Bs.end(), 0.0);
    for (std::size_t m = interval; m <= last && m < intervals; ++m) {
      for (int r : group) {
        const IntervalBound& ib = bounds.interval[m * static_cast<std::size_t>(n_robots) + static_cast<std::size_t>(r)];
        C[r] = std::max(C[r], ib.speed);
        B[r] = std::max(B[r], ib.acceleration);
        Cs[r] = std::max(Cs[r], ib.self_speed);
        Bs[r] = std::max(Bs[r], ib.self_acceleration);
      }
    }
  };
  // Largest step the margins allow under the current window maxima (min over kinds).
  auto allowed = [&](double m_rr, double m_self, double m_obs) {
    double h = kInfinity;
    for (std::size_t ia = 0; ia < group.size(); ++ia) {
      const int a = group[ia];
      if (std::isfinite(m_obs)) h = std::min(h, allowedStep(m_obs, A[a], B[a], C[a]));
      if (std::isfinite(m_self)) h = std::min(h, allowedStep(m_self, As[a], Bs[a], Cs[a]));
      if (!std::isfinite(m_rr)) continue;
      for (std::size_t ib = ia + 1; ib < group.size(); ++ib) {
        const int b = group[ib];
        h = std::min(h, allowedStep(m_rr, A[a] + A[b], B[a] + B[b], C[a] + C[b]));
      }
    }
    return h;
  };
  // The margin each kind needs for the largest step under the current window maxima.
  auto needed = [&](double h) {
    double rr = 0.0, self = 0.0, obs = 0.0;
    for (std::size_t ia = 0; ia < group.size(); ++ia) {
      const int a = group[ia];
      if (request.obstacles) obs = std::max(obs, std::min(C[a] * h, A[a] * h + 0.5 * B[a] * h * h));
      if (request.self) self = std::max(self, std::min(Cs[a] * h, As[a] * h + 0.5 * Bs[a] * h * h));
      if (!request.robot_robot) continue;
      for (std::size_t ib = ia + 1; ib < group.size(); ++ib) {
        const int b = group[ib];
        rr = std::max(rr, std::min((C[a] + C[b]) * h, (A[a] + A[b]) * h + 0.5 * (B[a] + B[b]) * h * h));
      }
    }
    return std::max({request.robot_robot ? safety + rr : 0.0, self, obs});
  };
  double t = 0.0;
  // The deadline is asked every kDeadlineSteps steps (a step is one distance query).
  constexpr int kDeadlineSteps = 8;
  while (true) {
    if (out.time_steps % kDeadlineSteps == 0 && settings.deadline.passed()) {
      out.collision_free = false;
      out.timed_out = out.violation.empty();  // else a limit already failed: that is the verdict
      violate(t, types::timeLimitReason(settings.deadline, "certification") + " (certified up to t = " + fmt(t) +
                     " s of " + fmt(t_end) + " s)");
      break;
    }
    while (interval + 1 < intervals && bounds.grid[interval + 1] <= t) ++interval;
    for (int r : group) {
      const scene::Robot& robot = sc.robots()[r];
      trajectories[r].evaluate(t, state);
      q.segment(robot.offset, robot.dof()) = state.positions;
      const RobotPeaks& rp = peaks[static_cast<std::size_t>(r)];
      if (velocity_continuous) {
        // |q̇_j(τ)| <= |q̇_j(t)| + (τ - t) max |q̈_j|: the velocity is continuous. Where the
        // interval's speed bound is 0 so is the motion bound of |q̇(t)| (it is monotone).
        const IntervalBound* ib =
            intervals ? &bounds.interval[interval * static_cast<std::size_t>(n_robots) + static_cast<std::size_t>(r)]
                      : nullptr;
        abs_velocity = state.velocities.cwiseAbs();
        A[r] = ib && ib->speed == 0.0 ? 0.0 : robotDisplacementBound(robot, abs_velocity, rp.extent);
        As[r] = ib && ib->self_speed == 0.0 ? 0.0 : robotSelfDisplacementBound(sc, r, abs_velocity, rp.extent);
      } else {
        A[r] = As[r] = kInfinity;  // only the peak-speed bound holds across a jump
      }
    }
    // Distances that allow the largest step anyway need not be exact.
    std::size_t last = interval;
    while (last + 1 < intervals && bounds.grid[last + 1] < t + h_max) ++last;
    windowUpTo(last);
    request.cap = needed(h_max) + 1e-9;
    const collision::DistanceResult d = world.distance(q, request);
    ++out.distance_queries;
    ++out.time_steps;
    const double m_rr = d.robot_robot.distance - safety;
    const double m_self = d.self.distance;
    const double m_obs = d.obstacle.distance;
    const double clearance = std::min({m_rr, m_self, m_obs});
    if (clearance < out.min_clearance_m) {
      out.min_clearance_m = clearance;
      out.min_clearance_time_s = t;
    }
    if (clearance <= 0.0) {
      out.collision_free = false;
      std::ostringstream why;
      if (m_rr <= 0.0)
        why << "robots " << world.bodyName(d.robot_robot.a) << " and " << world.bodyName(d.robot_robot.b)
            << " at distance " << fmt(d.robot_robot.distance) << " m (safety " << fmt(safety) << " m)";
      else if (m_obs <= 0.0)
        why << world.bodyName(d.obstacle.a) << " touches " << world.bodyName(d.obstacle.b);
      else
        why << "self collision " << world.bodyName(d.self.a) << " / " << world.bodyName(d.self.b);
      violate(t, why.str() + " at t = " + fmt(t) + " s");
      break;
    }
    if (t >= t_end) break;
    // Grow the window interval by interval until the step it allows ends inside it: the
    // maxima then bound the speeds on the whole step (see the header).
    double step = 0.0;
    for (last = interval;; ++last) {
      windowUpTo(last);
      step = std::min(allowed(m_rr, m_self, m_obs), h_max);
      const double reach = last + 1 < intervals ? bounds.grid[last + 1] - t : kInfinity;
      if (step <= reach) break;
    }
    if (step < settings.min_time_step_s) {
      out.collision_free = false;
      violate(t, "clearance " + fmt(clearance) + " m at t = " + fmt(t) +
                     " s is too small to certify with min_time_step_s = " + fmt(settings.min_time_step_s));
      break;
    }
    t = std::min(t + step, t_end);
  }
}

}  // namespace

CertificationResult certifyTrajectories(collision::CollisionWorld& world, const tr::RobotTrajectories& trajectories,
                                        const types::CertificationSettings& settings) {
  const scene::Scene& sc = world.scene();
  if (static_cast<int>(trajectories.size()) != sc.robotCount())
    throw Error("certifyTrajectories: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(sc.robotCount()) + " robots of scene " + sc.source());
  const std::uint64_t mask = settings.robots;
  for (int r = 0; r < sc.robotCount(); ++r)
    if (inMask(mask, r) && trajectories[r].dof() != sc.robots()[r].dof())
      throw Error("certifyTrajectories: trajectory " + std::to_string(r) + " has " +
                  std::to_string(trajectories[r].dof()) + " joints, robot " + sc.robots()[r].name + " has " +
                  std::to_string(sc.robots()[r].dof()));
  if (!(settings.min_time_step_s > 0.0) || !(settings.max_time_step_s >= settings.min_time_step_s))
    throw Error("CertificationSettings: need 0 < min_time_step_s <= max_time_step_s, got " +
                fmt(settings.min_time_step_s) + ", " + fmt(settings.max_time_step_s));

  CertificationResult out;
  out.within_limits = true;
  out.continuous = true;
  auto violate = [&](double t, const std::string& what) {
    if (std::isnan(out.first_violation_time_s) || t < out.first_violation_time_s) {
      out.first_violation_time_s = t;
      out.violation = what;
    }
  };

  // ---- limits and continuity (exact, per segment). The per-segment peaks are kept: the
  // collision check below bounds the robots' speeds with them.
  const double tol = settings.limit_tolerance;
  const int n_robots = sc.robotCount();
  double t_end = 0.0;
  std::vector<RobotPeaks> peaks(static_cast<std::size_t>(n_robots));
  for (int r = 0; r < n_robots; ++r) {
    if (!inMask(mask, r)) continue;
    const scene::Robot& robot = sc.robots()[r];
    const tr::JointTrajectory& traj = trajectories[r];
    t_end = std::max(t_end, traj.endTime());
    RobotPeaks& rp = peaks[static_cast<std::size_t>(r)];
    const int segments = traj.segmentCount();
    rp.velocity.assign(static_cast<std::size_t>(segments), Eigen::VectorXd(robot.dof()));
    rp.acceleration.assign(static_cast<std::size_t>(segments), Eigen::VectorXd(robot.dof()));
    rp.extent.resize(robot.dof());
    const bool has_acceleration = robot.acceleration.size() == robot.dof();
    for (int j = 0; j < robot.dof(); ++j) {
      const std::string joint = robot.name + "/" + robot.jointNames()[j];
      const tr::PiecewisePolynomial& p = traj.joint(j);
      const double v_limit = robot.velocity[j] * (1.0 + tol);
      const double a_limit = has_acceleration ? robot.acceleration[j] * (1.0 + tol) : kInfinity;
      const double lower = robot.lower[j] - settings.position_tolerance;
      const double upper = robot.upper[j] + settings.position_tolerance;
      // Per segment: the proven sampled enclosures (sampledRange) decide where they are within
      // the limit; the exact peaks (polynomial roots) are computed only where they are not.
      double v_peak = 0.0, a_peak = 0.0;  // exact peaks found above the limits
      bool leaves = false;
      rp.extent[j] = 0.0;
      for (int sg = 0; sg < segments; ++sg) {
        const Eigen::VectorXd& c = p.coefficients(sg);
        const double T = p.segmentDuration(sg);
        const auto [vlo, vhi] = sampledRange(c, T, 1);
        double v = std::max(std::abs(vlo), std::abs(vhi));
        if (!(v <= v_limit)) {
          v = p.maxAbsDerivative(1, sg);
          if (v > v_limit) v_peak = std::max(v_peak, v);
        }
        const auto [alo, ahi] = sampledRange(c, T, 2);
        double a = std::max(std::abs(alo), std::abs(ahi));
        if (!(a <= a_limit)) {
          a = p.maxAbsDerivative(2, sg);
          if (a > a_limit) a_peak = std::max(a_peak, a);
        }
        std::pair<double, double> range = sampledRange(c, T, 0);
        if (!(range.first >= lower && range.second <= upper)) {
          const tr::ValueRange exact = p.range(sg);
          range = {exact.min, exact.max};
          leaves |= range.first < lower || range.second > upper;
        }
        rp.velocity[static_cast<std::size_t>(sg)][j] = v;
        rp.acceleration[static_cast<std::size_t>(sg)][j] = a;
        rp.extent[j] = std::max({rp.extent[j], std::abs(range.first), std::abs(range.second)});
      }
      if (v_peak > 0.0) {
        out.within_limits = false;
        violate(0.0, joint + " velocity " + fmt(v_peak) + " exceeds " + fmt(robot.velocity[j]));
      }
      if (a_peak > 0.0) {
        out.within_limits = false;
        violate(0.0, joint + " acceleration " + fmt(a_peak) + " exceeds " + fmt(robot.acceleration[j]));
      }
      if (settings.check_jerk && robot.jerk.size() == robot.dof()) {
        const double jerk = p.maxAbsDerivative(3);
        if (jerk > robot.jerk[j] * (1.0 + tol)) {
          out.within_limits = false;
          violate(0.0, joint + " jerk " + fmt(jerk) + " exceeds " + fmt(robot.jerk[j]));
        }
      }
      if (leaves) {
        const tr::ValueRange range = p.range();
        out.within_limits = false;
        violate(0.0, joint + " position range [" + fmt(range.min) + ", " + fmt(range.max) + "] leaves [" +
                         fmt(robot.lower[j]) + ", " + fmt(robot.upper[j]) + "]");
      }
      double at = 0.0;
      const std::string jump = continuityViolation(traj.joint(j), settings.position_tolerance, tol, at);
      if (!jump.empty()) {
        out.continuous = false;
        violate(at, joint + " " + jump);
      }
    }
  }

  // ---- tool orientation (sampled), for robots with a tolerance.
  out.orientation_held = true;
  bool constrained = false;
  for (int r = 0; r < n_robots; ++r) {
    const scene::Robot& robot = sc.robots()[r];
    constrained |=
        inMask(mask, r) && (std::isfinite(robot.tool_tilt_tolerance) || std::isfinite(robot.tool_yaw_tolerance));
  }
  if (constrained) {
    const types::ToolOrientationCheck orientation =
        types::checkToolOrientation(sc, trajectories, settings.orientation_step_s, mask);
    if (!orientation.ok) {
      out.orientation_held = false;
      violate(orientation.first_violation_time_s, orientation.violation);
    }
  }

  // ---- collision: distance stepping (see header), per group of robots.
  const SpeedBounds bounds = speedBounds(sc, trajectories, peaks, t_end, mask);
  // The acceleration bound needs velocities without jumps: inside each trajectory (checked
  // above) and where a robot starts later than t = 0 from rest (it rests before its start).
  bool velocity_continuous = out.continuous;
  {
    tr::JointState state;
    for (int r = 0; r < n_robots && velocity_continuous; ++r) {
      if (!inMask(mask, r)) continue;
      const tr::JointTrajectory& traj = trajectories[r];
      if (traj.startTime() > 0.0) {
        traj.evaluate(traj.startTime(), state);
        velocity_continuous = state.velocities.cwiseAbs().maxCoeff() == 0.0;
      }
    }
  }
  // Groups: with one or two robots, all of them at once; with three or more, each robot alone
  // against itself and the obstacles, then only the pairs whose swept boxes (swept_bounds.hpp)
  // come within the safety distance — a pair farther apart can never violate it — each group
  // stepping at its own clearance instead of everyone's minimum: work linear in the robots of a
  // row, not cubic. The groups run on settings.threads threads (world copies); every group runs
  // and their verdicts merge in group order, so the result is the same for any thread count.
  struct Group {
    std::vector<int> robots;
    collision::DistanceRequest request;
  };
  std::vector<Group> groups;
  std::vector<int> certified;  // the robots of the mask
  for (int r = 0; r < n_robots; ++r)
    if (inMask(mask, r)) certified.push_back(r);
  if (certified.size() <= 2) {
    groups.push_back(Group{certified, {}});
  } else {
    for (int r : certified) {
      Group single{{r}, {}};
      single.request.robot_robot = false;
      groups.push_back(single);
    }
    const std::vector<Eigen::AlignedBox3d> boxes = sweptBoxes(world, trajectories, kSweptSamples, mask);
    for (const auto& [a, b] : interactingPairs(boxes, sc.safetyDistance())) {
      Group pair{{a, b}, {}};
      pair.request.self = false;
      pair.request.obstacles = false;
      groups.push_back(pair);
    }
  }
  const int workers = std::clamp(settings.threads, 1, static_cast<int>(groups.size()));
  std::vector<std::unique_ptr<collision::CollisionWorld>> copies;
  for (int w = 1; w < workers; ++w) copies.push_back(std::make_unique<collision::CollisionWorld>(world));
  std::vector<CertificationResult> verdicts(groups.size());
  parallelFor(static_cast<int>(groups.size()), workers, [&](int g, int worker) {
    collision::CollisionWorld& w = worker == 0 ? world : *copies[static_cast<std::size_t>(worker - 1)];
    certifyGroup(w, trajectories, peaks, bounds, settings, t_end, velocity_continuous,
                 groups[static_cast<std::size_t>(g)].robots, groups[static_cast<std::size_t>(g)].request,
                 verdicts[static_cast<std::size_t>(g)]);
  });
  out.collision_free = true;
  bool timed_out = false, collided = false;
  for (const CertificationResult& v : verdicts) {
    out.distance_queries += v.distance_queries;
    out.time_steps += v.time_steps;
    if (v.min_clearance_m < out.min_clearance_m) {
      out.min_clearance_m = v.min_clearance_m;
      out.min_clearance_time_s = v.min_clearance_time_s;
    }
    if (v.collision_free) continue;
    out.collision_free = false;
    timed_out = timed_out || v.timed_out;
    collided = collided || !v.timed_out;
    violate(v.first_violation_time_s, v.violation);
  }
  // Timed out only when nothing else failed: a limit or a collision is the verdict then.
  out.timed_out = timed_out && !collided && out.within_limits && out.continuous && out.orientation_held;
  out.certified = out.collision_free && out.within_limits && out.continuous && out.orientation_held;
  if (out.certified) out.first_violation_time_s = std::numeric_limits<double>::quiet_NaN();
  return out;
}

CertificationResult certifyRobotTrajectory(collision::CollisionWorld& world, int robot,
                                           const tr::JointTrajectory& trajectory,
                                           types::CertificationSettings settings) {
  const scene::Scene& sc = world.scene();
  if (robot < 0 || robot >= sc.robotCount() || robot >= 64)
    throw Error("certifyRobotTrajectory: robot " + std::to_string(robot) + " is not a robot of scene " + sc.source() +
                " (" + std::to_string(sc.robotCount()) + " robots)");
  settings.robots = std::uint64_t{1} << robot;
  // The other robots' entries are placeholders (outside the mask, never read).
  const tr::RobotTrajectories trajectories(static_cast<std::size_t>(sc.robotCount()), trajectory);
  return certifyTrajectories(world, trajectories, settings);
}

}  // namespace multiarm::planning::certification
