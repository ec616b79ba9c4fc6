#include "multiarm/scene/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

#include "kinematics/urdf_model.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/urdf_pose.hpp"
#include "multiarm/scene/motion_horizon.hpp"
#include "multiarm/scene/yaml_guard.hpp"
#include "multiarm/trajectory/time_optimal.hpp"
#include "problem_loader.hpp"
#include "survey_loader.hpp"
#include "yaml_reader.hpp"

namespace multiarm::scene {

namespace {

constexpr double kLimitTolerance = 1e-9;  // joint values this far outside a limit still count as inside

}  // namespace

/// Strict YAML → Scene conversion. Every message is "<file>: <key path>: <what> (line N)".
class SceneLoader : public YamlReader {
 public:
  SceneLoader(std::string source, std::string base_dir)
      : YamlReader(std::move(source)), base_dir_(std::move(base_dir)) {}

  Scene load(const std::string& text) {
    checkYaml(text, source_);  // size, duplicate keys, depth, node count: before the tree is built
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw Error(source_ + ": malformed YAML: " + e.what());
    }
    if (!root.IsMap()) throw Error(source_ + ": the scene must be a YAML map at the top level");
    checkKeys(root, "",
              {"name", "description", "units", "safety_distance", "reactive", "robots", "obstacles",
               "allowed_collisions", "problems", "surveys"});
    Scene scene;
    scene.source_ = source_;
    scene.name_ = root["name"] ? str(root["name"], "name") : std::filesystem::path(source_).stem().string();
    if (root["description"]) str(root["description"], "description");
    const std::string units = str(require(root, "", "units"), "units");
    if (units != "SI") fail("units", "must be SI (metres, radians, seconds)", quote(units), root["units"]);
    scene.safety_distance_ = root["safety_distance"] ? nonNegative(root["safety_distance"], "safety_distance") : 0.0;
    if (const YAML::Node reactive = root["reactive"]) {
      checkKeys(reactive, "reactive", {"trigger_distance"});
      const YAML::Node trigger = require(reactive, "reactive", "trigger_distance");
      scene.reactive_trigger_distance_ = nonNegative(trigger, "reactive.trigger_distance");
      if (scene.reactive_trigger_distance_ < scene.safety_distance_)
        fail("reactive.trigger_distance", "must be at least the safety distance " + formatValue(scene.safety_distance_),
             formatValue(scene.reactive_trigger_distance_), trigger);
    }

