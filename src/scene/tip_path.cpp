#include <regex>
#include <utility>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/tool_path.hpp"
#include "tip_path_loader.hpp"

namespace multiarm::scene {

namespace tr = multiarm::trajectory;

std::vector<std::optional<TipPath>> loadTipPaths(const YamlReader& y, const Scene& scene, const YAML::Node& n,
                                                 const std::string& path, const std::string& problem) {
  if (!n.IsMap()) y.fail(path, "must be a map from robot name to {waypoints, speed, blend, angular_speed}", "", n);
  std::vector<std::optional<TipPath>> out(scene.robots().size());
  for (const auto& kv : n) {
    const std::string rn = kv.first.as<std::string>();
    const int r = scene.robotIndex(rn);
    const std::string rp = YamlReader::join(path, rn);
    if (r < 0) y.fail(rp, "unknown key: not a robot of this scene", y.quote(rn), kv.first);
    const Robot& robot = scene.robots()[static_cast<size_t>(r)];
    const YAML::Node& t = kv.second;
    y.checkKeys(t, rp, {"waypoints", "speed", "blend", "angular_speed"});
    const YAML::Node w = y.require(t, rp, "waypoints");
    const std::string wp = rp + ".waypoints";
    if (!w.IsSequence() || w.size() < 2) y.fail(wp, "must be a list of at least 2 tool poses {xyz, rpy}", "", w);
    tr::ToolPathRequest request;
    std::vector<Eigen::Isometry3d> world;
    for (size_t i = 0; i < w.size(); ++i) {
      const std::string ip = wp + "[" + std::to_string(i) + "]";
      y.require(w[i], ip, "xyz");
      world.push_back(y.pose(w[i], ip));
      request.waypoints.push_back(robot.base.inverse() * world.back());
    }
    if (t["speed"]) request.speed = y.positive(t["speed"], rp + ".speed");
    if (t["angular_speed"]) request.angular_speed = y.positive(t["angular_speed"], rp + ".angular_speed");
    if (t["blend"]) request.blend = y.positive(t["blend"], rp + ".blend");
    request.acceleration_limits = robot.acceleration;
    request.report_frame = robot.base;
    tr::ToolPathResult followed = [&] {
      try {
        return tr::followToolPath(robot.chain, request);
      } catch (const Error& e) {
        // Point at the waypoint the message names, when it names one.
        std::smatch m;
        const std::string what = e.what();
        std::string at = rp;
        YAML::Node node = t;
        if (std::regex_search(what, m, std::regex("waypoint ([0-9]+)"))) {
          const size_t i = std::stoul(m[1]);
          if (i < w.size()) at = wp + "[" + m[1].str() + "]", node = w[i];
        }
        y.fail(at, "problem " + y.quote(problem) + ", robot " + y.quote(rn) + ": " + what, "", node);
      }
    }();
    out[static_cast<size_t>(r)] = TipPath{std::move(world),
                                          request.speed,
                                          request.angular_speed,
                                          followed.blend,
                                          followed.ramp,
                                          std::move(followed.joints),
                                          std::move(followed.start),
                                          std::move(followed.goal)};
  }
  return out;
}

}  // namespace multiarm::scene
