#pragma once
/// @file
/// Each robot's fixed path, the common input of every strategy (time adjustment coordinates
/// these paths in time; path modification and the reactive baseline start from them).
///
/// By default a robot's path is its problem knots joined by the chosen profile
/// (profiledTrajectories, profiled_paths.hpp). That path is then certified in continuous time
/// against the static scene only — the robot alone with the obstacles, in the plan's collision
/// model of the whole scene with the other robots outside the query masks (they are the
/// coordination's business). When it hits an obstacle (or
/// the robot itself), the robot gets a single-arm OMPL plan against the static scene instead:
/// the profiled path's samples where it is free, a certified detour (options.planner, the
/// certified motion validator) across each stretch where it is not (modifyPath in the robot's
/// own joint space, so only the colliding stretch changes), smoothed through the waypoints
/// with rests at the detour's corners and certified again (smoothAndCertify). A robot whose
/// path only needed this is "static-detour" in the result; the others keep their profiled
/// path.
///
/// A knot (start, lift-off, set-down, goal) that itself touches an obstacle cannot be planned
/// around: the result says which robot, which knot and which bodies, and the caller reports
/// no_solution (as `multiarm check` reports such a state).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/outcome.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::scene {
class Scene;
struct Problem;
}  // namespace multiarm::scene

namespace multiarm::collision {
class CollisionWorld;
}

namespace multiarm::planning::fixed_paths {

/// How a robot's fixed path was made.
enum class FixedPathKind {
  Profiled,      ///< the knots joined by the requested profile
  RestAtKnots,   ///< the profile left the joint limits or the rest: quintic rest-to-rest legs (profiledTrajectories)
  StaticDetour,  ///< the profiled path hit the static scene: a single-arm OMPL plan replaced the colliding stretch
  TipPath,       ///< the problem's tip_path, followed through resolved rate (scene/tip_path.hpp); never replanned
};

/// "profiled", "rest-at-knots", "static-detour", "tip-path".
const char* toString(FixedPathKind kind);

/// Options of fixedPaths().
struct FixedPathsRequest {
  trajectory::ProfileType profile = types::kDefaultProfile;  ///< PlanOptions' default (one constant)
  std::string planner = "RRTConnect";  ///< OMPL planner of the single-arm detours (plannerNames())
  /// Wall-clock budget of one robot's detour [s].
  double detour_time_limit_s = 1.0;
  std::uint32_t seed = 1;  ///< OMPL seed of the detours (OmplSeedScope)
  /// Certification of the profiled paths and of the detours against the static scene.
  types::CertificationSettings certification;
  /// The planning call's deadline (PlanContext::deadline()): past it the fixed paths give up
  /// (GaveUp, the reason says so); it also bounds the detours and their certification.
  types::Deadline deadline;
};

/// The request plan() strategies use: @p options' profile, planner, seed and certification,
/// and a share of its time limit (a quarter, split between the robots).
FixedPathsRequest fixedPathsRequest(const types::PlanOptions& options, int robot_count);

/// One robot's fixed path.
struct FixedPath {
  FixedPath(std::string robot_name, trajectory::JointTrajectory path)
      : robot(std::move(robot_name)), trajectory(std::move(path)) {}

  std::string robot;                       ///< the robot's name
  trajectory::JointTrajectory trajectory;  ///< starts at t = 0, at rest at both ends
  FixedPathKind kind = FixedPathKind::Profiled;
  /// RestAtKnots: why the requested profile could not be used (profiledTrajectory()).
  std::string fallback_reason;
  /// StaticDetour: what the profiled path hit and when ("loader/gripper runs into press at
  /// t = 4.33 s").
  std::string static_hit;
  int planner_calls = 0;          ///< OMPL planner runs of the detour
  int smoothing_refinements = 0;  ///< midpoints smoothAndCertify() inserted into the detour
};

/// Result of fixedPaths().
struct FixedPathsResult {
  /// Done: every robot has a fixed path free of the static scene (proved by certification;
  /// when the request's certification is disabled, profiled paths are taken as they are).
  /// Impossible: a knot itself is in collision with the static scene, or breaks the robot's
  /// tool orientation tolerances (tool_orientation.hpp) (no plan can exist).
  /// GaveUp: the detour planner found nothing within its budget, or the deadline passed.
  types::Outcome outcome = types::Outcome::GaveUp;
  bool ok() const { return outcome == types::Outcome::Done; }
  std::string reason;            ///< why not ok: robot, knot or stretch, bodies
  std::vector<FixedPath> paths;  ///< one per robot, scene order (filled when ok)
  long distance_queries = 0;     ///< distance queries of the static certification and detours

  /// paths[r].trajectory for every robot.
  trajectory::RobotTrajectories trajectories() const;
  /// "" when every path is the profiled one, else e.g. "static detour for loader (loader/gripper
  /// runs into press at t = 4.33 s on the 434 path); rest-at-knots paths for unloader (...)".
  std::string note(trajectory::ProfileType profile) const;
  /// The requested profile's name when every robot's path is that profile; "rest-at-knots" when
  /// every robot rests at its knots; else e.g. "434 (rest-at-knots for receiver)" or "434 (static
  /// detour for loader)" (the profiled path hit the static scene and was replanned there).
  std::string profileUsed(trajectory::ProfileType profile) const;
  /// "" when no robot rests at its knots, else "robot: reason" per such robot, "; "-separated.
  std::string profileFallbackReason() const;
};

/// Fixed paths of @p problem's robots (see the file comment), certified against the static scene
/// in @p world, the collision model of the whole scene (world.scene()), each robot alone in it
/// (CertificationSettings::robots); a one-robot model is built only for a robot whose detour
/// must be planned. Only the world's workspace is modified.
/// @throws multiarm::Error when the problem does not match the scene or the planner name is unknown.
FixedPathsResult fixedPaths(collision::CollisionWorld& world, const scene::Problem& problem,
                            const FixedPathsRequest& request);
/// The same with a collision model of @p scene built for the call.
FixedPathsResult fixedPaths(const scene::Scene& scene, const scene::Problem& problem, const FixedPathsRequest& request);

}  // namespace multiarm::planning::fixed_paths