    const YAML::Node robots = require(root, "", "robots");
    if (!robots.IsSequence() || robots.size() == 0) fail("robots", "must be a non-empty list of robots", "", robots);
    for (size_t i = 0; i < robots.size(); ++i) {
      scene.robots_.push_back(loadRobot(robots[i], "robots[" + std::to_string(i) + "]"));
      Robot& r = scene.robots_.back();
      for (size_t j = 0; j + 1 < scene.robots_.size(); ++j) {
        if (scene.robots_[j].name == r.name)
          fail("robots[" + std::to_string(i) + "].name", "duplicate robot name", quote(r.name), robots[i]["name"]);
      }
      r.offset = scene.total_dof_;
      scene.total_dof_ += r.dof();
    }
    if (const YAML::Node obstacles = root["obstacles"]) {
      if (!obstacles.IsSequence()) fail("obstacles", "must be a list", "", obstacles);
      for (size_t i = 0; i < obstacles.size(); ++i) {
        const std::string path = "obstacles[" + std::to_string(i) + "]";
        scene.obstacles_.push_back(loadObstacle(obstacles[i], path));
        const std::string& n = scene.obstacles_.back().name;
        if (scene.robotIndex(n) >= 0 || std::count_if(scene.obstacles_.begin(), scene.obstacles_.end(),
                                                      [&](const Obstacle& o) { return o.name == n; }) > 1) {
          fail(path + ".name", "duplicate name (obstacle and robot names must all differ)", quote(n),
               obstacles[i]["name"]);
        }
      }
    }
    // Default allowed pairs: consecutive collision links of each robot (see Scene docs).
    for (int r = 0; r < scene.robotCount(); ++r) {
      if (!allow_adjacent_[r]) continue;
      for (int l = 0; l + 1 < static_cast<int>(scene.robots_[r].links.size()); ++l) {
        scene.allowed_.push_back(AllowedPair{BodyRef{r, l, -1}, BodyRef{r, l + 1, -1}, "adjacent"});
      }
    }
    if (const YAML::Node allowed = root["allowed_collisions"]) {
      if (!allowed.IsSequence()) fail("allowed_collisions", "must be a list of [body, body] pairs", "", allowed);
      for (size_t i = 0; i < allowed.size(); ++i) {
        const std::string path = "allowed_collisions[" + std::to_string(i) + "]";
        const YAML::Node pair = allowed[i];
        if (!pair.IsSequence() || pair.size() != 2)
          fail(path, "must be a pair [body, body] of \"robot/link\" or obstacle names", "", pair);
        const BodyRef a = body(scene, pair[0], path + "[0]");
        const BodyRef b = body(scene, pair[1], path + "[1]");
        if (!a.isRobot() && !b.isRobot()) fail(path, "two obstacles are never checked against each other", "", pair);
        if (a == b) fail(path, "a body paired with itself", "", pair);
        scene.allowed_.push_back(AllowedPair{a, b, "scene"});
      }
    }
    if (const YAML::Node problems = root["problems"]) {
      if (!problems.IsSequence()) fail("problems", "must be a list", "", problems);
      for (size_t i = 0; i < problems.size(); ++i) {
        const std::string path = "problems[" + std::to_string(i) + "]";
        scene.problems_.push_back(loadProblem(*this, scene, problems[i], path));
        if (scene.problemIndex(scene.problems_.back().name) != static_cast<int>(i)) {
          fail(path + ".name", "duplicate problem name", quote(scene.problems_.back().name), problems[i]["name"]);
        }
      }
    }
    if (const YAML::Node surveys = root["surveys"]) scene.surveys_ = loadSurveys(scene, surveys, source_);
    checkMotionHorizon(scene);  // limits so small that a problem outlasts the horizon are bad input
    return scene;
  }

 private:
  std::string base_dir_;
  std::vector<bool> allow_adjacent_;
  /// Each URDF file is read and parsed once per scene load, however many robots use it; the
  /// chain and the link geometry are both built from that one model.
  std::map<std::string, urdf::ModelInterfaceSharedPtr> urdf_models_;

  std::string resolve(const std::string& relative) const {
    const std::filesystem::path p(relative);
    if (p.is_absolute() || base_dir_.empty()) return p.lexically_normal().string();
    return (std::filesystem::path(base_dir_) / p).lexically_normal().string();
  }

