#pragma once
/// @file
/// Collision queries on a scene's CollisionModel: a composite joint vector poses every shape
/// (kinematics::forwardKinematicsJointFrames per robot, then each robot's base pose; a robot at the
/// joint values it was last posed at is left as it is), then collide (with the
/// first colliding pair named) or minimum distance (robot–robot, robot–self and robot–obstacle
/// separately, with the pair and nearest points; the thesis's minimum distance function
/// r = min ||p_a - p_b||, eq. 4.3). Queries are request/result structs.
///
/// Broad phase: groups of pairs (two robots, a robot and an obstacle) are tested with the robots'
/// AABBs; the pairs left go through one SIMD pass (box_batch) giving each a lower bound from
/// the bounding spheres and world AABBs of its two shapes.
///
/// Narrow phase: the box-box pairs left (all of the shipped scenes) go through one SIMD pass of
/// the 15-axis separating-axis test (FCL's boxBox2 decision), with an early exit once the face
/// axes separate a whole vector of pairs; a pair of axis-aligned boxes of constant orientation
/// (carriages, masts, walls) is decided by its AABBs. Distances: the separating-axis gaps are
/// lower bounds, pairs are measured in increasing lower bound, exactly (box_distance: the
/// separating-axis lower bound met by a vertex-box or edge-edge pair), and skipped once the
/// bound reaches the best distance found (branch and bound). Pairs with a cylinder or a sphere
/// go to FCL.

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "multiarm/collision/collision_model.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::collision {

/// Options of a collision query.
struct CollisionRequest {
  /// Also report a pair of links of different robots closer than Scene::safetyDistance()
  /// as a violation (CollisionResult::safety_violation); the query then is "is this state valid".
  bool enforce_safety_distance = true;
  /// Check pairs of links of the same robot (minus the allowed ones).
  bool self_collision = true;
  /// Check robot links against obstacles.
  bool obstacles = true;
  /// Check links of different robots against each other.
  bool robot_robot = true;
  /// Robots taking part, one bit per robot index (bit r = robot r). Pairs involving a robot whose bit is clear
  /// are skipped (its self pairs, its obstacle pairs, and robot–robot pairs with it), and such a robot is not
  /// posed: its joint values are ignored (they may be anything, even NaN). Default: all robots.
  std::uint64_t robots = ~std::uint64_t{0};
};

/// Result of a collision query. Pairs are (robot link, robot link) or (robot link, obstacle).
struct CollisionResult {
  bool in_collision = false;  ///< some non-allowed pair touches or penetrates
  /// Some pair of links of different robots is closer than the safety distance (or touches).
  /// Only set when CollisionRequest::enforce_safety_distance.
  bool safety_violation = false;
  /// The first offending pair found (contact if in_collision, else the safety violation);
  /// both refs are invalid (robot == obstacle == -1) when the state is free.
  BodyRef first_a, first_b;
  /// Scalar exact shape-pair tests made (FCL or the box routines; the pairs the SIMD pass decides
  /// are not counted; statistics).
  int narrow_phase_checks = 0;

  /// True when nothing the request asked for was violated.
  bool valid() const { return !in_collision && !safety_violation; }
};

/// Options of a minimum-distance query.
struct DistanceRequest {
  bool robot_robot = true;  ///< between links of different robots
  bool self = true;         ///< between non-allowed links of the same robot
  bool obstacles = true;    ///< between robot links and obstacles
  /// Distances at or above this cap need not be exact: the query may then report any
  /// lower bound >= cap (and exact == false). Lower it to save FCL calls [m].
  double cap = std::numeric_limits<double>::infinity();
  /// Robots taking part, one bit per robot index (bit r = robot r). Pairs involving a robot whose bit is clear
  /// are skipped (its self pairs, its obstacle pairs, and robot–robot pairs with it), and such a robot is not
  /// posed: its joint values are ignored (they may be anything, even NaN). Default: all robots.
  std::uint64_t robots = ~std::uint64_t{0};
};

/// One minimum-distance figure: the closest pair and its nearest points (eq. 4.3).
struct PairDistance {
  /// Minimum distance [m]; 0 when the pair is in contact or penetrating; +inf when there was
  /// no pair to measure (e.g. robot_robot with one robot).
  double distance = std::numeric_limits<double>::infinity();
  BodyRef a, b;  ///< the closest pair (invalid when none)
  /// Nearest point on a, world frame [m]. In contact (distance 0) point_a == point_b, a point
  /// near the contact (for two boxes: b's point nearest to a's centre).
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< nearest point on b, world frame [m]
  bool exact = true;  ///< false when distance is only a lower bound >= DistanceRequest::cap
};

