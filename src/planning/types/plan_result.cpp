#include "multiarm/planning/types/plan_result.hpp"

#include <algorithm>
#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/planning/types/phase_clock.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::planning {

namespace {
/// Sampling step of the report's worst tilt / yaw [s] (certification checks the tolerances at 1 ms).
constexpr double kOrientationReportStep = 0.01;
}  // namespace

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::NoSolution:
      return "no_solution";
    case PlanStatus::Failed:
      return "failed";
  }
  return "failed";
}

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Done:
      return "done";
    case Outcome::Impossible:
      return "impossible";
    case Outcome::GaveUp:
      return "gave_up";
  }
  return "gave_up";
}

PlanStatus planStatus(Outcome outcome) {
  switch (outcome) {
    case Outcome::Done:
      return PlanStatus::Solved;
    case Outcome::Impossible:
      return PlanStatus::NoSolution;
    case Outcome::GaveUp:
      return PlanStatus::Failed;
  }
  return PlanStatus::Failed;
}

Eigen::VectorXd PlanResult::positionsAt(double t) const {
  if (trajectories.empty())
    throw Error("PlanResult::positionsAt: the plan has no trajectories (status " + std::string(toString(status)) + ")");
  int total = 0;
  for (const auto& tr : trajectories) total += tr.dof();
  Eigen::VectorXd q(total);
  int offset = 0;
  for (const auto& tr : trajectories) {
    for (int j = 0; j < tr.dof(); ++j) q[offset + j] = tr.joint(j).position(t);
    offset += tr.dof();
  }
  return q;
}

int countInteriorStops(const trajectory::JointTrajectory& trajectory) {
  const std::vector<double> times = trajectory::sampleTimes(trajectory.knots(), kStopSampleStep);
  std::vector<char> moving(times.size(), 0);
  // A segment on which some joint's |velocity| stays ≥ kStopSpeed (its value at the start less a
  // bound on how far it can fall, Σ_k |c_k| h^k of the velocity polynomial's higher terms) moves
  // at every sample: only the other segments are evaluated (the same flags, for a fraction of
  // the work on long motions sampled every millisecond).
  const std::vector<double>& knots = trajectory.knots();
  std::vector<char> moves(static_cast<std::size_t>(trajectory.segmentCount()), 0);
  for (int s = 0; s < trajectory.segmentCount(); ++s) {
    const double h = trajectory.joint(0).segmentDuration(s);
    for (int j = 0; j < trajectory.dof() && !moves[static_cast<std::size_t>(s)]; ++j) {
      const Eigen::VectorXd& c = trajectory.joint(j).coefficients(s);
      if (c.size() < 2) continue;
      double drop = 0.0, hk = 1.0;
      for (Eigen::Index k = 2; k < c.size(); ++k) {
        hk *= h;
        drop += static_cast<double>(k) * std::abs(c[k]) * hk;  // velocity term k·c_k τ^(k−1)
      }
      moves[static_cast<std::size_t>(s)] = std::abs(c[1]) - drop >= kStopSpeed;
    }
  }
  trajectory::JointState state;
  std::size_t seg = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    while (seg + 1 < moves.size() && times[k] >= knots[seg + 1]) ++seg;
    // A sample on a knot belongs to both segments: evaluated unless both move.
    const bool on_knot = times[k] == knots[seg] && seg > 0;
    if (!moves.empty() && moves[seg] && (!on_knot || moves[seg - 1])) {
      moving[k] = 1;
      continue;
    }
    trajectory.evaluate(times[k], state);
    moving[k] = state.velocities.cwiseAbs().maxCoeff() >= kStopSpeed;
  }
  int stops = 0;
  std::size_t k = 0;
  while (k < times.size() && !moving[k]) ++k;  // before the first motion
  while (k < times.size()) {
    while (k < times.size() && moving[k]) ++k;
    if (k == times.size()) break;
    const std::size_t rest = k;
    while (k < times.size() && !moving[k]) ++k;
    if (k == times.size()) break;  // after the last motion
    if (times[k - 1] - times[rest] >= kStopDuration - 1e-12) ++stops;
  }
  return stops;
}

