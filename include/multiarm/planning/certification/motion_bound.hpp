#pragma once
/// @file
/// An upper bound on how far any point of any collision link can move when the joints move
/// along a straight joint-space segment: the Lipschitz constant of the minimum distance
/// function r = min ||p_a - p_b|| (thesis eq. 4.3) along the segment. It is what makes a
/// distance-stepping collision check certified: if the distance at s is d and the bound per
/// unit of s is M, nothing on [s - (d - m)/M, s + (d - m)/M] comes closer than m.
///
/// The bound for one robot, for a segment q(s) = q_a + s (q_b - q_a), s ∈ [0, 1], follows the
/// chain model frame_i = frame_{i-1} · parent_offset_i · motion(axis_i, q_i):
/// - a prismatic joint i moves every point after it by exactly |Δq_i| (unit axis);
/// - a revolute joint i moves a point p after it by at most |Δq_i| · |p - a_i|, a_i the joint's
///   origin on its axis (|ω × r| <= |ω| |r|). The lever arm |p - a_i| of a point of link L is
///   bounded by the triangle inequality along the chain from joint i to L:
///   Σ_{j=i+1..dof(L)} (|parent_offset_j| + [j prismatic] max_s |q_j(s)|) + |dof_offset_L| + ρ_L,
///   with ρ_L the radius of the sphere about L's frame origin containing L's collision shapes;
/// - leading prismatic joints along distinct axes of one frame (a gantry's x, y, z, with
///   nothing revolute above them) translate every point by Σ Δq_i u_i, u_i orthonormal, so
///   they count together as (Σ Δq_i²)^½ instead of Σ |Δq_i|;
/// - summed over the joints above L (the displacement is the integral of the point's speed,
///   each joint's share bounded separately), maximised over the robot's collision links.
/// Robot–robot distances change at most by the sum of both robots' bounds, robot–obstacle
/// distances by the robot's bound, and the distance of two links of one robot by the
/// relative motion of the pair (joints above both that are prismatic do not count).

#include <Eigen/Core>
#include <vector>

#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::certification {

/// Bounds for one straight composite segment. All in metres per whole segment (s from 0 to 1);
/// for a sub-interval of length Δs multiply by Δs.
struct MotionBoundResult {
  /// Per robot: largest displacement of any point of its collision links [m].
  std::vector<double> robot;
  /// Per robot: largest change of the distance between two of its own non-allowed links [m]
  /// (0 for a robot without such pairs).
  std::vector<double> self;
  /// Largest change of any robot–robot distance: max over pairs a < b of robot[a] + robot[b]
  /// (0 with fewer than two robots) [m].
  double robot_robot = 0.0;
  /// The same with the robots' leading prismatic translations taken as vectors (see
  /// robotRobotMotionBound()) [m]: at most robot_robot, far less where the robots translate
  /// alike. From motionBoundForDelta(), which knows no directions, equal to robot_robot.
  double robot_robot_relative = 0.0;
  /// Per pair of robots: entry a · robotCount + b (a != b, symmetric; 0 on the diagonal) is
  /// that pair's share of robot_robot_relative (min of the relative bound and the sum
  /// robot[a] + robot[b]) [m]: the bound of the distance between links of robots a and b alone.
  std::vector<double> robot_pair_relative;
  /// Largest change of any robot–obstacle distance: max of robot[] [m].
  double obstacle = 0.0;
  /// Largest change of any same-robot link distance: max of self[] [m].
  double self_max = 0.0;
};

/// Radius of the sphere about the frame origin of robot link @p link (index into Robot::links)
/// that contains all of its collision shapes [m]: max over shapes of |origin| + boundingRadius.
double linkOriginRadius(const scene::Robot& robot, int link);

/// Largest displacement of any point of robot @p robot's collision links [m] when its joints
/// move by @p abs_delta (|Δq| per joint, robot.dof() entries), with @p prismatic_extent the
/// largest |q_j| any prismatic joint takes on the motion (used for the lever arms of revolute
/// joints above a prismatic one; ignored for the other joints). Does not allocate.
double robotDisplacementBound(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& abs_delta,
                              const Eigen::Ref<const Eigen::VectorXd>& prismatic_extent) noexcept;

/// Largest change of the distance between two non-allowed links of robot @p robot (index into
/// scene.robots()) [m] when its joints move by @p abs_delta (robot.dof() entries), prismatic
/// extents as robotDisplacementBound() (0 for a robot without such pairs): the entry
/// MotionBoundResult::self holds, for any joint step. Like robotDisplacementBound() it is a
/// maximum of functions linear in @p abs_delta, so b(x + y) <= b(x) + b(y) and b(k x) = k b(x), k >= 0.
double robotSelfDisplacementBound(const scene::Scene& scene, int robot,
                                  const Eigen::Ref<const Eigen::VectorXd>& abs_delta,
                                  const Eigen::Ref<const Eigen::VectorXd>& prismatic_extent);

/// Same for the straight segment from @p qa to @p qb (robot vectors, robot.dof() entries).
/// @throws multiarm::Error on a wrong size.
double robotMotionBound(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& qa,
                        const Eigen::Ref<const Eigen::VectorXd>& qb);

/// Same for a joint step |Δq| = @p abs_delta anywhere within the joint limits (prismatic
/// extents from the position limits). Use it for a per-robot delta without endpoints, e.g. a
/// velocity bound times a time step. @throws multiarm::Error on a wrong size.
double robotMotionBoundForDelta(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& abs_delta);

/// All bounds of the straight composite segment from @p qa to @p qb (Scene::totalDof() entries).
/// Tighter than the per-delta functions: a revolute joint moves the link it carries directly
/// by |Δq| times the link's largest distance from the joint's axis (0.21 m instead of 0.55 m
/// for a gantry's antenna under its wrist's yaw joint), and the lever arms of the joints above
/// start from the link's largest distance from that joint's origin (boxes by their corners)
/// instead of |dof_offset| + linkOriginRadius(); two revolute joints turning about orthogonal
/// axes through one point (a wrist's roll and pitch) count as (Δ_a² + Δ_b²)^½ instead of
/// |Δ_a| + |Δ_b|. @throws multiarm::Error on a wrong size.
MotionBoundResult motionBound(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& qa,
                              const Eigen::Ref<const Eigen::VectorXd>& qb);

/// Largest change of any robot–robot distance along the straight composite segment from @p qa
/// to @p qb [m], with the leading prismatic translations taken as vectors: for links La, Lb of
/// robots a != b, |D_a,La - D_b,Lb| + R_a,La + R_b,Lb, D the world-frame translation by the
/// leading orthogonal prismatic joints that move the link and R the bound of what its other
/// joints add. At most motionBound().robot_robot, and far less where the robots move alike (or
/// at right angles: √2 instead of 2 for equal speeds). @throws multiarm::Error on a wrong size.
double robotRobotMotionBound(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& qa,
                             const Eigen::Ref<const Eigen::VectorXd>& qb);

/// All bounds for per-joint steps |Δq| = @p abs_delta (composite, Scene::totalDof() entries)
/// anywhere within the joint limits. @throws multiarm::Error on a wrong size.
MotionBoundResult motionBoundForDelta(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& abs_delta);

}  // namespace multiarm::planning::certification
