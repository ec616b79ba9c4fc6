#pragma once
/// @file
/// One arm of a scene: its URDF chain, base placement, limits and link collision geometry.

#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/scene/shape.hpp"

namespace multiarm::scene {

/// One `<collision>` element of a URDF link.
struct CollisionShape {
  Shape shape;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame (URDF `<origin>`)
};

/// A chain link that carries collision geometry.
struct RobotLink {
  std::string name;                    ///< URDF link name
  int chain_link = -1;                 ///< index into Chain::links() (and ForwardKinematicsResult::link_poses)
  std::vector<CollisionShape> shapes;  ///< one per URDF `<collision>` element, at least one
};

/// A link drawn (URDF `<visual>`) but deliberately left out of the collision model, as the
/// scene declares it under `robots[i].visual_only`. Certificates list it as not checked.
struct VisualOnlyLink {
  std::string link;    ///< URDF link name
  std::string reason;  ///< why it cannot touch anything (non-empty)
};

/// An arm placed in the world. Immutable once the scene is loaded.
///
/// Joint vectors of this robot are in Chain::jointNames() order (dof() entries) and in SI
/// units: metres for prismatic joints, radians for revolute ones.
struct Robot {
  explicit Robot(kinematics::Chain chain_in) : chain(std::move(chain_in)) {}

  std::string name;       ///< unique within the scene
  std::string urdf_path;  ///< absolute or as resolved against the scene file's folder
  kinematics::Chain chain;
  /// Pose of the chain's root frame in the world frame (scene `base: {xyz, rpy}`).
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  /// Position limits [m or rad]: the URDF's, or narrower ones from the scene's `position_limits`.
  Eigen::VectorXd lower, upper;
  /// Velocity limits [m/s or rad/s]: the URDF's `<limit velocity>` unless the scene overrides them.
  Eigen::VectorXd velocity;
  /// Acceleration limits [m/s² or rad/s²]: URDF has none, so the scene must give them.
  Eigen::VectorXd acceleration;
  /// Jerk limits [m/s³ or rad/s³]: scene `jerk_limits`, default acceleration / kDefaultJerkTime.
  /// Enforced (and certified) by the time-optimal profile; the thesis polynomials report them only.
  Eigen::VectorXd jerk;
  /// Largest tilt of the tool's z axis from the world's z axis [rad] (scene
  /// `tool_orientation_tolerance_deg`); infinity: not constrained.
  double tool_tilt_tolerance = std::numeric_limits<double>::infinity();
  /// Largest turn of the tool about the vertical from its heading at the start [rad] (scene
  /// `tool_yaw_tolerance_deg`); infinity: not constrained.
  double tool_yaw_tolerance = std::numeric_limits<double>::infinity();
  /// Links that carry collision geometry, in chain order (root to tip).
  std::vector<RobotLink> links;
  /// Links with visual but no collision geometry, declared by the scene (URDF link order);
  /// any other such link is a load error.
  std::vector<VisualOnlyLink> visual_only;
  /// Index of this robot's first coordinate in the scene's composite joint vector.
  int offset = 0;

  int dof() const { return chain.dof(); }
  const std::vector<std::string>& jointNames() const { return chain.jointNames(); }
  /// Index into `links` of a link name, -1 when that link has no collision geometry.
  int linkIndex(const std::string& link_name) const;
};

}  // namespace multiarm::scene
