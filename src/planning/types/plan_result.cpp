#include "multiarm/planning/types/plan_result.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/planning/types/phase_clock.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::planning::types {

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

namespace {

/// Largest velocity degree the interval bounds handle; a higher one is evaluated per sample.
constexpr int kMaxBoundDegree = 15;

/// What one joint's velocity does on a run of samples, decided from bounds on the polynomial.
enum class RunSpeed { AllMoving, AllStill, Unknown };

/// Bounds the velocity v(x) = Σ i c_i x^(i-1) on [x0, x1] through its Bernstein coefficients
/// (the polynomial lies within their hull). The decision keeps a margin of 1e-9 of the
/// coefficients' magnitude over the run (and at least 1e-9) — many orders above the round-off of these bounds and of
/// the Horner value at a sample — so a decided run gives every one of its samples the flag the per-sample Horner test
/// gives.
RunSpeed classifyRun(const Eigen::VectorXd& c, double x0, double x1) {
  const int n = static_cast<int>(c.size()) - 2;  // velocity degree
  if (n < 0 || n > kMaxBoundDegree) return RunSpeed::Unknown;
  double a[kMaxBoundDegree + 1];
  // Round-off scale: Σ |a_m| X^m over the run bounds that of Horner at any of its samples.
  const double reach = std::max(std::abs(x0), std::abs(x1));
  double magnitude = 1.0, power = 1.0;
  for (int m = 0; m <= n; ++m) {
    a[m] = static_cast<double>(m + 1) * c[m + 1];
    magnitude += std::abs(a[m]) * power;
    power *= reach;
  }
  // Taylor coefficients at x0 (repeated synthetic division), then scaled to u in [0, 1].
  for (int i = 0; i <= n; ++i) {
    for (int k = n - 1; k >= i; --k) a[k] += x0 * a[k + 1];
  }
  const double w = x1 - x0;
  double scale = 1.0;
  for (int m = 0; m <= n; ++m) {
    a[m] *= scale;
    scale *= w;
  }
  // Bernstein coefficients b_k = Σ_{m<=k} C(k,m)/C(n,m) a_m.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = 0; k <= n; ++k) {
    double b = 0.0, ckm = 1.0, cnm = 1.0;  // C(k,m), C(n,m)
    for (int m = 0; m <= k; ++m) {
      b += ckm / cnm * a[m];
      ckm = ckm * static_cast<double>(k - m) / static_cast<double>(m + 1);
      cnm = cnm * static_cast<double>(n - m) / static_cast<double>(m + 1);
    }
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  const double margin = 1e-9 * magnitude;
  if (lo >= kStopSpeed + margin || hi <= -(kStopSpeed + margin)) return RunSpeed::AllMoving;
  if (lo > -(kStopSpeed - margin) && hi < kStopSpeed - margin) return RunSpeed::AllStill;
  return RunSpeed::Unknown;
}

/// Sets moving[k] for samples [k0, k1) of one segment (coefficients c, start knot t0) exactly as
/// the per-sample Horner test would: runs the bounds decide are filled or skipped, the others are
/// halved down to a few samples, which are evaluated.
void markMoving(const Eigen::VectorXd& c, double t0, const std::vector<double>& times, std::size_t k0, std::size_t k1,
                std::vector<char>& moving) {
  constexpr std::size_t kDirectRun = 12;
  if (k1 - k0 > kDirectRun) {
    switch (classifyRun(c, times[k0] - t0, times[k1 - 1] - t0)) {
      case RunSpeed::AllMoving:
        std::fill(moving.begin() + static_cast<std::ptrdiff_t>(k0), moving.begin() + static_cast<std::ptrdiff_t>(k1),
                  char{1});
        return;
      case RunSpeed::AllStill:
        return;
      case RunSpeed::Unknown: {
        const std::size_t mid = k0 + (k1 - k0) / 2;
        markMoving(c, t0, times, k0, mid, moving);
        markMoving(c, t0, times, mid, k1, moving);
        return;
      }
    }
  }
  const Eigen::Index d = c.size() - 1;
  for (std::size_t k = k0; k < k1; ++k) {
    if (moving[k]) continue;
    const double x = times[k] - t0;
    // The same Horner recurrence as PiecewisePolynomial::evaluate (the same bits), without the
    // position's and acceleration's terms.
    double pos = c[d], vel = 0.0;
    for (Eigen::Index i = d - 1; i >= 0; --i) {
      vel = vel * x + pos;
      pos = pos * x + c[i];
    }
    moving[k] = std::abs(vel) >= kStopSpeed;
  }
}

}  // namespace

