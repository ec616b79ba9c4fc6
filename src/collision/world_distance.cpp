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
///    (spheres and AABBs, the face axes for box pairs that may matter) and an upper bound on the
///    minimum (the least distance between the centres of a pair, as a shape contains its centre,
///    or the exact distance of two aligned boxes), and keeps the pairs that may be the minimum
///    (box_batch.hpp's candidateRows).
/// 2. The pairs left below the cap are measured exactly in increasing lower bound while it is
///    below the best distance found (branch and bound); if the least bound at or above the cap
///    is still below the best, it is reported instead, as a lower bound (exact == false).
void minimum(const ModelData& m, CollisionWorld::Workspace& w, const std::vector<Group>& groups,
             const detail::RowSet& set, std::uint64_t mask, double cap, PairDistance& out, int& narrow_checks) {
  detail::activeRows(w, groups, set, mask, kInf, w.active);
  if (w.active.empty()) return;
  const int rows = static_cast<int>(w.active.size());
  detail::candidateRows(w.columns, set, w.active.data(), rows, cap, w.lanes);
  auto pairOf = [&](std::int64_t id, int& i, int& j) {
    const detail::Row& row = set.rows[w.active[id / detail::kLaneIdStride]];
    detail::rowPair(row, static_cast<int>(id % detail::kLaneIdStride), i, j);
  };
  double* bounds = w.lanes.candidate_bound.data();
  const int n = w.lanes.candidates;
  double best = kInf;
  while (true) {
    int k = -1;
    double bound = kInf;
    for (int c = 0; c < n; ++c) {
      if (bounds[c] < bound) {
        bound = bounds[c];
        k = c;
      }
    }
    if (k < 0 || bound >= best) break;  // no pair left can be nearer than the best
    bounds[k] = kInf;
    int i, j;
    pairOf(w.lanes.candidate_id[k], i, j);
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
  if (w.lanes.floor < best) {
    // Nothing measured below the cap beats this bound: report it as a lower bound >= cap.
    int i, j;
    pairOf(w.lanes.floor_id, i, j);
    out.distance = w.lanes.floor;
    out.exact = false;
    out.a = m.bodies[i].ref;
    out.b = m.bodies[j].ref;
    out.point_a = w.pose[i].translation();
    out.point_b = w.pose[j].translation();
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
