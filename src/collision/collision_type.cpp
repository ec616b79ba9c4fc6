#include "multiarm/collision/collision_type.hpp"

#include <algorithm>
#include <cmath>

#include "multiarm/core/error.hpp"

namespace multiarm::collision {

const char* toString(CollisionType type) {
  switch (type) {
    case CollisionType::None:
      return "none";
    case CollisionType::Acute:
      return "acute";
    case CollisionType::Obtuse:
      return "obtuse";
    case CollisionType::Perpendicular:
      return "perpendicular";
    case CollisionType::SanDiego:
      return "san-diego";
    case CollisionType::HeadOn:
      return "head-on";
  }
  return "?";
}

bool timeAdjustable(CollisionType type) { return type != CollisionType::SanDiego && type != CollisionType::HeadOn; }

namespace {

/// Unit direction of motion around sample k: the chord over the smallest symmetric window
/// longer than min_travel, else the whole path's chord; zero if the tip never moves.
Eigen::Vector3d directionAt(const std::vector<Eigen::Vector3d>& path, int k, double min_travel) {
  const int n = static_cast<int>(path.size());
  for (int w = 1; w < n; ++w) {
    const int lo = std::max(0, k - w);
    const int hi = std::min(n - 1, k + w);
    const Eigen::Vector3d chord = path[hi] - path[lo];
    if (chord.norm() > min_travel) return chord.normalized();
    if (lo == 0 && hi == n - 1) break;
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace

CollisionTypeResult classifyCollision(const std::vector<Eigen::Vector3d>& tip_a,
                                      const std::vector<Eigen::Vector3d>& tip_b, int first_collision_sample,
                                      const CollisionTypeRequest& request) {
  if (tip_a.size() != tip_b.size() || tip_a.size() < 2) {
    throw Error("classifyCollision: the two tip paths need the same number (>= 2) of samples, got " +
                std::to_string(tip_a.size()) + " and " + std::to_string(tip_b.size()));
  }
  if (first_collision_sample < -1 || first_collision_sample >= static_cast<int>(tip_a.size())) {
    throw Error("classifyCollision: collision sample " + std::to_string(first_collision_sample) + " is not in [-1, " +
                std::to_string(tip_a.size() - 1) + "]");
  }
  CollisionTypeResult r;
  if (first_collision_sample < 0) return r;
  r.sample = first_collision_sample;
  r.direction_a = directionAt(tip_a, first_collision_sample, request.min_travel);
  r.direction_b = directionAt(tip_b, first_collision_sample, request.min_travel);
  constexpr double kPi = 3.14159265358979323846;
  if (r.direction_a.isZero() || r.direction_b.isZero()) {
    // One robot stands on the other's path: it is the front object with speed zero (type 4).
    r.type = CollisionType::SanDiego;
    r.angle = 0.0;
  } else {
    r.angle = std::acos(std::clamp(r.direction_a.dot(r.direction_b), -1.0, 1.0));
    if (r.angle <= request.parallel_tolerance) {
      r.type = CollisionType::SanDiego;
    } else if (r.angle >= kPi - request.parallel_tolerance) {
      r.type = CollisionType::HeadOn;
    } else if (std::abs(r.angle - 0.5 * kPi) <= request.perpendicular_tolerance) {
      r.type = CollisionType::Perpendicular;
    } else if (r.angle < 0.5 * kPi) {
      r.type = CollisionType::Acute;
    } else {
      r.type = CollisionType::Obtuse;
    }
  }
  r.time_adjustable = timeAdjustable(r.type);
  return r;
}

}  // namespace multiarm::collision
