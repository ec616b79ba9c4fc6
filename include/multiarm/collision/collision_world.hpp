#pragma once
/// @file
/// The FCL collision world of a scene: one FCL shape for every collision shape of every
/// robot link and every obstacle, posed from a composite joint vector through
/// kinematics::forwardKinematics and each robot's base pose. Queries are request/result
/// structs: collide (with the first colliding pair named) and minimum distance
/// (robot–robot, robot–self and robot–obstacle separately, with the pair and nearest
/// points; the thesis's minimum distance function r = min ||p_a - p_b||, eq. 4.3).
///
/// Broad phase: every candidate pair is first tested with the bounding spheres of its two
/// shapes, then with their world axis-aligned boxes; only pairs these cannot decide go to the
/// narrow phase. For distances the same bounds are lower bounds, pairs are visited in increasing
/// lower bound and skipped once the bound exceeds the best distance found (branch and bound).
///
/// Narrow phase: box-box pairs (all of the shipped scenes) are decided exactly without FCL —
/// the separating-axis test for contact (FCL's boxBox2 decision) and a certified closed-form
/// distance (separating-axis lower bound met by a vertex-box or edge-edge pair); a box against an
/// axis-aligned box (the pool's walls and sand, a gantry's carriage and mast) whose AABB lies
/// within it on two axes is decided from the AABBs alone. Pairs with a cylinder or a sphere go
/// to FCL. Joint frames are posed by a world-frame copy of kinematics::forwardKinematics's
/// recursion with the prismatic prefix of each chain precomputed.

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "multiarm/scene/scene.hpp"

namespace multiarm::collision {

using scene::BodyRef;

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
  int narrow_phase_checks = 0;  ///< exact shape-pair tests made (FCL or the box-box routines; statistics)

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

/// The collision world of one scene (real state: FCL geometry and the posed transforms).
///
/// Thread safety: queries mutate internal workspaces (poses, FK results, pair buffers), so
/// one CollisionWorld must not be queried from two threads at once. Copying is cheap (the
/// FCL geometry is shared, immutable) and gives an independent workspace: use one copy per
/// thread (e.g. one per OMPL validity checker). The hot-path queries do not allocate.
/// The Scene must outlive the world.
class CollisionWorld {
 public:
  /// Builds the FCL geometry and pair lists of the scene.
  /// @throws multiarm::Error when the scene has more than 64 robots (the request masks are 64 bits).
  explicit CollisionWorld(const scene::Scene& scene);
  CollisionWorld(const CollisionWorld& other);
  CollisionWorld& operator=(const CollisionWorld& other);
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  ~CollisionWorld();

  const scene::Scene& scene() const { return *scene_; }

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

  /// Radius of the smallest sphere about the link frame's origin containing all of the link's
  /// collision shapes (Robot::links()[link]) [m]. With the largest lever arm of the joints
  /// above it, this bounds how far any point of the link moves per unit joint motion.
  double linkOriginRadius(int robot, int link) const;

  /// "robot/link" or the obstacle name; "" for an invalid ref.
  std::string bodyName(const BodyRef& body) const;

  /// Number of candidate (non-allowed) pairs of each kind, for statistics.
  int robotRobotPairCount() const;
  int selfPairCount() const;
  int obstaclePairCount() const;

 private:
  struct Geometry;   // immutable: FCL shapes, pair lists (shared between copies)
  struct Workspace;  // mutable: FK results, poses, bounds, FCL result buffers
  void pose(const Eigen::Ref<const Eigen::VectorXd>& q, std::uint64_t robots);
  void updateKinematics(int robot) const;
  bool intersects(int body_a, int body_b) const;
  double pairDistance(int body_a, int body_b, double lower_bound, Eigen::Vector3d& point_a, Eigen::Vector3d& point_b,
                      int& narrow_checks) const;
  void checkSize(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  void reserve();
  const scene::Scene* scene_ = nullptr;
  std::shared_ptr<const Geometry> geometry_;
  std::unique_ptr<Workspace> work_;
};

/// Collision models (CollisionWorld geometry built from a scene; copies share it and are not
/// counted) built so far on the calling thread; planning reports the difference over a call.
long collisionModelsBuilt();

}  // namespace multiarm::collision
