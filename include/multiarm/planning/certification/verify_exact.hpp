#pragma once
/// @file
/// Verification of exact trajectories (one JointTrajectory per robot, e.g. the piecewise
/// polynomials a plan file carries, io::PlanFile::exact): what `multiarm check --trajectory`
/// runs when the file has them (issue #19, defect 20). The checks of verifyTrajectories(), each
/// proved on the polynomials instead of inferred from samples:
/// - position, velocity, acceleration (and jerk) limits: exact extrema of every segment
///   (polynomial roots), not samples;
/// - continuity: position, velocity and acceleration at every interior knot
///   (continuityViolation()), and every robot at rest where its trajectory starts after the
///   first or ends before the last;
/// - endpoints: the positions at each trajectory's start and end time;
/// - collision: certifyTrajectories() (certification.hpp), the continuous-time certificate
///   `plan` issued, on the same polynomials;
/// - tool orientation: checkToolOrientation() every 1 ms;
/// - samples_match (when samples are given): each sample is the polynomials' value at its time.

#include <vector>

#include "multiarm/planning/certification/verify_trajectories.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::planning::certification {

/// Verifies @p trajectories (one per robot of @p scene, scene order, the robot's joint order).
/// @p check_jerk: also the jerk limits (plans of the time-optimal profile enforce them).
/// @p samples: the file's samples of the same plan (scene order), or null.
/// @throws multiarm::Error on a wrong robot count or joint count, or settings.problem not a
/// problem of the scene.
TrajectoryVerification verifyExactTrajectories(const scene::Scene& scene,
                                               const trajectory::RobotTrajectories& trajectories,
                                               const VerificationSettings& settings = {}, bool check_jerk = false,
                                               const std::vector<SampledTrajectory>* samples = nullptr);

}  // namespace multiarm::planning::certification
