#pragma once
/// @file
/// A scene: robots placed in a world frame, static obstacles, allowed collision pairs,
/// the robot–robot safety distance and named problems, loaded strictly from YAML.
/// The format is documented in README.md, section "Scenes".

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "multiarm/scene/problem.hpp"
#include "multiarm/scene/robot.hpp"
#include "multiarm/scene/shape.hpp"
#include "multiarm/scene/survey.hpp"

namespace multiarm::scene {

/// A named static obstacle, posed in the world frame.
struct Obstacle {
  std::string name;
  Shape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< shape frame in the world frame
};

/// One end of an allowed collision pair: a robot's link (robot >= 0, link indexes
/// Robot::links) or an obstacle (robot == -1, obstacle indexes Scene::obstacles()).
struct BodyRef {
  int robot = -1;
  int link = -1;
  int obstacle = -1;
  bool isRobot() const { return robot >= 0; }
  friend bool operator==(const BodyRef& a, const BodyRef& b) {
    return a.robot == b.robot && a.link == b.link && a.obstacle == b.obstacle;
  }
};

/// A pair of bodies whose contact is never reported (like an SRDF `disable_collisions`).
struct AllowedPair {
  BodyRef a, b;
  std::string reason;  ///< "adjacent" for the default pairs, "scene" for allowed_collisions entries
};

/// Immutable scene. Build with fromFile / fromString; every lookup is const.
///
/// Loading is strict: an unknown key, a missing key or file, a wrong vector length, a NaN or
/// infinite number, a negative or zero size, a limit outside the URDF's, a start/goal/knot
/// outside the joint limits each throw multiarm::Error whose message names the file, the key
/// path (e.g. `problems[2].goal.receiver[4]`) and the value.
///
/// Self collision: within one robot, links that are consecutive among the links carrying
/// collision geometry (walking the chain root to tip) are allowed to touch by default (the
/// gantry's mast slides through its carriage); set `allow_adjacent_links: false` on a robot to
/// check them too. All other pairs — other links of the same robot, links of different robots,
/// links against obstacles — are checked unless listed in `allowed_collisions`.
class Scene {
 public:
  /// Loads a scene file; URDF paths are resolved against the file's folder.
  static Scene fromFile(const std::string& path);
  /// Loads scene YAML text; source_name is used in messages, base_dir resolves URDF paths.
  static Scene fromString(const std::string& yaml, const std::string& source_name, const std::string& base_dir);

  const std::string& name() const { return name_; }
  /// The file it was loaded from (or the source_name given to fromString).
  const std::string& source() const { return source_; }
  const std::vector<Robot>& robots() const { return robots_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const std::vector<Problem>& problems() const { return problems_; }
  /// The scene's `surveys:` (survey.hpp), in file order; empty when it has none.
  const std::vector<Survey>& surveys() const { return surveys_; }
  /// Default pairs (adjacent links) first, then the scene's allowed_collisions.
  const std::vector<AllowedPair>& allowedPairs() const { return allowed_; }
  /// Minimum distance robots of different arms must keep from each other [m], >= 0.
  double safetyDistance() const { return safety_distance_; }
  /// `reactive: {trigger_distance: D}`: the reactive rule's minimum distance (thesis sec. 4.3) [m],
  /// at least the safety distance; 0 when the scene does not set it (reactive.hpp's default applies).
  double reactiveTriggerDistance() const { return reactive_trigger_distance_; }

  int robotCount() const { return static_cast<int>(robots_.size()); }
  /// Sum of all robots' dof(): the size of a composite joint vector.
  int totalDof() const { return total_dof_; }
  /// Index of a robot by name, -1 if none.
  int robotIndex(const std::string& robot_name) const;
  /// Index of a problem by name, -1 if none.
  int problemIndex(const std::string& problem_name) const;
  /// Index of an obstacle by name, -1 if none.
  int obstacleIndex(const std::string& obstacle_name) const;
  /// Index of a survey by name, -1 if none.
  int surveyIndex(const std::string& survey_name) const;
  /// The named survey. @throws multiarm::Error naming the scene file and the unknown name.
  const Survey& survey(const std::string& survey_name) const;
  /// The named problem. @throws multiarm::Error naming the scene file and the unknown name.
  const Problem& problem(const std::string& problem_name) const;
  /// Robot r's coordinates in a composite vector (totalDof() entries): entries
  /// [robots()[r].offset, robots()[r].offset + robots()[r].dof()).
  Eigen::Ref<const Eigen::VectorXd> slice(const Eigen::Ref<const Eigen::VectorXd>& composite, int r) const {
    return composite.segment(robots_[r].offset, robots_[r].dof());
  }
  /// Concatenates per-robot vectors (one per robot, in order) into a composite vector.
  /// @throws multiarm::Error on a wrong count or length.
  Eigen::VectorXd compose(const std::vector<Eigen::VectorXd>& per_robot) const;
  /// Composite lower / upper position limits and velocity / acceleration limits.
  Eigen::VectorXd compositeLower() const;
  Eigen::VectorXd compositeUpper() const;
  Eigen::VectorXd compositeVelocity() const;
  Eigen::VectorXd compositeAcceleration() const;
  /// True if the pair (in either order) is allowed to touch.
  bool isAllowed(const BodyRef& a, const BodyRef& b) const;
  /// "robot/link" for a robot link, the obstacle's name for an obstacle.
  std::string bodyName(const BodyRef& body) const;

  /// The same world with only the robots @p robots (scene indices, in that order; the new
  /// scene's robot k is this scene's robots[k]): all obstacles, the allowed pairs among what is
  /// kept (robot indices renumbered), the safety distance, and every problem restricted to those
  /// robots' arms. With one robot it is "that arm against the static scene only" — how a
  /// single-arm plan around the obstacles is made before the robots are coordinated.
  /// @throws multiarm::Error on an empty list, an index out of range or a repeated index.
  Scene withRobots(const std::vector<int>& robots) const;

 private:
  Scene() = default;
  friend class SceneLoader;
  std::string name_, source_;
  std::vector<Robot> robots_;
  std::vector<Obstacle> obstacles_;
  std::vector<Problem> problems_;
  std::vector<Survey> surveys_;  ///< not kept by withRobots() (a survey needs its two robots)
  std::vector<AllowedPair> allowed_;
  double safety_distance_ = 0.0;
  double reactive_trigger_distance_ = 0.0;
  int total_dof_ = 0;
};

}  // namespace multiarm::scene
