#pragma once
/// @file
/// Internal to the collision module: the per-thread workspace of a CollisionWorld and the
/// helpers its two query sources (collision_world.cpp, world_distance.cpp) share.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "box_batch.hpp"
#include "model_data.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "shape_pair.hpp"

namespace multiarm::collision {

struct CollisionWorld::Workspace {
  // Per robot, at the last q that posed it: its actuated joints' child frames (all that posing
  // reads; linkPose/tipPose derive theirs from them) and that q (a query at the same joint
  // values leaves the robot's shapes as they are).
  std::vector<std::vector<Eigen::Isometry3d>> joint_frames;
  std::vector<Eigen::VectorXd> posed_q;
  std::vector<char> has_posed_q;                           // posed_q holds the robot's last posing
  std::vector<char> repose;                                // pose(): the robots it poses anew
  std::vector<double> angles, sin_q, cos_q;                // pose(): the joints about a coordinate axis
  std::vector<int> angle_first;                            // pose(): each robot's first entry in them
  std::vector<std::vector<Eigen::Isometry3d>> link_world;  // [robot][link], filled by linkPose
  std::vector<Eigen::Isometry3d> tip_world;                // per robot, filled by tipPose
  std::vector<Eigen::Isometry3d> pose;                     // per body, world
  std::vector<Eigen::Vector3d> aabb_half;                  // per body, world-axis half extents
  std::vector<Eigen::Vector3d> robot_min, robot_max;       // per robot, AABB of all its bodies
  detail::BodyColumns columns;                             // the same, in columns for the SIMD passes
  std::vector<int> active;                                 // a query's rows (RowSet indices)
  detail::LaneResults lanes;                               // the SIMD pass's per-lane results
  std::vector<int> robot_active;                           // collide: the robot-robot rows and
  detail::LaneResults robot_lanes;                         // their results, kept for the safety distance
  detail::FclScratch fcl;

  /// Sizes every buffer for the model (no query allocates afterwards).
  void reserve(const detail::ModelData& m);
  detail::PosedBody posed(const detail::ModelData& m, int k) const {
    return detail::PosedBody{m.bodies[k], pose[k], aabb_half[k]};
  }
};

namespace detail {

/// True when robot r takes part in a query with this robot mask.
inline bool inMask(std::uint64_t mask, int r) { return ((mask >> r) & 1u) != 0; }

/// True when the boxes [lo_a, hi_a] and [lo_b, hi_b] are farther than margin apart along some axis.
inline bool separatedAabb(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a, const Eigen::Vector3d& lo_b,
                          const Eigen::Vector3d& hi_b, double margin) {
  return ((lo_a.array() - hi_b.array()) > margin).any() || ((lo_b.array() - hi_a.array()) > margin).any();
}

/// The rows of the groups the mask keeps whose robots' AABBs (and the obstacle's, and for two
/// robots the row's link's) come within margin (+inf: every row of the groups the mask keeps), in
/// the model's order.
void activeRows(const CollisionWorld::Workspace& w, const std::vector<Group>& groups, const RowSet& set,
                std::uint64_t mask, double margin, std::vector<int>& active);

/// Pair k of a row as (i, j) body indices, in the model's pair order.
inline void rowPair(const Row& row, int k, int& i, int& j) {
  i = row.fixed_is_a ? row.fixed : row.start + k;
  j = row.fixed_is_a ? row.start + k : row.fixed;
}

}  // namespace detail
}  // namespace multiarm::collision
