#pragma once
/// @file
/// A named motion problem of a scene: every robot's start and goal and, optionally, the
/// thesis's lift-off and set-down knots with three segment durations (sec. 3.2, fig. 3.1).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "multiarm/scene/tip_path.hpp"

namespace multiarm::scene {

/// What one robot must do in a problem. Vectors have Robot::dof() entries [m or rad].
struct ArmTask {
  Eigen::VectorXd start;                    ///< initial position
  Eigen::VectorXd goal;                     ///< final position
  std::optional<Eigen::VectorXd> lift_off;  ///< departure knot after start (sec. 3.2 item 2)
  std::optional<Eigen::VectorXd> set_down;  ///< approach knot before goal (sec. 3.2 item 3)
  /// Durations of start→lift-off, lift-off→set-down, set-down→goal [s], all > 0.
  /// Only given together with both knots.
  std::optional<std::array<double, 3>> durations;
  /// Scene key `tip_path`: the motion given as tool waypoints (start and goal are then its ends;
  /// no lift-off, set-down or durations).
  std::optional<TipPath> tip_path;

  /// The knots in order: start, [lift_off, set_down,] goal.
  std::vector<Eigen::VectorXd> knots() const;
};

/// A named problem: one ArmTask per robot, in the scene's robot order.
struct Problem {
  std::string name;
  std::string description;    ///< free text from the scene file, may be empty
  std::vector<ArmTask> arms;  ///< arms[r] belongs to Scene::robots()[r]
  Eigen::VectorXd start;      ///< composite start (all robots' starts, concatenated)
  Eigen::VectorXd goal;       ///< composite goal
};

}  // namespace multiarm::scene
