// multiarm check SCENE [--problem NAME]
//   Prints, for each problem (or the named one), whether its start and goal states are valid
//   and the sec. 4.1 collision type of the synchronous straight-line execution of its paths,
//   and which robots' own straight paths touch the static scene (path_obstacle_hits).
//   Exit 0 when every start and goal is valid, 1 otherwise.
// multiarm check SCENE --trajectory FILE.json
//   Re-checks a trajectory (DESIGN.md JSON): joint position, velocity and acceleration limits,
//   continuity, the problem's start and goal, and collisions — at every sample and, between
//   samples, with the certified segment check. Exit 0 when all holds, 1 when anything fails.
// Bad input (unreadable files, malformed JSON, wrong vector lengths): one line, exit 2.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_args.hpp"
#include "commands.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Slack on position limits, continuity and the problem's endpoints [m or rad].
constexpr double kPositionTolerance = 1e-9;
/// Relative slack on velocity and acceleration limits (peak <= limit · (1 + tol)).
constexpr double kLimitTolerance = 1e-6;
/// Start and goal of the trajectory must match the problem's to this [m or rad].
constexpr double kEndpointTolerance = 1e-6;

ordered_json distanceJson(double d) { return std::isfinite(d) ? ordered_json(d) : ordered_json(nullptr); }

ordered_json pairJson(const collision::CollisionWorld& world, const scene::BodyRef& a, const scene::BodyRef& b) {
  return ordered_json::array({world.bodyName(a), world.bodyName(b)});
}

// ---------------------------------------------------------------- problems

ordered_json stateJson(collision::CollisionWorld& world, const Eigen::VectorXd& q, bool& valid) {
  const collision::CollisionResult c = world.collide(q);
  const collision::DistanceResult d = world.distance(q);
  valid = c.valid();
  ordered_json j;
  j["valid"] = valid;
  j["colliding_pair"] = valid ? ordered_json(nullptr) : pairJson(world, c.first_a, c.first_b);
  j["robot_distance_m"] = distanceJson(d.robot_robot.distance);
  j["obstacle_distance_m"] = distanceJson(d.obstacle.distance);
  return j;
}

/// Per robot whose own straight joint path (alone with the static scene: the robot mask) touches
/// an obstacle or itself: {"robot", "colliding_pair", "s"} at the first such sample, s in [0, 1].
/// The planners give such a robot a single-arm detour (planning/fixed_paths.hpp).
ordered_json staticHits(collision::CollisionWorld& world, const std::vector<Eigen::VectorXd>& samples) {
  ordered_json hits = ordered_json::array();
  const scene::Scene& scene = world.scene();
  for (int r = 0; r < scene.robotCount(); ++r) {
    collision::CollisionRequest request;
    request.robot_robot = false;
    request.enforce_safety_distance = false;
    request.robots = std::uint64_t{1} << r;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const collision::CollisionResult c = world.collide(samples[k], request);
      if (!c.in_collision) continue;
      ordered_json h;
      h["robot"] = scene.robots()[static_cast<std::size_t>(r)].name;
      h["colliding_pair"] = pairJson(world, c.first_a, c.first_b);
      h["s"] = static_cast<double>(k) / static_cast<double>(samples.size() - 1);
      hits.push_back(h);
      break;
    }
  }
  return hits;
}

int checkProblems(const scene::Scene& scene, const std::optional<std::string>& only) {
  collision::CollisionWorld world(scene);
  std::vector<const scene::Problem*> problems;
  if (only) {
    problems.push_back(&scene.problem(*only));
  } else {
    for (const auto& p : scene.problems()) problems.push_back(&p);
  }
  bool all_valid = true;
  ordered_json out;
  out["scene"] = scene.name();
  out["problems"] = ordered_json::array();
  for (const scene::Problem* p : problems) {
    ordered_json j;
    j["name"] = p->name;
    bool start_ok = false, goal_ok = false;
    j["start"] = stateJson(world, p->start, start_ok);
    j["goal"] = stateJson(world, p->goal, goal_ok);
    all_valid = all_valid && start_ok && goal_ok;
    const std::vector<Eigen::VectorXd> samples = collision::synchronousSamples(scene, *p);
    const collision::MotionCheckResult m = collision::checkMotion(world, samples);
    j["collision_type"] = collision::toString(m.type.type);
    j["time_adjustable"] = m.type.time_adjustable;
    j["path_obstacle_hits"] = staticHits(world, samples);
    out["problems"].push_back(j);
  }
  out["not_checked"] = io::coverageToJson(scene);
  std::cout << out.dump(2) << "\n";
  return all_valid ? 0 : 1;
}