  Shape urdfShape(const urdf::Geometry& g, const std::string& where) const {
    Shape s;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        s.kind = ShapeKind::Box;
        s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        if (!(s.size.minCoeff() > 0.0) || !s.size.allFinite()) {
          throw Error(where + ": box size must be positive (value: " + formatValue(s.size.minCoeff()) + ")");
        }
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        s.kind = ShapeKind::Cylinder;
        s.radius = c.radius;
        s.length = c.length;
        if (!(s.radius > 0.0) || !(s.length > 0.0) || !std::isfinite(s.radius) || !std::isfinite(s.length)) {
          throw Error(where + ": cylinder radius and length must be positive (value: " + formatValue(s.radius) + ", " +
                      formatValue(s.length) + ")");
        }
        break;
      }
      case urdf::Geometry::SPHERE: {
        s.kind = ShapeKind::Sphere;
        s.radius = static_cast<const urdf::Sphere&>(g).radius;
        if (!(s.radius > 0.0) || !std::isfinite(s.radius)) {
          throw Error(where + ": sphere radius must be positive (value: " + formatValue(s.radius) + ")");
        }
        break;
      }
      default:
        throw Error(where + ": only box, cylinder and sphere collision geometry is supported (not meshes)");
    }
    return s;
  }

  Robot loadRobot(const YAML::Node& n, const std::string& path) {
    checkKeys(n, path,
              {"name", "urdf", "root_link", "tip_link", "base", "position_limits", "velocity_limits",
               "acceleration_limits", "jerk_limits", "tool_orientation_tolerance_deg", "tool_yaw_tolerance_deg",
               "allow_adjacent_links", "visual_only"});
    const std::string name = str(require(n, path, "name"), path + ".name");
    if (name.empty() || name.find('/') != std::string::npos) {
      fail(path + ".name", "must be non-empty and contain no '/'", quote(name), n["name"]);
    }
    const std::string urdf_rel = str(require(n, path, "urdf"), path + ".urdf");
    const std::string urdf_path = resolve(urdf_rel);
    urdf::ModelInterfaceSharedPtr& model = urdf_models_[urdf_path];
    if (!model) {
      std::ifstream in(urdf_path);
      if (!in) fail(path + ".urdf", "cannot read URDF file " + quote(urdf_path), quote(urdf_rel), n["urdf"]);
      std::ostringstream text;
      text << in.rdbuf();
      try {
        model = kinematics::detail::parseUrdf(text.str(), urdf_path);
      } catch (const Error& e) {
        fail(path + ".urdf", e.what(), "");
      }
    }
    const std::string root_link = n["root_link"] ? str(n["root_link"], path + ".root_link") : "";
    const std::string tip_link = n["tip_link"] ? str(n["tip_link"], path + ".tip_link") : "";
    kinematics::Chain chain = [&] {
      try {
        return kinematics::detail::chainFromModel(*model, urdf_path, root_link, tip_link);
      } catch (const Error& e) {
        fail(path + ".urdf", e.what(), "");
      }
    }();
    Robot robot(std::move(chain));
    robot.name = name;
    robot.urdf_path = urdf_path;
    const int dof = robot.dof();
    if (n["base"]) robot.base = pose(n["base"], path + ".base");

    robot.lower = robot.chain.lowerLimits();
    robot.upper = robot.chain.upperLimits();
    if (const YAML::Node lim = n["position_limits"]) {
      const std::string lp = path + ".position_limits";
      checkKeys(lim, lp, {"lower", "upper"});
      if (lim["lower"]) robot.lower = vector(lim["lower"], lp + ".lower", dof);
      if (lim["upper"]) robot.upper = vector(lim["upper"], lp + ".upper", dof);
      for (int j = 0; j < dof; ++j) {
        const std::string jn = robot.jointNames()[j];
        if (robot.lower[j] < robot.chain.lowerLimits()[j] - kLimitTolerance) {
          fail(lp + ".lower[" + std::to_string(j) + "]",
               "may only narrow the URDF limit " + formatValue(robot.chain.lowerLimits()[j]) + " of joint " + quote(jn),
               formatValue(robot.lower[j]), lim["lower"]);
        }
        if (robot.upper[j] > robot.chain.upperLimits()[j] + kLimitTolerance) {
          fail(lp + ".upper[" + std::to_string(j) + "]",
               "may only narrow the URDF limit " + formatValue(robot.chain.upperLimits()[j]) + " of joint " + quote(jn),
               formatValue(robot.upper[j]), lim["upper"]);
        }
        if (!(robot.lower[j] <= robot.upper[j])) {
          fail(lp, "lower limit above upper limit for joint " + quote(jn),
               formatValue(robot.lower[j]) + " > " + formatValue(robot.upper[j]), lim);
        }
      }
    }
    for (int j = 0; j < dof; ++j) {
      if (!std::isfinite(robot.lower[j]) || !std::isfinite(robot.upper[j])) {
        fail(path + ".position_limits",
             "joint " + quote(robot.jointNames()[j]) + " has no finite URDF position limits; give them here", "", n);
      }
    }
    robot.velocity = robot.chain.velocityLimits();
    if (n["velocity_limits"]) robot.velocity = perJoint(n["velocity_limits"], path + ".velocity_limits", dof);
    for (int j = 0; j < dof; ++j) {
      if (!std::isfinite(robot.velocity[j])) {
        fail(path + ".velocity_limits",
             "joint " + quote(robot.jointNames()[j]) + " has no URDF velocity limit; give one here", "", n);
      }
    }
    // URDF has no acceleration limits, so the scene must give them (like MoveIt's joint_limits.yaml).
    robot.acceleration = perJoint(require(n, path, "acceleration_limits"), path + ".acceleration_limits", dof);
    // Jerk limits (issue #15): enforced by the time-optimal profile only; default a / kDefaultJerkTime.
    const std::string named = path + "(" + name + ")";
    robot.jerk = robot.acceleration / trajectory::kDefaultJerkTime;
    if (n["jerk_limits"]) robot.jerk = perJoint(n["jerk_limits"], named + ".jerk_limits", dof);
    for (const char* key : {"tool_orientation_tolerance_deg", "tool_yaw_tolerance_deg"}) {
      if (!n[key]) continue;
      const double deg = number(n[key], named + "." + key);
      if (deg < 0.0 || deg > 180.0) fail(named + "." + key, "must be in [0, 180] degrees", formatValue(deg), n[key]);
      (std::string(key) == "tool_yaw_tolerance_deg" ? robot.tool_yaw_tolerance : robot.tool_tilt_tolerance) =
          deg * M_PI / 180.0;
    }
    allow_adjacent_.push_back(
        n["allow_adjacent_links"] ? boolean(n["allow_adjacent_links"], path + ".allow_adjacent_links") : true);

    // Collision geometry of the chain's links, from the URDF's <collision> elements.
    std::set<std::string> on_chain;
    for (size_t l = 0; l < robot.chain.links().size(); ++l) {
      const kinematics::ChainLink& cl = robot.chain.links()[l];
      on_chain.insert(cl.name);
      const urdf::LinkConstSharedPtr link = model->getLink(cl.name);
      if (!link) continue;
      std::vector<urdf::CollisionSharedPtr> collisions = link->collision_array;
      if (collisions.empty() && link->collision) collisions.push_back(link->collision);
      if (collisions.empty()) continue;
      RobotLink rl;
      rl.name = cl.name;
      rl.chain_link = static_cast<int>(l);
      for (const auto& c : collisions) {
        if (!c || !c->geometry) continue;
        CollisionShape cs;
        cs.shape = urdfShape(*c->geometry, urdf_path + ": link " + quote(cl.name) + " <collision>");
        cs.origin = kinematics::toIsometry(c->origin);
        rl.shapes.push_back(cs);
      }
      if (!rl.shapes.empty()) robot.links.push_back(std::move(rl));
    }
    std::vector<urdf::LinkSharedPtr> all_links;
    model->getLinks(all_links);
    for (const auto& link : all_links) {
      if ((link->collision || !link->collision_array.empty()) && !on_chain.count(link->name)) {
        fail(path + ".urdf",
             "link " + quote(link->name) + " of " + quote(urdf_path) +
                 " has collision geometry but is not on the chain " + quote(robot.chain.rootLink()) + " -> " +
                 quote(robot.chain.tipLink()),
             "");
      }
    }
    if (robot.links.empty()) fail(path + ".urdf", "the chain has no link with <collision> geometry", quote(urdf_path));
    robot.visual_only = visualOnly(n, path, *model, all_links, urdf_path, name);
    return robot;
  }

  static bool hasVisual(const urdf::Link& link) { return link.visual || !link.visual_array.empty(); }
  static bool hasCollision(const urdf::Link& link) { return link.collision || !link.collision_array.empty(); }

  /// The robot's `visual_only` list, checked against the URDF: every link drawn without collision
  /// geometry must be listed with a reason, and only such links may be listed.
  std::vector<VisualOnlyLink> visualOnly(const YAML::Node& n, const std::string& path,
                                         const urdf::ModelInterface& model,
                                         const std::vector<urdf::LinkSharedPtr>& all_links,
                                         const std::string& urdf_path, const std::string& robot_name) const {
    const std::string vp = path + ".visual_only";
    std::map<std::string, std::string> listed;
    if (const YAML::Node list = n["visual_only"]) {
      if (!list.IsSequence()) fail(vp, "must be a list of {link, reason}", "", list);
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string ep = vp + "[" + std::to_string(i) + "]";
        std::string link, reason;
        try {
          checkKeys(list[i], ep, {"link", "reason"});
          link = str(require(list[i], ep, "link"), ep + ".link");
          reason = str(require(list[i], ep, "reason"), ep + ".reason");
        } catch (const Error& e) {
          throw Error(std::string(e.what()) + " (robot " + quote(robot_name) + ")");
        }
        const urdf::LinkConstSharedPtr l = model.getLink(link);
        if (!l) {
          fail(ep + ".link", "robot " + quote(robot_name) + ": not a link of " + quote(urdf_path), quote(link),
               list[i]["link"]);
        }
        if (hasCollision(*l)) {
          fail(ep + ".link",
               "robot " + quote(robot_name) + ": the link has collision geometry, so it is checked; remove the entry",
               quote(link), list[i]["link"]);
        }
        if (!hasVisual(*l)) {
          fail(ep + ".link",
               "robot " + quote(robot_name) + ": the link has no visual geometry either; nothing to declare",
               quote(link), list[i]["link"]);
        }
        if (reason.find_first_not_of(" \t") == std::string::npos) {
          fail(ep + ".reason",
               "robot " + quote(robot_name) + ": must say why link " + quote(link) + " cannot touch anything",
               quote(reason), list[i]["reason"]);
        }
        if (!listed.emplace(link, reason).second) {
          fail(ep + ".link", "robot " + quote(robot_name) + ": link listed twice", quote(link), list[i]["link"]);
        }
      }
    }
    std::vector<VisualOnlyLink> out;
    for (const auto& link : all_links) {
      if (!hasVisual(*link) || hasCollision(*link)) continue;
      const auto it = listed.find(link->name);
      if (it == listed.end()) {
        fail(path + ".urdf",
             "robot " + quote(robot_name) + ": link " + quote(link->name) + " of " + quote(urdf_path) +
                 " has visual but no collision geometry; give it <collision> or list it under " + vp + " with a reason",
             "");
      }
      out.push_back(VisualOnlyLink{link->name, it->second});
    }
    return out;
  }

  Obstacle loadObstacle(const YAML::Node& n, const std::string& path) const {
    checkKeys(n, path, {"name", "type", "size", "radius", "length", "pose"});
    Obstacle o;
    o.name = str(require(n, path, "name"), path + ".name");
    if (o.name.empty() || o.name.find('/') != std::string::npos) {
      fail(path + ".name", "must be non-empty and contain no '/'", quote(o.name), n["name"]);
    }
    const std::string type = str(require(n, path, "type"), path + ".type");
    auto forbid = [&](const char* key) {
      if (n[key]) fail(join(path, key), "does not apply to a " + type, "", n[key]);
    };
    if (type == "box") {
      o.shape.kind = ShapeKind::Box;
      o.shape.size = vector(require(n, path, "size"), path + ".size", 3);
      for (int i = 0; i < 3; ++i) {
        if (!(o.shape.size[i] > 0.0)) {
          fail(path + ".size[" + std::to_string(i) + "]", "must be positive", formatValue(o.shape.size[i]),
               n["size"][i]);
        }
      }
      forbid("radius");
      forbid("length");
    } else if (type == "cylinder") {
      o.shape.kind = ShapeKind::Cylinder;
      o.shape.radius = positive(require(n, path, "radius"), path + ".radius");
      o.shape.length = positive(require(n, path, "length"), path + ".length");
      forbid("size");
    } else if (type == "sphere") {
      o.shape.kind = ShapeKind::Sphere;
      o.shape.radius = positive(require(n, path, "radius"), path + ".radius");
      forbid("size");
      forbid("length");
    } else {
      fail(path + ".type", "must be box, cylinder or sphere", quote(type), n["type"]);
    }
    if (n["pose"]) o.pose = pose(n["pose"], path + ".pose");
    return o;
  }

  BodyRef body(const Scene& scene, const YAML::Node& n, const std::string& path) const {
    const std::string s = str(n, path);
    const auto slash = s.find('/');
    if (slash == std::string::npos) {
      const int o = scene.obstacleIndex(s);
      if (o < 0) fail(path, "not an obstacle name (write robot/link for a robot link)", quote(s), n);
      return BodyRef{-1, -1, o};
    }
    const int r = scene.robotIndex(s.substr(0, slash));
    if (r < 0) fail(path, "unknown robot", quote(s), n);
    const int l = scene.robots_[r].linkIndex(s.substr(slash + 1));
    if (l < 0) fail(path, "not a link with collision geometry of robot " + quote(scene.robots_[r].name), quote(s), n);
    return BodyRef{r, l, -1};
  }
};

