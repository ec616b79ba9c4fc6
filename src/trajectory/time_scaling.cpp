#include "multiarm/trajectory/time_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

namespace {

// Scaled peaks equal the limit up to round-off; this relative margin keeps them at or below it.
constexpr double kSafetyMargin = 1e-12;
// A per-segment iteration changes one duration by at most this factor either way (damping).
constexpr double kMaxStepRatio = 2.0;
// Feasibility search for non-zero boundary conditions: geometric scan up to kMaxStretch,
// then bisection on the stretch factor.
constexpr double kScanStep = 1.25;
constexpr double kMaxStretch = 1e4;
constexpr int kBisections = 40;
// Per-segment iteration: stop once kStallIterations iterations in a row shorten the best total
// duration by less than this fraction of it (the damped fixed point creeps for dozens of
// iterations to gain the last 0.01 %; each iteration re-solves the whole profile).
constexpr double kConvergence = 1e-4;
constexpr int kStallIterations = 2;

/// Per-joint limits expanded to dof entries, validated.
void expandLimits(const TimeScalingRequest& limits, int dof, Eigen::VectorXd& vmax, Eigen::VectorXd& amax) {
  const auto expand = [&](const Eigen::VectorXd& v, const char* name, Eigen::VectorXd& out) {
    if (v.size() != 1 && v.size() != dof) {
      throw Error(std::string("time scaling: ") + name + ": expected 1 or " + std::to_string(dof) + " entries, got " +
                  std::to_string(v.size()));
    }
    out = v.size() == 1 ? Eigen::VectorXd::Constant(dof, v[0]) : v;
    for (int j = 0; j < dof; ++j) {
      if (!std::isfinite(out[j]) || !(out[j] > 0.0)) {
        throw Error(std::string("time scaling: ") + name + "[" + std::to_string(v.size() == 1 ? 0 : j) +
                    "] must be positive and finite, got " + formatValue(out[j]));
      }
    }
  };
  expand(limits.max_velocity, "max_velocity", vmax);
  expand(limits.max_acceleration, "max_acceleration", amax);
}

/// max over joints of max(v̂/vmax, sqrt(â/amax)) on one segment (or all when segment < 0).
double ratio(const JointTrajectory& traj, const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax, int segment) {
  double r = 0.0;
  for (int j = 0; j < traj.dof(); ++j) {
    const PiecewisePolynomial& p = traj.joint(j);
    const double v = segment < 0 ? p.maxAbsDerivative(1) : p.maxAbsDerivative(1, segment);
    const double a = segment < 0 ? p.maxAbsDerivative(2) : p.maxAbsDerivative(2, segment);
    r = std::max({r, v / vmax[j], std::sqrt(a / amax[j])});
  }
  return r;
}

TimeScalingResult finish(TimeScalingStatus status, std::string reason, JointTrajectory traj, double factor,
                         const Eigen::VectorXd& original_durations) {
  const Eigen::VectorXd durations = traj.segmentDurations();
  Eigen::VectorXd peak_v = traj.peakVelocities();
  Eigen::VectorXd peak_a = traj.peakAccelerations();
  return TimeScalingResult{
      status,    std::move(reason), std::move(traj),  factor, durations.cwiseQuotient(original_durations),
      durations, std::move(peak_v), std::move(peak_a)};
}

}  // namespace

double requiredUniformFactor(const JointTrajectory& trajectory, const TimeScalingRequest& limits) {
  Eigen::VectorXd vmax, amax;
  expandLimits(limits, trajectory.dof(), vmax, amax);
  return ratio(trajectory, vmax, amax, -1);
}

TimeScalingResult scaleUniformly(const JointTrajectory& trajectory, const TimeScalingRequest& limits) {
  double k = requiredUniformFactor(trajectory, limits);
  if (k > 0.0) k *= 1.0 + kSafetyMargin;
  if (!limits.allow_speed_up || k == 0.0) k = std::max(k, 1.0);
  JointTrajectory scaled = k == 1.0 ? trajectory : trajectory.timeScaled(k);
  return finish(TimeScalingStatus::Ok, "", std::move(scaled), k, trajectory.segmentDurations());
}