/// Result of a minimum-distance query.
struct DistanceResult {
  PairDistance robot_robot;  ///< min over links of different robots
  PairDistance self;         ///< min over non-allowed link pairs of one robot
  PairDistance obstacle;     ///< min over robot links vs obstacles
  int narrow_phase_checks = 0;
  /// min of the three [m].
  double minimum() const;
};

/// The query object of a collision model (the "Data" of Pinocchio's Model/Data split): the
/// posed world of one thread. It holds a shared, immutable CollisionModel (geometry, pairs) and
/// its own workspace (kinematics results, shape poses, the SIMD batches, FCL buffers).
///
/// Thread safety: queries mutate the workspace, so one CollisionWorld must not be queried from
/// two threads at once; make one per thread from the same model (or copy one: a copy shares the
/// model and gets its own workspace). The hot-path queries do not allocate.
/// The Scene must outlive the model.
class CollisionWorld {
 public:
  /// A query object of a model built once and shared. @throws multiarm::Error on a null model.
  explicit CollisionWorld(std::shared_ptr<const CollisionModel> model);
  /// Convenience: builds a model of the scene and a query object of it (the model is built each
  /// time: to share one, build it with CollisionModel::build and pass it instead).
  /// @throws multiarm::Error when the scene has more than 64 robots (the request masks are 64 bits).
  explicit CollisionWorld(const scene::Scene& scene);
  CollisionWorld(const CollisionWorld& other);
  CollisionWorld& operator=(const CollisionWorld& other);
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  ~CollisionWorld();

  const scene::Scene& scene() const { return model_->scene(); }
  /// The model this world queries (share it with further worlds of the same scene).
  const std::shared_ptr<const CollisionModel>& model() const { return model_; }

  /// Poses the world at composite joint vector q (Scene::totalDof() entries) and checks it.
  /// @throws multiarm::Error when q has the wrong size (checked before any work).
  CollisionResult collide(const Eigen::Ref<const Eigen::VectorXd>& q, const CollisionRequest& request = {});
  /// Poses the world at q and measures the minimum distances. @throws multiarm::Error on a wrong size.
  DistanceResult distance(const Eigen::Ref<const Eigen::VectorXd>& q, const DistanceRequest& request = {});

  /// World pose of a robot link frame (Robot::links()[link]) at the last posed q (after
  /// collide/distance/setConfiguration; a query whose robot mask excludes the robot leaves its
  /// pose at the last q that posed it). The reference stays valid until the next query.
  const Eigen::Isometry3d& linkPose(int robot, int link) const;
  /// World pose of a robot's tip at the last posed q; valid until the next query.
  const Eigen::Isometry3d& tipPose(int robot) const;
  /// World pose of collision shape `shape` (RobotLink::shapes[shape]) of a robot link, as the
  /// queries use it, at the last q that posed the robot; valid until the next query.
  /// @throws multiarm::Error on an index out of range.
  const Eigen::Isometry3d& shapePose(int robot, int link, int shape) const;
  /// Poses the world at q without querying (for linkPose/tipPose). @throws multiarm::Error on a wrong size.
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q);

  /// CollisionModel::linkOriginRadius: with the largest lever arm of the joints above it, this
  /// bounds how far any point of the link moves per unit joint motion [m].
  double linkOriginRadius(int robot, int link) const { return model_->linkOriginRadius(robot, link); }

  /// "robot/link" or the obstacle name; "" for an invalid ref.
  std::string bodyName(const BodyRef& body) const { return model_->bodyName(body); }

  /// Number of candidate (non-allowed) pairs of each kind, for statistics.
  int robotRobotPairCount() const { return model_->robotRobotPairCount(); }
  int selfPairCount() const { return model_->selfPairCount(); }
  int obstaclePairCount() const { return model_->obstaclePairCount(); }

  struct Workspace;  // mutable: kinematics results, poses, bounds, batches (internal)

 private:
  void pose(const Eigen::Ref<const Eigen::VectorXd>& q, std::uint64_t robots);
  void checkSize(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  std::shared_ptr<const CollisionModel> model_;
  std::unique_ptr<Workspace> work_;
};

}  // namespace multiarm::collision