Scene Scene::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read scene file");
  std::ostringstream text;
  text << readYamlFile(path);
  const std::string base = std::filesystem::path(path).parent_path().string();
  return fromString(text.str(), path, base.empty() ? "." : base);
}

Scene Scene::fromString(const std::string& yaml, const std::string& source_name, const std::string& base_dir) {
  return SceneLoader(source_name, base_dir).load(yaml);
}

int Scene::robotIndex(const std::string& robot_name) const {
  for (size_t i = 0; i < robots_.size(); ++i) {
    if (robots_[i].name == robot_name) return static_cast<int>(i);
  }
  return -1;
}

int Scene::problemIndex(const std::string& problem_name) const {
  for (size_t i = 0; i < problems_.size(); ++i) {
    if (problems_[i].name == problem_name) return static_cast<int>(i);
  }
  return -1;
}

int Scene::obstacleIndex(const std::string& obstacle_name) const {
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].name == obstacle_name) return static_cast<int>(i);
  }
  return -1;
}

const Problem& Scene::problem(const std::string& problem_name) const {
  const int i = problemIndex(problem_name);
  if (i < 0) {
    std::string list;
    for (const auto& p : problems_) list += (list.empty() ? "" : ", ") + p.name;
    throw Error(source_ + ": no problem named '" + problem_name + "' (problems: " + (list.empty() ? "none" : list) +
                ")");
  }
  return problems_[i];
}