TimeScalingResult scalePerSegment(const ProfileRequest& request, const TimeScalingRequest& limits) {
  JointTrajectory base = solveProfile(request);  // validates the request
  const int dof = base.dof();
  const int S = base.segmentCount();
  Eigen::VectorXd vmax, amax;
  expandLimits(limits, dof, vmax, amax);

  // Boundary velocities/accelerations are kept as given, so they alone may break a limit.
  for (int j = 0; j < dof; ++j) {
    const BoundaryConditions& bc =
        request.boundary.empty() ? BoundaryConditions{} : request.boundary[request.boundary.size() == 1 ? 0 : j];
    const double v = std::max(std::abs(bc.v0), std::abs(bc.vf));
    const double a = std::max(std::abs(bc.a0), std::abs(bc.af));
    if (v > vmax[j] || a > amax[j]) {
      return finish(TimeScalingStatus::Infeasible,
                    "joint " + std::to_string(j) + ": boundary velocity " + formatValue(v) + " / acceleration " +
                        formatValue(a) + " exceeds the limit " + formatValue(vmax[j]) + " / " + formatValue(amax[j]),
                    std::move(base), 1.0, request.durations);
    }
  }

  ProfileRequest work = request;
  const auto solveWith = [&](const Eigen::VectorXd& d) {
    work.durations = d;
    return solveProfile(work);
  };
  const Eigen::VectorXd& floor_d = request.durations;
  // Makes durations feasible by the smallest uniform stretch f ≥ 1 found: first the exact
  // step f = ratio (exact when the boundary conditions are zero, since then re-solving is a
  // reparametrization), then, when non-zero boundary velocities/accelerations make the peaks
  // non-monotone in f, a geometric scan and a bisection. Returns false when no stretch works.
  const auto ratioFor = [&](const Eigen::VectorXd& durations, std::optional<JointTrajectory>& traj) {
    if (!durations.allFinite()) return std::numeric_limits<double>::infinity();
    try {
      traj.emplace(solveWith(durations));
    } catch (const Error&) {
      return std::numeric_limits<double>::infinity();  // overflowing or degenerate durations
    }
    return ratio(*traj, vmax, amax, -1);
  };
  const auto makeFeasible = [&](Eigen::VectorXd& d, std::optional<JointTrajectory>& traj) {
    const Eigen::VectorXd base_d = d;
    const double r0 = ratioFor(base_d, traj);
    if (r0 <= 1.0) return true;
    if (std::isfinite(r0)) {
      d = base_d * (r0 * (1.0 + kSafetyMargin));
      if (ratioFor(d, traj) <= 1.0) return true;
    }
    double lo = 1.0, hi = 0.0;
    for (double f = kScanStep; f <= kMaxStretch; f *= kScanStep) {
      if (ratioFor(base_d * f, traj) <= 1.0) {
        hi = f;
        break;
      }
      lo = f;
    }
    if (hi == 0.0) return false;
    for (int i = 0; i < kBisections; ++i) {
      const double mid = std::sqrt(lo * hi);
      if (ratioFor(base_d * mid, traj) <= 1.0) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    d = base_d * hi;
    return ratioFor(d, traj) <= 1.0;
  };

  // Start from the uniform stretch (k ≥ 1 unless speeding up is allowed).
  double k = ratio(base, vmax, amax, -1);
  if (k > 0.0) k *= 1.0 + kSafetyMargin;
  if (!limits.allow_speed_up || k == 0.0) k = std::max(k, 1.0);
  Eigen::VectorXd d = request.durations * k;
  std::optional<JointTrajectory> traj;
  if (!makeFeasible(d, traj)) {
    return finish(TimeScalingStatus::Infeasible,
                  "no uniform stretch up to " + formatValue(kMaxStretch) +
                      " makes the profile respect the limits (the boundary velocities/accelerations dominate)",
                  std::move(base), 1.0, request.durations);
  }
  Eigen::VectorXd best_d = d;
  JointTrajectory best = *traj;

  // Fixed-point iteration on the raw durations: each segment is stretched or shrunk by the
  // square root of its own ratio (damped, since re-solving moves the neighbours' peaks), so
  // that at the fixed point every segment touches a limit. Each iterate is made feasible on
  // a copy by a uniform correction and kept when it is the shortest so far.
  Eigen::VectorXd raw = d;
  int stalled = 0;
  for (int it = 0; it < limits.max_iterations && stalled < kStallIterations; ++it) {
    Eigen::VectorXd next = raw;
    try {
      const JointTrajectory current = solveWith(raw);
      for (int s = 0; s < S; ++s) {
        const double r = std::clamp(ratio(current, vmax, amax, s), 1.0 / kMaxStepRatio, kMaxStepRatio);
        next[s] = raw[s] * std::sqrt(r);
        if (!limits.allow_speed_up) next[s] = std::max(next[s], floor_d[s]);
      }
    } catch (const Error&) {
      break;  // a degenerate iterate (singular system): keep the best so far
    }
    if ((next - raw).cwiseAbs().maxCoeff() <= 1e-12 * raw.sum()) break;
    raw = next;
    Eigen::VectorXd candidate = raw;
    std::optional<JointTrajectory> candidate_traj;
    try {
      if (!makeFeasible(candidate, candidate_traj)) continue;
    } catch (const Error&) {
      break;
    }
    const double gain = best_d.sum() - candidate.sum();
    stalled = gain < kConvergence * best_d.sum() ? stalled + 1 : 0;
    if (gain > 0.0) {
      best_d = candidate;
      best = *candidate_traj;
    }
  }
  const double factor = best_d.sum() / request.durations.sum();
  return finish(TimeScalingStatus::Ok, "", std::move(best), factor, request.durations);
}

}  // namespace multiarm::trajectory
