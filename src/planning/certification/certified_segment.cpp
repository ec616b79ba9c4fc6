#include "multiarm/planning/certification/certified_segment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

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

/// The certified radius around a probe whose distance is @p distance, for a limit m_c and a
/// change bound M_c [m per unit s]: (distance - m_c) / M_c (+inf when M_c = 0), or -1 (blocked)
/// when the margin is below @p min_margin, NaN included, or the bound is NaN.
double certifiedRadius(double distance, double limit, double bound, double min_margin) {
  const double margin = distance - limit;
  if (!(margin >= min_margin)) return -1.0;
  const double rho = bound == 0.0 ? kInf : margin / bound;
  return rho >= 0.0 ? rho : -1.0;
}

/// Ends the check at s: Blocked (rho == -1) or Unresolved (rho == -2, the query budget spent).
void stopAt(SegmentCertificationResult& result, double rho, double s, double last_free) {
  result.status = rho == -2.0 ? SegmentStatus::Unresolved : SegmentStatus::Blocked;
  result.blocked_at = s;
  result.last_free = last_free;
}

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
      const double r = certifiedRadius(distance, kind->limit, kind->bound, request_.min_margin);
      if (r < 0.0) return -1.0;
      rho = std::min(rho, r);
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

/// Middle-first check with per-part coverage. The three distance kinds split into parts with
/// a bound of their own: robot–robot per pair of robots, self and obstacle per robot (a robot's
/// part moves only with that robot). Every part keeps its own queue of intervals not yet
/// certified and asks CollisionWorld::distance only for its own pairs (kind flag and robot
/// mask) with its own cap, so a part that moves little (a Cartesian arm's self distances, a
/// robot far from the obstacles or standing still) is certified by one or two queries while
/// the others go on. Sound per part: a part's distance at every point of an interval it
/// certified stays at or above its limit, and the segment is free when every part has
/// covered [0, 1]. The parts take turns (one query each per round) so that whichever part
/// blocks the segment is found after few queries of the others.
class Coverage {
 public:
  Coverage(collision::CollisionWorld& world, const Eigen::Ref<const Eigen::VectorXd>& qa,
           const Eigen::Ref<const Eigen::VectorXd>& qb, const SegmentCertificationRequest& request,
           SegmentCertificationResult& result)
      : world_(world), request_(request), result_(result) {
    const scene::Scene& scene = world.scene();
    // Wrong sizes: motionBound's one error naming both, before qb - qa reads them.
    if (qa.size() != scene.totalDof() || qb.size() != scene.totalDof()) motionBound(scene, qa, qb);
    qa_ = qa;
    delta_ = qb - qa;
    q_.resize(qa.size());
  }

