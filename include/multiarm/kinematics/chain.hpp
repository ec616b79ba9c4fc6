#pragma once
/// @file
/// The immutable kinematic model of one serial arm, in the spatial-operator-algebra
/// form of thesis ch. 2: bodies k = 1..n with axis h_k, origin O_k and link vector
/// l_{k,k+1}; the three revolute joints of a wrist with coincident origins are one
/// spherical body with H_k = [I; 0] (eq. 2.13).

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

namespace multiarm::kinematics {

enum class JointType { Prismatic, Revolute, Spherical };

/// One SOA body k (a joint plus the link it moves). Vectors are in the chain's root
/// frame at the home configuration q = 0, as the thesis writes them (eqs. 2.14-2.17).
struct Joint {
  std::string name;  ///< URDF joint name (spherical: the first of its three revolutes)
  JointType type = JointType::Prismatic;
  int first_dof = 0;                                ///< index of this body's first coordinate in q
  int dof_count = 1;                                ///< 1, or 3 for a spherical body
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< h_k (unit); spherical: unused
  Eigen::Matrix3d spherical_axes =
      Eigen::Matrix3d::Identity();                         ///< spherical: the three revolute axes as columns, in order
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        ///< O_k [m]
  Eigen::Vector3d link_to_next = Eigen::Vector3d::Zero();  ///< l_{k,k+1}, or l_{n,t} for the last body [m]
};

/// One actuated URDF joint (one coordinate of q), in kinematic order. This is what the
/// fast path walks: frame_i(q) = frame_{i-1}(q) * parent_offset * motion(local_axis, q_i),
/// where frame_{-1} is the root and motion is a translation (prismatic) or Rodrigues'
/// rotation (revolute, eq. 2.24). Fixed joints in between are folded into parent_offset.
struct DofJoint {
  std::string name;  ///< URDF joint name
  bool prismatic = false;
  int body = 0;  ///< index into Chain::joints() of the SOA body it belongs to
  Eigen::Isometry3d parent_offset = Eigen::Isometry3d::Identity();  ///< joint frame in the previous joint's child frame
  Eigen::Vector3d local_axis = Eigen::Vector3d::UnitZ();            ///< unit axis in the joint frame
  /// Precomputed for the hot path: 0/1/2 when local_axis is ±x/±y/±z (then axis_sign is ±1),
  /// -1 for a general axis; whether parent_offset rotates at all.
  int axis_index = -1;
  double axis_sign = 1.0;
  bool offset_rotates = true;
  /// A revolute joint about a coordinate axis: its motion is a sine and cosine of
  /// axis_sign * q (the angles forwardKinematicsJointFrames' sin_q / cos_q hold, in q order).
  bool turnsAboutCoordinateAxis() const noexcept { return !prismatic && axis_index >= 0; }
};

/// A URDF link on the chain, posed rigidly by the nearest body at or above it.
struct ChainLink {
  std::string name;
  int body = -1;  ///< index into joints() of the body that moves it; -1: fixed to the root
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  ///< link frame in that body's frame at q = 0
  /// Exact attachment: index (into q / Chain::dofJoints()) of the actuated joint whose child
  /// frame carries the link rigidly, -1: the root. Differs from the body's last coordinate only
  /// for the links between the three revolutes of a spherical wrist.
  int dof = -1;
  Eigen::Isometry3d dof_offset = Eigen::Isometry3d::Identity();  ///< link frame in that joint's child frame
  bool dof_offset_rotates = true;  ///< dof_offset has a non-identity rotation (hot-path shortcut)
};

/// The largest URDF document a Chain reads [bytes]: far above any real robot description
/// (meshes live in their own files), far below what would exhaust memory.
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;

/// Immutable serial chain from a root link to a tip link of a URDF.
/// Build once; all per-query results live in the result structs of the free functions.
class Chain {
 public:
  /// Parses a URDF file (urdfdom). Empty root/tip: the URDF root and its single leaf.
  /// Fixed joints are folded into offsets; three consecutive revolute joints with coincident
  /// origins and independent axes become one spherical body (eq. 2.13). Position limits of
  /// continuous joints are ±inf; a missing or zero velocity limit is +inf.
  /// @throws multiarm::Error naming the file and the link or joint on any problem: an empty
  ///         document or a directory, more than kMaxUrdfBytes, a kinematic cycle (a link that is
  ///         its own parent or the child of two joints), a <mimic> joint on the chain, a negative
  ///         velocity limit.
  static Chain fromUrdfFile(const std::string& path, const std::string& root_link = "",
                            const std::string& tip_link = "");
  /// Same, from URDF text; source_name is used in error messages.
  static Chain fromUrdfString(const std::string& xml, const std::string& source_name, const std::string& root_link = "",
                              const std::string& tip_link = "");

  int dof() const { return static_cast<int>(joint_names_.size()); }
  int bodyCount() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<ChainLink>& links() const { return links_; }
  /// The dof() actuated joints in q order (the fast-path model).
  const std::vector<DofJoint>& dofJoints() const { return dof_joints_; }
  /// Index into links() of a link name, -1 if the link is not on the chain.
  int linkIndex(const std::string& link_name) const;
  /// URDF names of the dof() actuated joints, in q order.
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const Eigen::VectorXd& lowerLimits() const { return lower_; }        ///< [m or rad]
  const Eigen::VectorXd& upperLimits() const { return upper_; }        ///< [m or rad]
  const Eigen::VectorXd& velocityLimits() const { return velocity_; }  ///< [m/s or rad/s]
  const std::string& rootLink() const { return root_link_; }
  const std::string& tipLink() const { return tip_link_; }
  /// Tip frame in the last body's frame at q = 0 (its translation is l_{n,t}).
  const Eigen::Isometry3d& tipOffset() const { return tip_offset_; }
  const std::string& source() const { return source_; }

 private:
  Chain() = default;
  std::vector<Joint> joints_;
  std::vector<ChainLink> links_;
  std::vector<DofJoint> dof_joints_;
  std::vector<std::string> joint_names_;
  Eigen::VectorXd lower_, upper_, velocity_;
  std::string root_link_, tip_link_, source_;
  Eigen::Isometry3d tip_offset_ = Eigen::Isometry3d::Identity();
  friend class ChainBuilder;
};

/// Number of URDF documents the calling thread has parsed so far (every Chain::fromUrdf* call
/// and every scene load parse through one function). Lets tests prove that loading a scene
/// parses each URDF file once.
long urdfParseCount();

}  // namespace multiarm::kinematics