Eigen::VectorXd Scene::compose(const std::vector<Eigen::VectorXd>& per_robot) const {
  if (per_robot.size() != robots_.size()) {
    throw Error(source_ + ": compose needs " + std::to_string(robots_.size()) + " per-robot vectors, got " +
                std::to_string(per_robot.size()));
  }
  Eigen::VectorXd q(total_dof_);
  for (size_t r = 0; r < robots_.size(); ++r) {
    if (per_robot[r].size() != robots_[r].dof()) {
      throw Error(source_ + ": robot '" + robots_[r].name + "' needs " + std::to_string(robots_[r].dof()) +
                  " joint values, got " + std::to_string(per_robot[r].size()));
    }
    q.segment(robots_[r].offset, robots_[r].dof()) = per_robot[r];
  }
  return q;
}

namespace {
template <typename Get>
Eigen::VectorXd gather(const std::vector<Robot>& robots, int total, Get get) {
  Eigen::VectorXd q(total);
  for (const auto& r : robots) q.segment(r.offset, r.dof()) = get(r);
  return q;
}
}  // namespace

Eigen::VectorXd Scene::compositeLower() const {
  return gather(robots_, total_dof_, [](const Robot& r) { return r.lower; });
}
Eigen::VectorXd Scene::compositeUpper() const {
  return gather(robots_, total_dof_, [](const Robot& r) { return r.upper; });
}
Eigen::VectorXd Scene::compositeVelocity() const {
  return gather(robots_, total_dof_, [](const Robot& r) { return r.velocity; });
}
Eigen::VectorXd Scene::compositeAcceleration() const {
  return gather(robots_, total_dof_, [](const Robot& r) { return r.acceleration; });
}

