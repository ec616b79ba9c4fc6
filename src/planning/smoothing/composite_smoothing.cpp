#include "multiarm/planning/smoothing/composite_smoothing.hpp"

#include <algorithm>
#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/time_scaling.hpp"

namespace multiarm::planning::smoothing {
namespace {

namespace tr = multiarm::trajectory;

/// Smallest segment duration of the initial guess [s].
constexpr double kMinSegmentDuration = 1e-3;
/// Initial durations are this much longer than the slowest joint's bang-bang time, so that the
/// spline has room before scaling (the scaling then fits them to the limits exactly).
constexpr double kInitialDurationMargin = 1.5;
/// Two waypoints closer than this in every coordinate are one [m or rad].
constexpr double kRepeatTolerance = 1e-12;

bool isZero(const Eigen::VectorXd& v) { return v.size() == 0 || v.cwiseAbs().maxCoeff() == 0.0; }

/// Largest ratio of a Fritsch–Butland waypoint velocity to either neighbouring slope, below the
/// bound (about 2) at which a quintic Hermite segment with zero end accelerations stops being monotone.
constexpr double kMaxSlopeRatio = 1.5;
/// Passes of the monotone quintic's per-segment time scaling.
constexpr int kMonotoneScalingPasses = 4;
/// Further stretch-only passes, ended once no segment exceeds its limits by more than kMonotoneSettled.
constexpr int kMonotoneStretchPasses = 12;
constexpr double kMonotoneSettled = 1.01;
/// Samples per segment of the scaling passes' peak estimate.
constexpr int kPeakSamples = 16;
/// Position-limit tolerance of the spline check (the certifier's default) [m or rad].
constexpr double kLimitTolerance = 1e-9;

/// True when some joint of @p all leaves [lower, upper] (exact: segment ends and interior extrema).
bool leavesLimits(const tr::JointTrajectory& all, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  for (int j = 0; j < all.dof(); ++j) {
    const tr::PiecewisePolynomial& p = all.joint(j);
    for (int s = 0; s < p.segmentCount(); ++s) {
      const Eigen::VectorXd& c = p.coefficients(s);
      const double T = p.segmentDuration(s);
      std::vector<double> at = tr::poly::realRootsIn(tr::poly::derivative(c, 1), 0.0, T);
      at.push_back(0.0);
      at.push_back(T);
      for (double x : at) {
        const double v = tr::poly::evaluate(c, x);
        if (v < lower[j] - kLimitTolerance || v > upper[j] + kLimitTolerance) return true;
      }
    }
  }
  return false;
}

/// Peak |velocity| and |acceleration| of one quintic segment c (ascending powers) of duration
/// T, sampled (an estimate for the per-segment scaling passes; the final uniform factor uses
/// exact peaks). Allocation-free: the passes call it for every joint and segment.
std::pair<double, double> sampledPeaks(const double (&c)[6], double T) {
  double dc[5], ddc[4];
  for (int k = 1; k < 6; ++k) dc[k - 1] = static_cast<double>(k) * c[k];
  for (int k = 1; k < 5; ++k) ddc[k - 1] = static_cast<double>(k) * dc[k];
  double v = 0.0, a = 0.0;
  for (int i = 0; i <= kPeakSamples; ++i) {
    const double x = T * i / kPeakSamples;
    double dv = 0.0, da = 0.0;
    for (int k = 4; k >= 0; --k) dv = dv * x + dc[k];
    for (int k = 3; k >= 0; --k) da = da * x + ddc[k];
    v = std::max(v, std::abs(dv));
    a = std::max(a, std::abs(da));
  }
  return {v, a};
}

/// Waypoint velocities of coordinate j of the monotone quintic (see the header) [unit/s]:
/// zero at the ends, at rest waypoints and where the path turns; the harmonic mean of the
/// neighbouring slopes otherwise, at most kMaxSlopeRatio times either.
void waypointVelocities(const std::vector<Eigen::VectorXd>& pts, const std::vector<double>& durations,
                        const std::vector<char>& stops, int j, std::vector<double>& v) {
  const int K = static_cast<int>(pts.size());
  v.assign(static_cast<size_t>(K), 0.0);
  for (int k = 1; k + 1 < K; ++k) {
    const double a = (pts[k][j] - pts[k - 1][j]) / durations[static_cast<size_t>(k) - 1];
    const double b = (pts[k + 1][j] - pts[k][j]) / durations[static_cast<size_t>(k)];
    double vk = 0.0;
    if (a * b > 0.0) {
      vk = 2.0 * a * b / (a + b);
      const double cap = kMaxSlopeRatio * std::min(std::abs(a), std::abs(b));
      vk = std::copysign(std::min(std::abs(vk), cap), a);
    }
    if (!stops.empty() && stops[static_cast<size_t>(k)]) vk = 0.0;
    v[static_cast<size_t>(k)] = vk;
  }
}

/// Coefficients of segment k of coordinate j: q(u) = p0 + d h_p(u) + v0 T h_v0(u) + v1 T h_v1(u),
/// u = τ/T, zero end accelerations.
void segmentCoefficients(const std::vector<Eigen::VectorXd>& pts, const std::vector<double>& durations,
                         const std::vector<double>& v, int j, int k, double (&c)[6]) {
  const double T = durations[static_cast<size_t>(k)];
  const double d = pts[k + 1][j] - pts[k][j];
  const double v0 = v[static_cast<size_t>(k)] * T;
  const double v1 = v[static_cast<size_t>(k) + 1] * T;
  c[0] = pts[k][j];
  c[1] = v0 / T;
  c[2] = 0.0;
  c[3] = (10.0 * d - 6.0 * v0 - 4.0 * v1) / (T * T * T);
  c[4] = (-15.0 * d + 8.0 * v0 + 7.0 * v1) / (T * T * T * T);
  c[5] = (6.0 * d - 3.0 * v0 - 3.0 * v1) / (T * T * T * T * T);
}

/// Monotone quintic Hermite through pts at the given durations (see the header), one
/// PiecewisePolynomial per coordinate, starting at t0.
tr::JointTrajectory monotoneQuintic(const std::vector<Eigen::VectorXd>& pts, const std::vector<double>& durations,
                                    const std::vector<char>& stops, double t0) {
  const int K = static_cast<int>(pts.size());
  const int n = static_cast<int>(pts.front().size());
  std::vector<double> knots(static_cast<size_t>(K));
  knots[0] = t0;
  for (int k = 1; k < K; ++k)
    knots[static_cast<size_t>(k)] = knots[static_cast<size_t>(k) - 1] + durations[static_cast<size_t>(k) - 1];
  std::vector<tr::PiecewisePolynomial> joints;
  joints.reserve(static_cast<size_t>(n));
  std::vector<double> v;
  for (int j = 0; j < n; ++j) {
    waypointVelocities(pts, durations, stops, j, v);
    std::vector<Eigen::VectorXd> coefficients;
    coefficients.reserve(static_cast<size_t>(K - 1));
    for (int k = 0; k + 1 < K; ++k) {
      double c[6];
      segmentCoefficients(pts, durations, v, j, k, c);
      coefficients.push_back(Eigen::Map<const Eigen::VectorXd>(c, 6));
    }
    joints.emplace_back(knots, std::move(coefficients));
  }
  return tr::JointTrajectory(std::move(joints));
}

}  // namespace

CompositeSmoothingResult smoothCompositePath(const scene::Scene& scene, const CompositeSmoothingRequest& request) {
  const int n = scene.totalDof();
  if (!request.stops.empty() && request.stops.size() != request.waypoints.size()) {
    throw Error("composite smoothing: " + std::to_string(request.stops.size()) + " stop flags for " +
                std::to_string(request.waypoints.size()) + " waypoints");
  }
  std::vector<Eigen::VectorXd> pts;
  std::vector<char> stops;
  pts.reserve(request.waypoints.size());
  for (size_t k = 0; k < request.waypoints.size(); ++k) {
    const Eigen::VectorXd& w = request.waypoints[k];
    if (w.size() != n) {
      throw Error("composite smoothing: waypoint " + std::to_string(k) + " has " + std::to_string(w.size()) +
                  " entries, the scene '" + scene.source() + "' has " + std::to_string(n) + " joints");
    }
    if (!w.allFinite()) throw Error("composite smoothing: waypoint " + std::to_string(k) + " is not finite");
    const bool stop = !request.stops.empty() && request.stops[k];
    if (!pts.empty() && (w - pts.back()).cwiseAbs().maxCoeff() <= kRepeatTolerance) {
      if (stop) stops.back() = 1;
      continue;
    }
    pts.push_back(w);
    stops.push_back(stop ? 1 : 0);
  }
  if (pts.size() < 2) throw Error("composite smoothing: fewer than two distinct waypoints");
  for (const Eigen::VectorXd* v : {&request.start_velocity, &request.end_velocity}) {
    if (v->size() != 0 && v->size() != n) {
      throw Error("composite smoothing: end velocity has " + std::to_string(v->size()) + " entries, expected " +
                  std::to_string(n));
    }
  }

  const Eigen::VectorXd vmax = scene.compositeVelocity();
  const Eigen::VectorXd amax = scene.compositeAcceleration();
  const int K = static_cast<int>(pts.size());

  // Initial durations: the slowest joint's time at its limits, with a margin.
  std::vector<double> chord(static_cast<size_t>(K - 1));
  for (int k = 0; k + 1 < K; ++k) {
    double d = kMinSegmentDuration;
    for (int j = 0; j < n; ++j) {
      const double dq = std::abs(pts[k + 1][j] - pts[k][j]);
      d = std::max({d, dq / vmax[j], 2.0 * std::sqrt(dq / amax[j])});
    }
    chord[static_cast<size_t>(k)] = kInitialDurationMargin * d;
  }

  CompositeSmoothingResult result;
  result.waypoints = pts;
  result.stops = stops;
  const bool moving_ends = !isZero(request.start_velocity) || !isZero(request.end_velocity);
  tr::TimeScalingRequest limits;
  limits.max_velocity = vmax;
  limits.max_acceleration = amax;
  limits.allow_speed_up = true;
  auto useMonotone = [&]() {
    // Per-segment scaling: stretch or shrink each segment by its own limit ratio (the waypoint
    // velocities depend on the neighbouring durations, so a few passes), then one uniform
    // factor that puts the whole trajectory exactly on its tightest limit.
    std::vector<double> durations = chord;
    std::vector<std::vector<double>> velocities(static_cast<size_t>(n));
    for (int pass = 0; pass < kMonotoneScalingPasses + kMonotoneStretchPasses; ++pass) {
      // First passes fit each segment to its limits both ways; the later ones only stretch,
      // so the coupling through the waypoint velocities settles instead of oscillating.
      const bool stretch_only = pass >= kMonotoneScalingPasses;
      // The trial's waypoint velocities, then each segment's sampled peaks (the coefficients
      // monotoneQuintic() would build, without building the trajectory).
      for (int j = 0; j < n; ++j) waypointVelocities(pts, durations, stops, j, velocities[static_cast<size_t>(j)]);
      double worst = 0.0;
      for (int k = 0; k + 1 < K; ++k) {
        double f = 0.0;
        for (int j = 0; j < n; ++j) {
          double c[6];
          segmentCoefficients(pts, durations, velocities[static_cast<size_t>(j)], j, k, c);
          const auto [v, a] = sampledPeaks(c, durations[static_cast<size_t>(k)]);
          f = std::max({f, v / vmax[j], std::sqrt(a / amax[j])});
        }
        worst = std::max(worst, f);
        if (stretch_only) f = std::max(f, 1.0);
        if (f > 0.0)
          durations[static_cast<size_t>(k)] = std::max(kMinSegmentDuration, durations[static_cast<size_t>(k)] * f);
      }
      if (stretch_only && worst <= kMonotoneSettled) break;
    }
    const tr::JointTrajectory raw = monotoneQuintic(pts, durations, stops, request.start_time);
    const double k = tr::requiredUniformFactor(raw, limits);
    const tr::JointTrajectory scaled = k > 0.0 ? raw.timeScaled(k) : raw;
    result.robots = splitByRobot(scene, scaled);
    result.waypoint_times = scaled.knots();
    result.profile = request.profile;
    result.monotone = true;
    result.ok = true;
    return result;
  };
  if (request.monotone) {
    if (moving_ends) throw Error("composite smoothing: the monotone quintic needs zero end velocities");
    return useMonotone();
  }
  tr::ProfileRequest profile;
  profile.type = tr::ProfileType::CubicSpline;
  if (K == 4 && request.profile != tr::ProfileType::CubicSpline) profile.type = request.profile;
  result.profile = profile.type;
  profile.knots.resize(n, K);
  for (int k = 0; k < K; ++k) profile.knots.col(k) = pts[static_cast<size_t>(k)];
  if (profile.type == tr::ProfileType::FiveCubic) {
    // Five cubics: the middle segment (lift-off → set-down) is shared by three cubics.
    profile.durations.resize(5);
    profile.durations << chord[0], chord[1] / 3.0, chord[1] / 3.0, chord[1] / 3.0, chord[2];
  } else {
    profile.durations = Eigen::Map<const Eigen::VectorXd>(chord.data(), K - 1);
  }
  profile.start_time = request.start_time;
  if (moving_ends) {
    profile.boundary.resize(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      profile.boundary[static_cast<size_t>(j)].v0 = request.start_velocity.size() ? request.start_velocity[j] : 0.0;
      profile.boundary[static_cast<size_t>(j)].vf = request.end_velocity.size() ? request.end_velocity[j] : 0.0;
    }
  }

  auto useSpline = [&](const tr::TimeScalingResult& scaled) {
    if (scaled.status != tr::TimeScalingStatus::Ok) {
      result.ok = false;
      result.reason = "time scaling: " + scaled.reason;
      return result;
    }
    result.robots = splitByRobot(scene, scaled.trajectory);
    const std::vector<double>& knots = scaled.trajectory.knots();
    if (profile.type == tr::ProfileType::FiveCubic) {
      result.waypoint_times = {knots[0], knots[1], knots[4], knots[5]};
    } else {
      result.waypoint_times = knots;
    }
    result.ok = true;
    return result;
  };
  // The C2 profile may ring past a joint limit (see the header). Uniform time scaling does not
  // move the path, so that is decided before scaling: a ringing profile is not scaled at all.
  if (!moving_ends && !request.per_segment_scaling) {
    const tr::JointTrajectory raw = tr::solveProfile(profile);
    if (leavesLimits(raw, scene.compositeLower(), scene.compositeUpper())) return useMonotone();
    return useSpline(tr::scaleUniformly(raw, limits));
  }
  const tr::TimeScalingResult scaled = tr::scalePerSegment(profile, limits);
  if (scaled.status == tr::TimeScalingStatus::Ok && !moving_ends &&
      leavesLimits(scaled.trajectory, scene.compositeLower(), scene.compositeUpper())) {
    return useMonotone();  // per-segment scaling reshapes the path between knots
  }
  return useSpline(scaled);
}

std::string smoothingProfileName(const CompositeSmoothingResult& result) {
  return result.monotone ? "monotone-quintic" : tr::profileTypeName(result.profile);
}

CertifiedSmoothingResult smoothAndCertify(const scene::Scene& scene, CompositeSmoothingRequest request,
                                          const TrajectoryCertifier& certify, int max_refinements) {
  CertifiedSmoothingResult out;
  for (int round = 0;; ++round) {
    out.smoothing = smoothCompositePath(scene, request);
    if (!out.smoothing.ok) {
      out.ok = false;
      out.reason = out.smoothing.reason;
      return out;
    }
    out.verdict = certify(out.smoothing.robots);
    if (out.verdict.ok) {
      out.ok = true;
      out.reason.clear();
      return out;
    }
    if (out.verdict.limit_violation) {
      out.ok = false;
      out.reason = "certification: " + out.verdict.reason;
      return out;
    }
    if (round >= max_refinements) {
      out.ok = false;
      out.reason =
          "certification still fails after " + std::to_string(max_refinements) + " refinements: " + out.verdict.reason;
      return out;
    }
    // Insert the midpoint of the waypoint segment holding the first violation.
    const std::vector<double>& times = out.smoothing.waypoint_times;
    const double t = out.verdict.first_violation_time;
    auto it = std::upper_bound(times.begin(), times.end(), t);
    size_t seg = it == times.begin() ? 0 : static_cast<size_t>(it - times.begin()) - 1;
    seg = std::min(seg, times.size() - 2);
    std::vector<Eigen::VectorXd> pts = out.smoothing.waypoints;
    std::vector<char> stops = out.smoothing.stops;
    const Eigen::VectorXd mid = 0.5 * (pts[seg] + pts[seg + 1]);
    pts.insert(pts.begin() + static_cast<std::ptrdiff_t>(seg) + 1, mid);
    stops.insert(stops.begin() + static_cast<std::ptrdiff_t>(seg) + 1, 0);
    request.waypoints = std::move(pts);
    request.stops = std::move(stops);
    request.monotone = out.smoothing.monotone;  // once the spline rang past a limit, stay monotone
    ++out.refinements;
  }
}

tr::RobotTrajectories splitByRobot(const scene::Scene& scene, const tr::JointTrajectory& all) {
  tr::RobotTrajectories out;
  out.reserve(static_cast<size_t>(scene.robotCount()));
  for (const auto& robot : scene.robots()) {
    std::vector<tr::PiecewisePolynomial> joints(all.joints().begin() + robot.offset,
                                                all.joints().begin() + robot.offset + robot.dof());
    out.emplace_back(std::move(joints));
  }
  return out;
}

SmoothingVerdict verdictOf(const certification::CertificationResult& c) {
  SmoothingVerdict v;
  v.ok = c.certified;
  v.first_violation_time = std::isnan(c.first_violation_time_s) ? 0.0 : c.first_violation_time_s;
  // A certification stopped by the deadline cannot be fixed by waypoints either.
  v.limit_violation = (c.collision_free && !c.certified) || c.timed_out;
  v.reason = c.violation;
  return v;
}

}  // namespace multiarm::planning::smoothing