// ---------------------------------------------------------------- trajectory input

/// One robot's samples, reordered to the robot's joint order.
struct RobotSamples {
  int robot = -1;
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, v, a;
};

struct TrajectoryInput {
  std::optional<std::string> problem;
  std::vector<RobotSamples> robots;  ///< scene order
};

class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw Error(file_ + ": " + path + ": " + what);
  }
  static std::string shown(const json& j) {
    std::string s = j.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
  }
  const json& member(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) fail(path, "expected an object, got " + shown(object));
    auto it = object.find(key);
    if (it == object.end()) fail(path + (path.empty() ? "" : ".") + key, "missing");
    return *it;
  }
  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, got " + shown(j));
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(path, "expected a finite number, got " + formatValue(x));
    return x;
  }
  /// A vector of `names.size()` numbers in the file's joint order, returned in robot order.
  Eigen::VectorXd vector(const json& j, const std::string& path, const std::vector<int>& to_robot) const {
    if (!j.is_array()) fail(path, "expected an array of numbers, got " + shown(j));
    if (j.size() != to_robot.size()) {
      fail(path, "expected " + std::to_string(to_robot.size()) + " numbers (one per joint), got " +
                     std::to_string(j.size()));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(to_robot.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v[to_robot[i]] = number(j[i], path + "[" + std::to_string(i) + "]");
    return v;
  }

 private:
  std::string file_;
};

TrajectoryInput readTrajectory(const std::string& file, const scene::Scene& scene) {
  std::ifstream in(file);
  if (!in) throw Error(file + ": cannot open the trajectory file");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(file + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  const JsonReader r(file);
  if (!root.is_object()) r.fail("(root)", "expected an object, got " + JsonReader::shown(root));
  TrajectoryInput out;
  if (auto it = root.find("problem"); it != root.end() && !it->is_null()) {
    if (!it->is_string()) r.fail("problem", "expected a string, got " + JsonReader::shown(*it));
    if (!it->get<std::string>().empty()) out.problem = it->get<std::string>();
    if (out.problem && scene.problemIndex(*out.problem) < 0) {
      r.fail("problem", "'" + *out.problem + "' is not a problem of scene '" + scene.name() + "' (" + scene.source() +
                            ")");
    }
  }
  std::string status;
  if (auto it = root.find("status"); it != root.end() && it->is_string()) status = it->get<std::string>();
  const json& robots = r.member(root, "robots", "");
  if (!robots.is_array()) r.fail("robots", "expected an array, got " + JsonReader::shown(robots));
  out.robots.resize(static_cast<std::size_t>(scene.robotCount()));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string rp = "robots[" + std::to_string(i) + "]";
    const json& name = r.member(robots[i], "name", rp);
    if (!name.is_string()) r.fail(rp + ".name", "expected a string, got " + JsonReader::shown(name));
    const int index = scene.robotIndex(name.get<std::string>());
    if (index < 0) {
      r.fail(rp + ".name", "robot '" + name.get<std::string>() + "' is not in scene '" + scene.name() + "'");
    }
    RobotSamples& rs = out.robots[static_cast<std::size_t>(index)];
    if (rs.robot >= 0) r.fail(rp + ".name", "robot '" + name.get<std::string>() + "' appears twice");
    rs.robot = index;
    const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(index)];

    // joint_names: a permutation of the robot's joints.
    const json& names = r.member(robots[i], "joint_names", rp);
    if (!names.is_array() || names.size() != static_cast<std::size_t>(robot.dof())) {
      r.fail(rp + ".joint_names", "expected the " + std::to_string(robot.dof()) + " joint names of robot '" +
                                      robot.name + "', got " + JsonReader::shown(names));
    }
    std::vector<int> to_robot(names.size(), -1);
    std::vector<bool> seen(names.size(), false);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string np = rp + ".joint_names[" + std::to_string(k) + "]";
      if (!names[k].is_string()) r.fail(np, "expected a string, got " + JsonReader::shown(names[k]));
      const auto& jn = robot.jointNames();
      const auto it = std::find(jn.begin(), jn.end(), names[k].get<std::string>());
      if (it == jn.end()) r.fail(np, "'" + names[k].get<std::string>() + "' is not a joint of robot '" + robot.name + "'");
      const auto j = static_cast<std::size_t>(it - jn.begin());
      if (seen[j]) r.fail(np, "joint '" + *it + "' appears twice");
      seen[j] = true;
      to_robot[k] = static_cast<int>(j);
    }

    const json& points = r.member(robots[i], "points", rp);
    if (points.is_array() && points.empty() && !status.empty() && status != "solved") {
      r.fail(rp + ".points", "empty: the plan's status is '" + status + "', there is no trajectory to check");
    }
    if (!points.is_array() || points.empty()) {
      r.fail(rp + ".points", "expected a non-empty array, got " + JsonReader::shown(points));
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::string pp = rp + ".points[" + std::to_string(k) + "]";
      rs.t.push_back(r.number(r.member(points[k], "t", pp), pp + ".t"));
      rs.q.push_back(r.vector(r.member(points[k], "positions", pp), pp + ".positions", to_robot));
      rs.v.push_back(r.vector(r.member(points[k], "velocities", pp), pp + ".velocities", to_robot));
      rs.a.push_back(r.vector(r.member(points[k], "accelerations", pp), pp + ".accelerations", to_robot));
    }
  }
  for (int k = 0; k < scene.robotCount(); ++k) {
    if (out.robots[static_cast<std::size_t>(k)].robot < 0) {
      r.fail("robots", "robot '" + scene.robots()[static_cast<std::size_t>(k)].name + "' of scene '" + scene.name() +
                           "' has no trajectory");
    }
  }
  return out;
}