void fillTrajectoryMetrics(const scene::Scene& scene, const std::vector<trajectory::JointTrajectory>& trajectories,
                           PlanReport& report, double dt) {
  if (static_cast<int>(trajectories.size()) != scene.robotCount())
    throw Error("fillTrajectoryMetrics: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(scene.robotCount()) + " robots of scene " + scene.source());
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("fillTrajectoryMetrics: dt must be > 0, got " + formatValue(dt));
  const int n = scene.robotCount();
  report.makespan_s = 0.0;
  report.joint_path_length.assign(n, 0.0);
  report.tip_path_length_m.assign(n, 0.0);
  report.peak_velocity_fraction.assign(n, 0.0);
  report.peak_acceleration_fraction.assign(n, 0.0);
  report.integrated_squared_jerk.assign(n, 0.0);
  report.peak_jerk_fraction.assign(n, 0.0);
  report.interior_stops.assign(n, 0);
  report.worst_tilt_deg.assign(n, 0.0);
  report.worst_yaw_deg.assign(n, 0.0);
  for (int r = 0; r < n; ++r) {
    const scene::Robot& robot = scene.robots()[r];
    const trajectory::JointTrajectory& tr = trajectories[r];
    if (tr.dof() != robot.dof())
      throw Error("fillTrajectoryMetrics: trajectory " + std::to_string(r) + " has " + std::to_string(tr.dof()) +
                  " joints, robot " + robot.name + " has " + std::to_string(robot.dof()));
    report.makespan_s = std::max(report.makespan_s, tr.endTime());
    const Eigen::VectorXd pv = tr.peakVelocities(), pa = tr.peakAccelerations();
    for (int j = 0; j < robot.dof(); ++j) {
      report.peak_velocity_fraction[r] = std::max(report.peak_velocity_fraction[r], pv[j] / robot.velocity[j]);
      if (robot.acceleration.size() == robot.dof())
        report.peak_acceleration_fraction[r] =
            std::max(report.peak_acceleration_fraction[r], pa[j] / robot.acceleration[j]);
    }
    report.integrated_squared_jerk[r] = tr.integratedSquaredJerk().sum();
    if (robot.jerk.size() == robot.dof()) {
      for (int j = 0; j < robot.dof(); ++j) {
        for (int sg = 0; sg < tr.segmentCount(); ++sg) {
          report.peak_jerk_fraction[r] =
              std::max(report.peak_jerk_fraction[r], tr.joint(j).maxAbsDerivative(3, sg) / robot.jerk[j]);
        }
      }
    }
    report.interior_stops[r] = countInteriorStops(tr);
    // Path lengths: joint-space polyline and tip polyline at the sample times (and knots).
    const std::vector<double> times = trajectory::sampleTimes(tr.knots(), dt);
    kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(robot.chain);
    Eigen::VectorXd q(robot.dof()), q_prev(robot.dof());
    Eigen::Vector3d tip_prev = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < times.size(); ++k) {
      for (int j = 0; j < robot.dof(); ++j) q[j] = tr.joint(j).position(times[k]);
      kinematics::forwardKinematics(robot.chain, q, fk);
      const Eigen::Vector3d tip = robot.base * fk.tip_pose.translation();
      if (k > 0) {
        report.joint_path_length[r] += (q - q_prev).norm();
        report.tip_path_length_m[r] += (tip - tip_prev).norm();
      }
      q_prev = q;
      tip_prev = tip;
    }
  }
  const ToolOrientationCheck orientation = checkToolOrientation(scene, trajectories, kOrientationReportStep);
  for (int r = 0; r < n; ++r) {
    report.worst_tilt_deg[r] = orientation.robots[static_cast<std::size_t>(r)].worst_tilt * 180.0 / M_PI;
    report.worst_yaw_deg[r] = orientation.robots[static_cast<std::size_t>(r)].worst_yaw * 180.0 / M_PI;
  }
}

std::vector<double> planSampleTimes(const PlanResult& result, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("dt: must be positive and finite, got " + formatValue(dt));
  std::vector<double> times;
  if (result.trajectories.empty()) return times;
  double end = 0.0;
  for (const auto& traj : result.trajectories) end = std::max(end, traj.endTime());
  const long steps = static_cast<long>(std::floor(end / dt + 1e-9));
  times.reserve(static_cast<size_t>(steps) + 2);
  for (long k = 0; k <= steps; ++k) times.push_back(static_cast<double>(k) * dt);
  // The final rest state is always a sample, even when the makespan is not a multiple of dt.
  if (end - times.back() > 1e-9) times.push_back(end);
  return times;
}

void PlanStatistics::addQueries(const std::string& phase, long queries) {
  for (PhaseQueries& p : distance_queries)
    if (p.phase == phase) {
      p.queries += queries;
      return;
    }
  distance_queries.push_back({phase, queries});
}

long PlanStatistics::totalQueries() const {
  long n = 0;
  for (const PhaseQueries& p : distance_queries) n += p.queries;
  return n;
}

void PhaseClock::lap(PlanReport& report, const std::string& phase) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  for (PhaseTime& p : report.phases)
    if (p.phase == phase) {
      p.seconds += s;
      return;
    }
  report.phases.push_back({phase, s});
}

}  // namespace multiarm::planning
