// CollisionWorld::distance: minimum distances by branch and bound over SIMD lower bounds.
#include <algorithm>
#include <cmath>
#include <limits>

#include "multiarm/collision/collision_world.hpp"
#include "world_workspace.hpp"

namespace multiarm::collision {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::Group;
using detail::ModelData;

/// The minimum over one category of pairs (robot-robot, self or obstacle) into out.
/// 1. One SIMD pass over the rows of the groups the mask keeps gives every pair a lower bound
///    (spheres and AABBs) and an upper bound on the minimum (the least distance between the
///    centres of a pair, as a shape contains its centre, or the exact distance of two aligned
///    boxes). Pairs whose bound exceeds it cannot be the minimum. A second pass tightens the
///    bounds of the box pairs below it (and below the cap) by their 15 separating axes.
/// 2. The pairs left are measured exactly in increasing lower bound while it is below the best
///    distance found and the cap (branch and bound).
void minimum(const ModelData& m, CollisionWorld::Workspace& w, const std::vector<Group>& groups,
             const detail::RowSet& set, std::uint64_t mask, double cap, PairDistance& out, int& narrow_checks) {
  detail::activeRows(w, groups, set, mask, kInf, w.active);
  if (w.active.empty()) return;
  const int rows = static_cast<int>(w.active.size());
  const double upper = detail::boundRows(w.columns, set, w.active.data(), rows, w.lanes);
  // Only pairs below the upper bound (and the cap) can be the minimum: their separating axes.
  detail::refineRows(w.columns, set, w.active.data(), rows, std::min(upper, cap), w.lanes);
  w.candidates.clear();
  for (const int r : w.active) {
    const detail::Row& row = set.rows[r];
    for (int k = 0; k < row.count; ++k) {
      const double bound = w.lanes.value[row.lanes + k];
      if (!(bound <= upper)) continue;  // not a candidate, or farther than some pair surely is
      int i, j;
      detail::rowPair(row, k, i, j);
      w.candidates.push_back({bound, i, j});
    }
  }
  double best = kInf;
  while (true) {
    int k = -1;
    double bound = kInf;
    for (int c = 0; c < static_cast<int>(w.candidates.size()); ++c) {
      if (w.candidates[c].bound < bound) {
        bound = w.candidates[c].bound;
        k = c;
      }
    }
    if (k < 0 || bound >= best) break;  // no pair left can be nearer than the best
    const int i = w.candidates[k].i, j = w.candidates[k].j;
    if (bound >= cap) {
      // Nothing measured below the cap beats this bound: report it as a lower bound >= cap.
      out.distance = bound;
      out.exact = false;
      out.a = m.bodies[i].ref;
      out.b = m.bodies[j].ref;
      out.point_a = w.pose[i].translation();
      out.point_b = w.pose[j].translation();
      return;
    }
    w.candidates[k].bound = kInf;
    Eigen::Vector3d pa, pb;
    const double d = detail::shapeDistance(w.posed(m, i), w.posed(m, j), bound, pa, pb, narrow_checks, w.fcl);
    if (d < best) {
      best = d;
      out.distance = d;
      out.exact = true;
      out.a = m.bodies[i].ref;
      out.b = m.bodies[j].ref;
      out.point_a = pa;
      out.point_b = pb;
    }
    if (best <= 0.0) return;
  }
}

}  // namespace

DistanceResult CollisionWorld::distance(const Eigen::Ref<const Eigen::VectorXd>& q, const DistanceRequest& request) {
  checkSize(q);
  pose(q, request.robots);
  const ModelData& m = model_->data();
  DistanceResult result;
  if (request.robot_robot) {
    minimum(m, *work_, m.robot_groups, m.robot_rows, request.robots, request.cap, result.robot_robot,
            result.narrow_phase_checks);
  }
  if (request.self) {
    minimum(m, *work_, m.self_groups, m.self_rows, request.robots, request.cap, result.self,
            result.narrow_phase_checks);
  }
  if (request.obstacles) {
    minimum(m, *work_, m.obstacle_groups, m.obstacle_rows, request.robots, request.cap, result.obstacle,
            result.narrow_phase_checks);
  }
  return result;
}

double DistanceResult::minimum() const { return std::min({robot_robot.distance, self.distance, obstacle.distance}); }

}  // namespace multiarm::collision