// ---------------------------------------------------------------- trajectory checks

/// Counts the failures of one check and remembers the first one.
class Check {
 public:
  void fail(ordered_json first) {
    if (count_ == 0) first_ = std::move(first);
    ++count_;
  }
  bool ok() const { return count_ == 0; }
  ordered_json json() const {
    ordered_json j;
    j["ok"] = ok();
    j["violations"] = count_;
    if (!ok()) j["first"] = first_;
    return j;
  }

 private:
  long count_ = 0;
  ordered_json first_;
};

ordered_json jointViolation(const scene::Robot& robot, int joint, double t, const std::string& what, double value,
                            double limit) {
  ordered_json j;
  j["robot"] = robot.name;
  j["joint"] = robot.jointNames()[static_cast<std::size_t>(joint)];
  j["t"] = t;
  j["what"] = what;
  j["value"] = value;
  j["limit"] = limit;
  return j;
}

/// Position of a robot at time t: linear between its own samples, held before the first and
/// after the last. (The real motion deviates from this chord by at most A h²/8 per joint,
/// which the collision check adds as padding.)
Eigen::VectorXd chordAt(const RobotSamples& rs, double t) {
  if (t <= rs.t.front()) return rs.q.front();
  if (t >= rs.t.back()) return rs.q.back();
  const auto it = std::upper_bound(rs.t.begin(), rs.t.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - rs.t.begin()) - 1;
  const double u = (t - rs.t[i]) / (rs.t[i + 1] - rs.t[i]);
  return rs.q[i] + u * (rs.q[i + 1] - rs.q[i]);
}

/// Largest displacement of a robot point away from its chord within the own sample interval
/// containing [t0, t1] (0 outside the robot's time range).
double chordPadding(const scene::Robot& robot, const RobotSamples& rs, double t0, double t1) {
  if (t1 <= rs.t.front() || t0 >= rs.t.back()) return 0.0;
  const auto it = std::upper_bound(rs.t.begin(), rs.t.end(), t0);
  const std::size_t i = static_cast<std::size_t>(it - rs.t.begin()) - 1;
  const double h = rs.t[i + 1] - rs.t[i];
  const Eigen::VectorXd deviation = robot.acceleration * (h * h / 8.0);
  return planning::robotMotionBoundForDelta(robot, deviation);
}

