#include "multiarm/planning/certification/certified_segment.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <utility>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"

namespace multiarm::planning::certification {

const char* toString(SegmentStatus status) {
  switch (status) {
    case SegmentStatus::Free:
      return "free";
    case SegmentStatus::Blocked:
      return "blocked";
    case SegmentStatus::Unresolved:
      return "unresolved";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One kind of distance: its limit m_c and its change bound M_c over the whole segment.
struct Kind {
  double limit = 0.0;  ///< m_c [m]
  double bound = 0.0;  ///< M_c [m per unit s]
};

class Stepper {
 public:
  Stepper(collision::CollisionWorld& world, const Eigen::Ref<const Eigen::VectorXd>& qa,
          const Eigen::Ref<const Eigen::VectorXd>& qb, const SegmentCertificationRequest& request,
          SegmentCertificationResult& result)
      : world_(world), request_(request), result_(result) {
    const scene::Scene& scene = world.scene();
    const double safety = request.safety_distance.value_or(scene.safetyDistance());
    // motionBound checks both ends' sizes (the one check) before qb - qa reads them.
    const MotionBoundResult bound = motionBound(scene, qa, qb);
    qa_ = qa;
    delta_ = qb - qa;
    q_.resize(qa.size());
    // Robots translating alike close in far slower than the sum of their speeds.
    robot_ = {safety + 2.0 * request.padding, bound.robot_robot_relative};
    self_ = {2.0 * request.padding, bound.self_max};
    obstacle_ = {request.padding, bound.obstacle};
  }

  /// Distances at s; returns the certified radius ρ around s (>= need means "covers it"),
  /// or -1 when the sample is blocked, -2 when the query budget is spent.
  double probe(double s, double need) {
    if (result_.distance_queries >= request_.max_distance_queries) return -2.0;
    q_ = qa_ + s * delta_;
    collision::DistanceRequest dr;
    // Distances at or above the cap certify `need` for every kind: let the world stop early.
    dr.cap = 0.0;
    for (const Kind* k : {&robot_, &self_, &obstacle_}) {
      dr.cap = std::max(dr.cap, k->limit + std::max(k->bound * need, request_.min_margin));
    }
    const collision::DistanceResult d = world_.distance(q_, dr);
    ++result_.distance_queries;
    result_.min_robot_distance = std::min(result_.min_robot_distance, d.robot_robot.distance);
    result_.min_self_distance = std::min(result_.min_self_distance, d.self.distance);
    result_.min_obstacle_distance = std::min(result_.min_obstacle_distance, d.obstacle.distance);
    double rho = kInf;
    const std::pair<const Kind*, double> kinds[] = {
        {&robot_, d.robot_robot.distance}, {&self_, d.self.distance}, {&obstacle_, d.obstacle.distance}};
    for (const auto& [kind, distance] : kinds) {
      const double margin = distance - kind->limit;
      if (!(margin >= request_.min_margin)) return -1.0;  // also catches NaN
      if (kind->bound > 0.0) rho = std::min(rho, margin / kind->bound);
    }
    return rho;
  }

 private:
  collision::CollisionWorld& world_;
  Eigen::VectorXd qa_, delta_, q_;
  const SegmentCertificationRequest& request_;
  SegmentCertificationResult& result_;
  Kind robot_, self_, obstacle_;
};

}  // namespace

void checkRequest(const SegmentCertificationRequest& r) {
  if (!(r.min_margin > 0.0) || !std::isfinite(r.min_margin)) {
    throw Error("certifySegment: min_margin must be > 0 and finite, got " + formatValue(r.min_margin));
  }
  if (!(r.padding >= 0.0) || !std::isfinite(r.padding)) {
    throw Error("certifySegment: padding must be >= 0 and finite, got " + formatValue(r.padding));
  }
  if (r.safety_distance && (!(*r.safety_distance >= 0.0) || !std::isfinite(*r.safety_distance))) {
    throw Error("certifySegment: safety_distance must be >= 0 and finite, got " + formatValue(*r.safety_distance));
  }
  if (r.max_distance_queries < 1) {
    throw Error("certifySegment: max_distance_queries must be >= 1, got " + std::to_string(r.max_distance_queries));
  }
}

SegmentCertificationResult certifySegment(collision::CollisionWorld& world, const Eigen::Ref<const Eigen::VectorXd>& qa,
                                          const Eigen::Ref<const Eigen::VectorXd>& qb,
                                          const SegmentCertificationRequest& request) {
  checkRequest(request);
  SegmentCertificationResult result;
  Stepper stepper(world, qa, qb, request, result);

  auto stop = [&](double rho, double s, double last_free) {
    result.status = rho == -2.0 ? SegmentStatus::Unresolved : SegmentStatus::Blocked;
    result.blocked_at = s;
    result.last_free = last_free;
    return result;
  };

  if (request.from_start) {
    double s = 0.0, last = 0.0;
    for (;;) {
      const double rho = stepper.probe(s, 1.0 - s);
      if (rho < 0.0) return stop(rho, s, last);
      if (rho >= 1.0 - s) break;
      last = s;
      s += rho;
    }
    return result;
  }

  // Middle first: each probe certifies [m - ρ, m + ρ]; the uncovered rest is queued.
  std::deque<std::pair<double, double>> open{{0.0, 1.0}};
  while (!open.empty()) {
    const auto [lo, hi] = open.front();
    open.pop_front();
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const double rho = stepper.probe(mid, half);
    if (rho < 0.0) return stop(rho, mid, 0.0);
    if (rho >= half) continue;
    open.emplace_back(lo, mid - rho);
    open.emplace_back(mid + rho, hi);
  }
  return result;
}

}  // namespace multiarm::planning::certification