  /// The parts and their bounds (after the screen: a screened segment needs none).
  void makeParts() {
    const scene::Scene& scene = world_.scene();
    const double safety = request_.safety_distance.value_or(scene.safetyDistance());
    const MotionBoundResult bound = motionBound(scene, qa_, qa_ + delta_);
    const int n = scene.robotCount();
    const double padding = request_.padding;
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        parts_.push_back({Part::RobotRobot, bit(a) | bit(b), safety + 2.0 * padding,
                          bound.robot_pair_relative[static_cast<std::size_t>(a * n + b)]});
      }
    }
    for (int r = 0; r < n; ++r) {
      parts_.push_back({Part::Obstacle, bit(r), padding, bound.robot[static_cast<std::size_t>(r)]});
      parts_.push_back({Part::Self, bit(r), 2.0 * padding, bound.self[static_cast<std::size_t>(r)]});
    }
    for (Part& p : parts_) p.open.emplace_back(0.0, 1.0);
  }

  /// The screen before any distance query or bound: validity checks (~0.5 µs each against
  /// ~1.2 µs for a full distance query) of the segment's end, then of its middle. A planner
  /// extending towards a random state asks for many segments whose end is invalid, and a
  /// segment across a neighbour's place is often blocked in its middle; those are rejected
  /// here, before the parts (one per robot pair: 28 with 8 robots) take their turns. Every
  /// rejection is a real violation: contact, or robots closer than the scene's safety
  /// distance where the request keeps at least that distance (its limits are at or above the
  /// check's). Returns true (the result set to Blocked at that point) when one is invalid.
  bool screenBlocked() {
    const double scene_safety = world_.scene().safetyDistance();
    collision::CollisionRequest request;
    request.enforce_safety_distance = request_.safety_distance.value_or(scene_safety) >= scene_safety;
    for (const double s : {1.0, 0.5}) {
      q_ = qa_ + s * delta_;
      posed_s_ = s;
      ++result_.validity_checks;
      if (world_.collide(q_, request).valid()) continue;
      stopAt(result_, -1.0, s, 0.0);
      return true;
    }
    return false;
  }

  /// Covers the segment part by part into the result.
  void run() {
    for (bool any = true; any;) {
      any = false;
      for (Part& p : parts_) {
        if (p.open.empty()) continue;
        any = true;
        const auto [lo, hi] = p.open.front();
        p.open.pop_front();
        const double s = sharedPoint(lo, hi);
        const double need = std::max(s - lo, hi - s);
        const double rho = probe(p, s, need);
        if (rho < 0.0) {
          stopAt(result_, rho, s, 0.0);
          return;
        }
        if (s - rho > lo) p.open.emplace_back(lo, s - rho);
        if (s + rho < hi) p.open.emplace_back(s + rho, hi);
      }
    }
  }

  /// The probe point of the interval [lo, hi]: the dyadic fraction k / 2^j of least j in its
  /// middle half (the midpoint when that half is below 2^-53 wide). The parts' intervals
  /// differ, but while they are wider than the parts' radii their middle halves share such a
  /// point, so several parts query the same configuration one after another and the world
  /// poses the robots there once (posing is about a third of a query's cost). 0.5 first.
  static double sharedPoint(double lo, double hi) {
    constexpr double kScale = 9007199254740992.0;  // 2^53: the fractions k / 2^j, j <= 53, as integers
    const std::uint64_t a = static_cast<std::uint64_t>(std::ceil((lo + 0.25 * (hi - lo)) * kScale));
    const std::uint64_t b = static_cast<std::uint64_t>(std::floor((hi - 0.25 * (hi - lo)) * kScale));
    if (a >= b) return 0.5 * (lo + hi);
    // The first bit where a and b differ is 0 in a and 1 in b: every number of [a, b] has
    // their common bits above it, and the fewest bits below it has a itself when they are
    // all 0 there, else b cut below it.
    const int top = 63 - __builtin_clzll(a ^ b);
    const std::uint64_t below = (std::uint64_t{1} << top) - 1;
    const std::uint64_t k = (a & ((below << 1) | 1)) == 0 ? a : b & ~below;
    return static_cast<double>(k) / kScale;
  }

 private:
  struct Part {
    enum Kind { RobotRobot, Obstacle, Self } kind;
    std::uint64_t robots;  ///< the robot mask of its queries
    double limit;          ///< m_c [m]
    double bound;          ///< its distance's change bound over the whole segment [m per unit s]
    std::deque<std::pair<double, double>> open{};  ///< intervals still to certify, in bisection order
  };

  static std::uint64_t bit(int r) { return std::uint64_t{1} << r; }

  /// The part's distance at s; returns its certified radius around s (>= need covers the
  /// interval), -1 when blocked, -2 when the query budget is spent.
  double probe(const Part& p, double s, double need) {
    if (result_.distance_queries >= request_.max_distance_queries) return -2.0;
    if (s != posed_s_) {
      q_ = qa_ + s * delta_;
      posed_s_ = s;
    }
    collision::DistanceRequest dr;
    dr.robot_robot = p.kind == Part::RobotRobot;
    dr.obstacles = p.kind == Part::Obstacle;
    dr.self = p.kind == Part::Self;
    dr.robots = p.robots;
    // At or above the cap the distance certifies `need`: the world may stop early.
    dr.cap = p.limit + std::max(p.bound * need, request_.min_margin);
    const collision::DistanceResult d = world_.distance(q_, dr);
    ++result_.distance_queries;
    double distance = 0.0;
    switch (p.kind) {
      case Part::RobotRobot:
        distance = d.robot_robot.distance;
        result_.min_robot_distance = std::min(result_.min_robot_distance, distance);
        break;
      case Part::Obstacle:
        distance = d.obstacle.distance;
        result_.min_obstacle_distance = std::min(result_.min_obstacle_distance, distance);
        break;
      case Part::Self:
        distance = d.self.distance;
        result_.min_self_distance = std::min(result_.min_self_distance, distance);
        break;
    }
    return certifiedRadius(distance, p.limit, p.bound, request_.min_margin);
  }

  collision::CollisionWorld& world_;
  const SegmentCertificationRequest& request_;
  SegmentCertificationResult& result_;
  Eigen::VectorXd qa_, delta_, q_;
  double posed_s_ = -1.0;
  std::vector<Part> parts_;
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
  // A NaN or infinite joint value has no pose: the world would drop its pairs, not block them.
  const auto checkFinite = [](const Eigen::Ref<const Eigen::VectorXd>& q, const char* name) {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (!std::isfinite(q[i])) {
        throw Error(std::string("certifySegment: the segment's ") + name + " has a non-finite joint value at index " +
                    std::to_string(i) + " (" + formatValue(q[i]) + ")");
      }
    }
  };
  checkFinite(qa, "start qa");
  checkFinite(qb, "end qb");
  SegmentCertificationResult result;

  if (request.from_start) {
    Stepper stepper(world, qa, qb, request, result);
    double s = 0.0, last = 0.0;
    for (;;) {
      const double rho = stepper.probe(s, 1.0 - s);
      if (rho < 0.0) {
        stopAt(result, rho, s, last);
        return result;
      }
      if (rho >= 1.0 - s) break;
      last = s;
      s += rho;
    }
    return result;
  }

  Coverage coverage(world, qa, qb, request, result);
  if (coverage.screenBlocked()) return result;
  coverage.makeParts();
  coverage.run();
  return result;
}

}  // namespace multiarm::planning::certification