int countInteriorStops(const trajectory::JointTrajectory& trajectory) {
  const std::vector<double> times = trajectory::sampleTimes(trajectory.knots(), kStopSampleStep);
  std::vector<char> moving(times.size(), 0);
  // The samples are sorted: each joint walks its segments, skips the constant ones (velocity 0
  // exactly) and decides the rest run by run (markMoving): a 30 s plan has 30 000 samples per
  // joint, and evaluating each was the largest part of time adjustment's plan() on the sand
  // pool's crossing.
  for (int j = 0; j < trajectory.dof(); ++j) {
    const trajectory::PiecewisePolynomial& p = trajectory.joint(j);
    const std::vector<double>& knots = p.knots();
    const int last = p.segmentCount() - 1;
    // Samples before the first knot are at rest (clamped); then segment by segment.
    std::size_t k =
        static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), knots.front()) - times.begin());
    for (int s = 0; s <= last && k < times.size(); ++s) {
      // This segment's samples: up to its end knot (the end knot itself only in the last one).
      const double end = knots[static_cast<std::size_t>(s) + 1];
      const auto from = times.begin() + static_cast<std::ptrdiff_t>(k);
      const std::size_t stop = static_cast<std::size_t>(
          (s == last ? std::upper_bound(from, times.end(), end) : std::lower_bound(from, times.end(), end)) -
          times.begin());
      const Eigen::VectorXd& c = p.coefficients(s);
      const Eigen::Index d = c.size() - 1;
      // A constant segment (a wait, a joint that does not move) has velocity 0 exactly.
      if (d >= 1 && !c.tail(d).isZero(0.0) && stop > k) {
        markMoving(c, knots[static_cast<std::size_t>(s)], times, k, stop, moving);
      }
      k = stop;
    }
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

void fillTrajectoryMetrics(const scene::Scene& scene, const trajectory::RobotTrajectories& trajectories,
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
    // The tip from the joint frames alone (forwardKinematics' tip, to the bit, without its link
    // poses).
    std::vector<Eigen::Isometry3d> frames(static_cast<std::size_t>(robot.chain.dof()), Eigen::Isometry3d::Identity());
    Eigen::VectorXd q(robot.dof()), q_prev(robot.dof());
    Eigen::Vector3d tip_prev = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < times.size(); ++k) {
      for (int j = 0; j < robot.dof(); ++j) q[j] = tr.joint(j).position(times[k]);
      kinematics::forwardKinematicsJointFrames(robot.chain, q, frames);
      const Eigen::Vector3d tip = robot.base * kinematics::tipPoseFromJointFrames(robot.chain, frames).translation();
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

void copyTrajectoryMetrics(const PlanReport& from, PlanReport& to) {
  to.makespan_s = from.makespan_s;
  to.joint_path_length = from.joint_path_length;
  to.tip_path_length_m = from.tip_path_length_m;
  to.peak_velocity_fraction = from.peak_velocity_fraction;
  to.peak_acceleration_fraction = from.peak_acceleration_fraction;
  to.integrated_squared_jerk = from.integrated_squared_jerk;
  to.peak_jerk_fraction = from.peak_jerk_fraction;
  to.interior_stops = from.interior_stops;
  to.worst_tilt_deg = from.worst_tilt_deg;
  to.worst_yaw_deg = from.worst_yaw_deg;
}

void addPhases(const std::vector<PhaseTime>& add, std::vector<PhaseTime>& into) {
  for (const PhaseTime& a : add) {
    auto it = std::find_if(into.begin(), into.end(), [&](const PhaseTime& p) { return p.phase == a.phase; });
    if (it == into.end()) {
      into.push_back(a);
    } else {
      it->seconds += a.seconds;
    }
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

void PhaseClock::lapShared(PlanReport& report, const std::vector<PhaseTime>& parts) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  double total = 0.0;
  for (const PhaseTime& p : parts) total += p.seconds;
  if (!(total > 0.0)) return;
  std::vector<PhaseTime> scaled = parts;
  for (PhaseTime& p : scaled) p.seconds *= s / total;
  addPhases(scaled, report.phases);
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

}  // namespace multiarm::planning::types
