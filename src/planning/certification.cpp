#include "multiarm/planning/certification.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/motion_bound.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::planning {

namespace tr = multiarm::trajectory;

namespace {

std::string fmt(double v) { return formatValue(v); }

// First discontinuity (value, velocity or acceleration) at an interior knot, or "".
std::string continuityViolation(const tr::PiecewisePolynomial& p, double pos_tol, double rel_tol, double& at) {
  for (int s = 1; s < p.segmentCount(); ++s) {
    const Eigen::VectorXd& prev = p.coefficients(s - 1);
    const Eigen::VectorXd& next = p.coefficients(s);
    const double d = p.segmentDuration(s - 1);
    for (int order = 0; order <= 2; ++order) {
      const Eigen::VectorXd dp = tr::poly::derivative(prev, order);
      const Eigen::VectorXd dn = tr::poly::derivative(next, order);
      const double left = dp.size() ? tr::poly::evaluate(dp, d) : 0.0;
      const double right = dn.size() ? tr::poly::evaluate(dn, 0.0) : 0.0;
      const double tol = order == 0 ? pos_tol + 1e-12 * std::max(1.0, std::abs(left))
                                    : rel_tol * std::max(1.0, std::abs(left)) + 1e-9;
      if (std::abs(left - right) > tol) {
        at = p.segmentStart(s);
        static const char* names[] = {"position", "velocity", "acceleration"};
        return std::string(names[order]) + " jumps by " + fmt(right - left) + " at t = " + fmt(at) + " s";
      }
    }
  }
  return {};
}

}  // namespace

// Min and max of a piecewise polynomial over its whole domain (segment ends and the real
// roots of the velocity inside each segment).
std::pair<double, double> positionRange(const tr::PiecewisePolynomial& p) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int s = 0; s < p.segmentCount(); ++s) {
    const Eigen::VectorXd& c = p.coefficients(s);
    const double d = p.segmentDuration(s);
    auto consider = [&](double x) {
      const double v = tr::poly::evaluate(c, x);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    };
    consider(0.0);
    consider(d);
    const Eigen::VectorXd dc = tr::poly::derivative(c, 1);
    if (dc.size() > 0)
      for (double x : tr::poly::realRootsIn(dc, 0.0, d)) consider(x);
  }
  return {lo, hi};
}

CertificationResult certifyTrajectories(collision::CollisionWorld& world,
                                        const std::vector<tr::JointTrajectory>& trajectories,
                                        const CertificationSettings& settings) {
  const scene::Scene& sc = world.scene();
  if (static_cast<int>(trajectories.size()) != sc.robotCount())
    throw Error("certifyTrajectories: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(sc.robotCount()) + " robots of scene " + sc.source());
  for (int r = 0; r < sc.robotCount(); ++r)
    if (trajectories[r].dof() != sc.robots()[r].dof())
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

  // ---- limits and continuity (exact, per segment)
  const double tol = settings.limit_tolerance;
  double t_end = 0.0;
  for (int r = 0; r < sc.robotCount(); ++r) {
    const scene::Robot& robot = sc.robots()[r];
    const tr::JointTrajectory& traj = trajectories[r];
    t_end = std::max(t_end, traj.endTime());
    const Eigen::VectorXd pv = traj.peakVelocities();
    const Eigen::VectorXd pa = traj.peakAccelerations();
    for (int j = 0; j < robot.dof(); ++j) {
      const std::string joint = robot.name + "/" + robot.jointNames()[j];
      if (pv[j] > robot.velocity[j] * (1.0 + tol)) {
        out.within_limits = false;
        violate(0.0, joint + " velocity " + fmt(pv[j]) + " exceeds " + fmt(robot.velocity[j]));
      }
      if (robot.acceleration.size() == robot.dof() && pa[j] > robot.acceleration[j] * (1.0 + tol)) {
        out.within_limits = false;
        violate(0.0, joint + " acceleration " + fmt(pa[j]) + " exceeds " + fmt(robot.acceleration[j]));
      }
      const auto [lo, hi] = positionRange(traj.joint(j));
      if (lo < robot.lower[j] - settings.position_tolerance || hi > robot.upper[j] + settings.position_tolerance) {
        out.within_limits = false;
        violate(0.0, joint + " position range [" + fmt(lo) + ", " + fmt(hi) + "] leaves [" + fmt(robot.lower[j]) +
                         ", " + fmt(robot.upper[j]) + "]");
      }
      double at = 0.0;
      const std::string jump = continuityViolation(traj.joint(j), settings.position_tolerance, tol, at);
      if (!jump.empty()) {
        out.continuous = false;
        violate(at, joint + " " + jump);
      }
    }
  }

  // ---- collision: distance stepping (see header). Rates [m/s] from the motion bound of the
  // joint step "peak speed × 1 s", per kind of distance.
  Eigen::VectorXd peak(sc.totalDof());
  for (int r = 0; r < sc.robotCount(); ++r)
    peak.segment(sc.robots()[r].offset, sc.robots()[r].dof()) = trajectories[r].peakVelocities();
  const MotionBoundResult rates = motionBoundForDelta(sc, peak);
  const double rate_rr = rates.robot_robot, rate_obstacle = rates.obstacle, rate_self = rates.self_max;
  const double safety = sc.safetyDistance();
  Eigen::VectorXd q(sc.totalDof());
  tr::JointState state;
  collision::DistanceRequest request;
  // Distances that allow the largest step anyway need not be exact.
  request.cap = std::max({safety + rate_rr * settings.max_time_step_s, rate_obstacle * settings.max_time_step_s,
                          rate_self * settings.max_time_step_s}) + 1e-9;
  out.collision_free = true;
  double t = 0.0;
  while (true) {
    for (int r = 0; r < sc.robotCount(); ++r) {
      trajectories[r].evaluate(t, state);
      q.segment(sc.robots()[r].offset, sc.robots()[r].dof()) = state.positions;
    }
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
    double step = settings.max_time_step_s;
    if (rate_rr > 0.0 && std::isfinite(m_rr)) step = std::min(step, m_rr / rate_rr);
    if (rate_obstacle > 0.0 && std::isfinite(m_obs)) step = std::min(step, m_obs / rate_obstacle);
    if (rate_self > 0.0 && std::isfinite(m_self)) step = std::min(step, m_self / rate_self);
    if (step < settings.min_time_step_s) {
      out.collision_free = false;
      violate(t, "clearance " + fmt(clearance) + " m at t = " + fmt(t) +
                     " s is too small to certify with min_time_step_s = " + fmt(settings.min_time_step_s));
      break;
    }
    t = std::min(t + step, t_end);
  }
  out.certified = out.collision_free && out.within_limits && out.continuous;
  if (out.certified) out.first_violation_time_s = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace multiarm::planning