Scene Scene::withRobots(const std::vector<int>& robots) const {
  if (robots.empty()) throw Error(source_ + ": withRobots needs at least one robot");
  std::vector<int> renumber(robots_.size(), -1);
  for (size_t k = 0; k < robots.size(); ++k) {
    const int r = robots[k];
    if (r < 0 || r >= robotCount()) {
      throw Error(source_ + ": withRobots: robot index " + std::to_string(r) + " out of range (" +
                  std::to_string(robotCount()) + " robots)");
    }
    if (renumber[static_cast<size_t>(r)] >= 0) {
      throw Error(source_ + ": withRobots: robot '" + robots_[static_cast<size_t>(r)].name + "' listed twice");
    }
    renumber[static_cast<size_t>(r)] = static_cast<int>(k);
  }
  Scene out;
  out.name_ = name_;
  out.source_ = source_;
  out.obstacles_ = obstacles_;
  out.safety_distance_ = safety_distance_;
  out.reactive_trigger_distance_ = reactive_trigger_distance_;
  for (int r : robots) {
    out.robots_.push_back(robots_[static_cast<size_t>(r)]);
    out.robots_.back().offset = out.total_dof_;
    out.total_dof_ += out.robots_.back().dof();
  }
  auto keep = [&](BodyRef b, bool& kept) {
    if (b.robot >= 0) {
      b.robot = renumber[static_cast<size_t>(b.robot)];
      kept = kept && b.robot >= 0;
    }
    return b;
  };
  for (const AllowedPair& p : allowed_) {
    bool kept = true;
    const BodyRef a = keep(p.a, kept), b = keep(p.b, kept);
    if (kept) out.allowed_.push_back(AllowedPair{a, b, p.reason});
  }
  for (const Problem& p : problems_) {
    Problem q;
    q.name = p.name;
    q.description = p.description;
    std::vector<Eigen::VectorXd> starts, goals;
    for (int r : robots) {
      q.arms.push_back(p.arms[static_cast<size_t>(r)]);
      starts.push_back(q.arms.back().start);
      goals.push_back(q.arms.back().goal);
    }
    q.start = out.compose(starts);
    q.goal = out.compose(goals);
    out.problems_.push_back(std::move(q));
  }
  return out;
}

bool Scene::isAllowed(const BodyRef& a, const BodyRef& b) const {
  for (const auto& p : allowed_) {
    if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return true;
  }
  return false;
}

std::string Scene::bodyName(const BodyRef& body) const {
  if (body.robot >= 0 && body.robot < robotCount() && body.link >= 0 &&
      body.link < static_cast<int>(robots_[body.robot].links.size())) {
    return robots_[body.robot].name + "/" + robots_[body.robot].links[body.link].name;
  }
  if (body.robot < 0 && body.obstacle >= 0 && body.obstacle < static_cast<int>(obstacles_.size())) {
    return obstacles_[body.obstacle].name;
  }
  return "";
}

}  // namespace multiarm::scene