int checkTrajectory(const scene::Scene& scene, const std::string& file) {
  const TrajectoryInput input = readTrajectory(file, scene);
  Check positions, velocities, accelerations, continuity, endpoints, collisions;

  bool times_ok = true;
  double t_end = -kInf, t_begin = kInf;
  for (const RobotSamples& rs : input.robots) {
    t_begin = std::min(t_begin, rs.t.front());
    t_end = std::max(t_end, rs.t.back());
  }
  for (const RobotSamples& rs : input.robots) {
    const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(rs.robot)];
    for (std::size_t k = 0; k < rs.t.size(); ++k) {
      const double t = rs.t[k];
      for (int j = 0; j < robot.dof(); ++j) {
        const double q = rs.q[k][j], v = rs.v[k][j], a = rs.a[k][j];
        if (q < robot.lower[j] - kPositionTolerance) positions.fail(jointViolation(robot, j, t, "below lower limit", q, robot.lower[j]));
        if (q > robot.upper[j] + kPositionTolerance) positions.fail(jointViolation(robot, j, t, "above upper limit", q, robot.upper[j]));
        if (std::abs(v) > robot.velocity[j] * (1.0 + kLimitTolerance)) {
          velocities.fail(jointViolation(robot, j, t, "|velocity| above limit", v, robot.velocity[j]));
        }
        if (std::abs(a) > robot.acceleration[j] * (1.0 + kLimitTolerance)) {
          accelerations.fail(jointViolation(robot, j, t, "|acceleration| above limit", a, robot.acceleration[j]));
        }
      }
      if (k == 0) continue;
      const double h = t - rs.t[k - 1];
      if (!(h > 0.0)) {
        ordered_json j;
        j["robot"] = robot.name;
        j["t"] = t;
        j["what"] = "time does not increase (previous t = " + formatValue(rs.t[k - 1]) + ")";
        continuity.fail(j);
        times_ok = false;
        continue;
      }
      // Necessary conditions for continuous positions and velocities with |q̈| <= A between
      // samples: |Δv| <= A h, and the trapezoid rule error of ∫v is at most A h²/4.
      for (int j = 0; j < robot.dof(); ++j) {
        const double A = robot.acceleration[j] * (1.0 + kLimitTolerance);
        const double dv = rs.v[k][j] - rs.v[k - 1][j];
        if (std::abs(dv) > A * h + kPositionTolerance) {
          continuity.fail(jointViolation(robot, j, t, "velocity jump |Δv| larger than acceleration limit × Δt", dv,
                                         A * h));
        }
        const double dq = rs.q[k][j] - rs.q[k - 1][j];
        const double mismatch = dq - 0.5 * (rs.v[k][j] + rs.v[k - 1][j]) * h;
        if (std::abs(mismatch) > A * h * h / 4.0 + kPositionTolerance) {
          continuity.fail(jointViolation(robot, j, t, "position step inconsistent with the velocities", mismatch,
                                         A * h * h / 4.0));
        }
      }
    }
    // A robot whose samples end (or begin) while others still move must be at rest there.
    for (const auto& [k, t_other, what] :
         {std::tuple{rs.t.size() - 1, t_end, "moving at its last sample before the trajectory ends"},
          std::tuple{std::size_t{0}, t_begin, "moving at its first sample after the trajectory begins"}}) {
      if (rs.t[k] == t_other) continue;
      for (int j = 0; j < robot.dof(); ++j) {
        if (std::abs(rs.v[k][j]) > kPositionTolerance) {
          continuity.fail(jointViolation(robot, j, rs.t[k], what, rs.v[k][j], 0.0));
        }
      }
    }
  }

  // The problem's start and goal.
  if (input.problem) {
    const scene::Problem& p = scene.problem(*input.problem);
    for (const RobotSamples& rs : input.robots) {
      const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(rs.robot)];
      const auto& task = p.arms[static_cast<std::size_t>(rs.robot)];
      for (int j = 0; j < robot.dof(); ++j) {
        if (std::abs(rs.q.front()[j] - task.start[j]) > kEndpointTolerance) {
          endpoints.fail(jointViolation(robot, j, rs.t.front(), "first position differs from the problem's start",
                                        rs.q.front()[j], task.start[j]));
        }
        if (std::abs(rs.q.back()[j] - task.goal[j]) > kEndpointTolerance) {
          endpoints.fail(jointViolation(robot, j, rs.t.back(), "last position differs from the problem's goal",
                                        rs.q.back()[j], task.goal[j]));
        }
      }
    }
  }

  // Collisions: every sample, then every segment between consecutive sample times certified.
  ordered_json collision_json;
  if (!times_ok) {
    collision_json["ok"] = false;
    collision_json["skipped"] = "time stamps do not increase";
  } else {
    collision::CollisionWorld world(scene);
    std::vector<double> times;
    for (const RobotSamples& rs : input.robots) times.insert(times.end(), rs.t.begin(), rs.t.end());
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    auto composite = [&](double t) {
      Eigen::VectorXd q(scene.totalDof());
      for (const RobotSamples& rs : input.robots) {
        q.segment(scene.robots()[static_cast<std::size_t>(rs.robot)].offset, rs.q.front().size()) = chordAt(rs, t);
      }
      return q;
    };
    long queries = 0, segments = 0;
    double min_robot = kInf, min_obstacle = kInf, min_self = kInf;
    Eigen::VectorXd previous;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const Eigen::VectorXd q = composite(times[k]);
      const collision::CollisionResult c = world.collide(q);
      if (!c.valid()) {
        ordered_json j;
        j["t"] = times[k];
        j["what"] = c.in_collision ? "collision at a sample" : "closer than the safety distance at a sample";
        j["pair"] = pairJson(world, c.first_a, c.first_b);
        collisions.fail(j);
      }
      if (k > 0) {
        planning::SegmentCertificationRequest request;
        request.from_start = true;
        for (const RobotSamples& rs : input.robots) {
          request.padding = std::max(request.padding, chordPadding(scene.robots()[static_cast<std::size_t>(rs.robot)],
                                                                   rs, times[k - 1], times[k]));
        }
        const planning::SegmentCertificationResult s = planning::certifySegment(world, previous, q, request);
        ++segments;
        queries += s.distance_queries;
        min_robot = std::min(min_robot, s.min_robot_distance);
        min_self = std::min(min_self, s.min_self_distance);
        min_obstacle = std::min(min_obstacle, s.min_obstacle_distance);
        if (!s.free()) {
          ordered_json j;
          j["t"] = times[k - 1] + s.blocked_at * (times[k] - times[k - 1]);
          j["what"] = std::string("segment between samples not certified free (") + planning::toString(s.status) +
                      ", padding " + formatValue(request.padding) + " m)";
          j["segment_t"] = ordered_json::array({times[k - 1], times[k]});
          collisions.fail(j);
        }
      } else {
        const collision::DistanceResult d = world.distance(q);
        ++queries;
        min_robot = d.robot_robot.distance;
        min_self = d.self.distance;
        min_obstacle = d.obstacle.distance;
      }
      previous = q;
    }
    collision_json = collisions.json();
    collision_json["samples"] = times.size();
    collision_json["segments_certified"] = segments;
    collision_json["distance_queries"] = queries;
    collision_json["min_robot_distance_m"] = distanceJson(min_robot);
    collision_json["min_self_distance_m"] = distanceJson(min_self);
    collision_json["min_obstacle_distance_m"] = distanceJson(min_obstacle);
  }

  const bool ok = positions.ok() && velocities.ok() && accelerations.ok() && continuity.ok() && endpoints.ok() &&
                  times_ok && collisions.ok();
  ordered_json out;
  out["scene"] = scene.name();
  out["trajectory"] = file;
  out["problem"] = input.problem ? ordered_json(*input.problem) : ordered_json(nullptr);
  out["ok"] = ok;
  out["duration_s"] = t_end - t_begin;
  ordered_json checks;
  checks["position_limits"] = positions.json();
  checks["velocity_limits"] = velocities.json();
  checks["acceleration_limits"] = accelerations.json();
  checks["continuity"] = continuity.json();
  if (input.problem) checks["endpoints"] = endpoints.json();
  checks["collision"] = collision_json;
  out["checks"] = checks;
  out["not_checked"] = io::coverageToJson(scene);
  std::cout << out.dump(2) << "\n";
  return ok ? 0 : 1;
}

}  // namespace

int runCheckCommand(int argc, char** argv) {
  const Args args(argc, argv, 2, {"problem", "trajectory"});
  if (args.positional().size() != 1) {
    throw Error(args.positional().empty() ? "missing the scene file (usage: multiarm check SCENE [--problem NAME] | "
                                            "--trajectory FILE.json)"
                                          : "unexpected argument '" + args.positional()[1] + "'");
  }
  if (args.has("problem") && args.has("trajectory")) {
    throw Error("--problem and --trajectory exclude each other (a trajectory names its problem)");
  }
  const scene::Scene scene = scene::Scene::fromFile(args.positional().front());
  if (auto file = args.get("trajectory")) return checkTrajectory(scene, *file);
  return checkProblems(scene, args.get("problem"));
}

}  // namespace multiarm::cli
