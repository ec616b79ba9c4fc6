#pragma once
/// @file
/// One acquisition line of a survey as joint trajectories (issue #16): each antenna's Cartesian
/// straight line (thesis sec. 3.3.1, trajectory::CartesianPath), level and pointing down with
/// its home heading, followed through the kinematics by resolved rate (θ̇ = J⁻¹ V, eqs. 5.3–5.5,
/// trajectory::cartesianToJoint) from a pose solved by the same resolved-rate steps. On a
/// gantry (prismatic axes, then a held wrist) the joints followed along a straight tool line
/// are an affine function of the distance travelled s — the integration confirms it to 1e-9 —
/// so the line's joint motion is q(t) = q_a + (q_b − q_a) s(t)/L with one time law s(t) shared
/// by both antennas, and its polynomials are exact:
///  - continuous: a run-in from rest to `speed` (s̈ = 6v τ(T−τ)/T³, C2 at both ends), constant
///    speed over every station, a run-out back to rest; the run-in time T is the shortest the
///    joints' acceleration and jerk limits allow (95 %), so every station is passed at full speed;
///  - step: rest `dwell` at each station (the trigger in its middle), rest-to-rest quintic moves
///    between stations, as short as the joints' velocity, acceleration and jerk limits (95 %)
///    and `speed` (when given) allow.

#include <Eigen/Core>
#include <vector>

#include "multiarm/planning/survey/survey_stations.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::planning::survey {

/// Share of the joint limits the acquisition lines plan to (the rest is margin) [-].
inline constexpr double kSurveyLimitShare = 0.95;

/// The motion of one acquisition line.
struct AcquisitionLine {
  /// One per robot of the scene (scene order), on [0, duration], at rest at both ends; robots
  /// not in the survey hold their `reference` positions.
  trajectory::RobotTrajectories trajectories;
  std::vector<double> trigger_times;  ///< one per station, from the line's start [s]
  Eigen::VectorXd start, end;         ///< composite joint vectors at both ends
  double duration = 0.0;              ///< [s]
  double run_in = 0.0;                ///< continuous: run-in (= run-out) distance of each antenna [m]; step: 0
};

/// The tool pose the survey holds for @p robot: level (its z axis vertical, so the antenna
/// points straight down) with the heading the tool has at @p home (robot's joints) [world].
Eigen::Matrix3d surveyToolOrientation(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& home);

/// Joints that put @p robot's tool at @p position with @p orientation (world frame), by
/// resolved-rate steps (θ̇ = J⁻¹ V with V the pose error, eq. 5.3) from @p seed; false when
/// they do not converge to 1e-9 m / rad or leave the joint limits (then @p q is where it ended).
bool solveToolPose(const scene::Robot& robot, const Eigen::Vector3d& position, const Eigen::Matrix3d& orientation,
                   const Eigen::Ref<const Eigen::VectorXd>& seed, Eigen::VectorXd& q);

/// The joint motion of @p line of @p survey (see the file comment); @p reference is a
/// composite joint vector (the survey's home): the IK seeds, and where other robots stay.
/// @throws multiarm::Error naming the survey's file and key (`lines` / `offsets` / `midpoint`
/// with the first station, or the run-in, an antenna cannot reach or that is not over the
/// surface; `speed` with the joint that cannot give it) and the value.
AcquisitionLine acquisitionLine(const scene::Scene& scene, const scene::Survey& survey, const SurveyLine& line,
                                const Eigen::Ref<const Eigen::VectorXd>& reference);

}  // namespace multiarm::planning::survey
