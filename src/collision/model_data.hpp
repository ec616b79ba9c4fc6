#pragma once
/// @file
/// Internal to the collision module: what a CollisionModel holds (bodies, pairs, posing data),
/// read by CollisionWorld's queries. Immutable once CollisionModel's constructor has filled it.

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "box_batch.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::collision::detail {

/// One collision shape: an element of a robot link, or an obstacle.
struct Body {
  scene::BodyRef ref;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  scene::ShapeKind kind = scene::ShapeKind::Box;
  double radius = 0.0;                             // bounding sphere about the shape centre [m]
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // half extents in the shape frame [m]
  // A box whose world orientation never changes and is axis-aligned (a gantry's carriage and
  // mast, the pool's walls): its world AABB is the box itself, so AABB tests are exact for a
  // pair of such boxes, and against any other box it is the box of rotation I and half extents
  // rest_aabb_half (the separating-axis kernels take it so).
  bool aligned_box = false;
  // Posing (robot bodies): the actuated joint whose child frame (one of the frames of
  // kinematics::forwardKinematicsJointFrames) carries the shape (-1: the robot's root; the pose
  // then is constant) and the shape's frame in that joint's child frame.
  int attach_dof = -1;
  Eigen::Matrix3d attach_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d attach_t = Eigen::Vector3d::Zero();
  bool attach_rotates = false;
  // Only prismatic joints above (the gantry's prefix, a pure translation): the world rotation
  // and AABB are constant (rest_pose, rest_aabb_half) and the world centre is
  // base_r * dof_frame.translation() + fixed_offset.
  bool fixed_rotation = false;
  Eigen::Vector3d fixed_offset = Eigen::Vector3d::Zero();
  // World pose and AABB half extents at the model's rest configuration: for obstacles, shapes on
  // a robot's root and fixed-rotation shapes (rotation) these never change.
  Eigen::Isometry3d rest_pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d rest_aabb_half = Eigen::Vector3d::Zero();
};

/// A candidate pair: indices into ModelData::bodies (i < j; j is the obstacle of obstacle pairs).
struct Pair {
  int i, j;
};

/// The pairs between one robot and another robot (or one obstacle, or itself), tested as a group
/// against the robots' AABBs first.
struct Group {
  int robot = -1;
  int other_robot = -1;  // robot-robot groups
  int other_body = -1;   // robot-obstacle groups: the obstacle's body index
  std::vector<Pair> pairs;
  int row_begin = 0, row_end = 0;  // its pairs as rows [row_begin, row_end) of the category's RowSet
};

/// Per robot: what posing needs beyond the kinematic chain.
struct RobotPosing {
  Eigen::Matrix3d base_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d base_t = Eigen::Vector3d::Zero();
  int first_body = 0;  // index into bodies of the robot's first shape
  int body_count = 0;
};

struct ModelData {
  std::vector<Body> bodies;  // robots' shapes (robot by robot, link by link), then obstacles
  int robot_bodies = 0;      // bodies [0, robot_bodies) belong to robots
  std::vector<Pair> robot_pairs, self_pairs, obstacle_pairs;      // flat lists
  std::vector<Group> robot_groups, obstacle_groups, self_groups;  // the same pairs grouped
  RowSet robot_rows, obstacle_rows, self_rows;                    // the same pairs as SIMD rows
  std::vector<RobotPosing> posing;                                // per robot
  std::vector<std::vector<double>> link_origin_radius;            // [robot][link]
  std::vector<std::vector<int>> link_first_body;                  // [robot][link]: its first shape
  Eigen::VectorXd rest_q;      // rest configuration: the middle of the limits (0 where infinite)
  std::size_t max_pairs = 0;   // largest pair list (workspace buffers are reserved to it)
  std::size_t max_groups = 0;  // largest group list
  std::size_t max_rows = 0;    // largest RowSet: rows
  std::size_t max_lanes = 0;   // largest RowSet: lanes
};

}  // namespace multiarm::collision::detail
