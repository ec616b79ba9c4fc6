#include "multiarm/scene/survey.hpp"

#include <cmath>
#include <initializer_list>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "survey_loader.hpp"

namespace multiarm::scene {

namespace {

constexpr double kLimitTolerance = 1e-9;  // as the scene loader: joint values this far outside a limit count as inside
constexpr double kCountTolerance = 1e-9;  // relative slack of ⌊length / spacing⌋ (3.0 / 0.05 is 60, not 59)

std::string quote(const std::string& s) { return "'" + s + "'"; }

/// Reads one survey entry; every message is "<file>: surveys[i](name).key: what (value: v) [line N]".
class SurveyReader {
 public:
  SurveyReader(const Scene& scene, std::string where) : scene_(scene), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& value,
                         const YAML::Node& node = YAML::Node()) const {
    std::string msg = where_ + (key.empty() ? "" : "." + key) + ": " + what;
    if (!value.empty()) msg += " (value: " + value + ")";
    if (node.IsDefined() && node.Mark().line >= 0) msg += " [line " + std::to_string(node.Mark().line + 1) + "]";
    throw Error(msg);
  }

  void checkKeys(const YAML::Node& map, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(key, "must be a map", "", map);
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || k == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!ok) fail(join(key, k), "unknown key (allowed here: " + list + ")", quote(k), kv.first);
    }
  }

  /// Refuses @p key in @p map: it does not apply to this survey's pattern or mode.
  void forbid(const YAML::Node& map, const char* key, const std::string& why) const {
    if (map[key]) fail(key, "does not apply to " + why, "", map[key]);
  }

  YAML::Node require(const YAML::Node& map, const std::string& parent, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) fail(join(parent, key), "missing required key", "", map);
    return n;
  }

  std::string str(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a string", "", n);
    return n.Scalar();
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a number", "", n);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a number", quote(n.Scalar()), n);
    }
    if (!std::isfinite(v)) fail(key, "must be a finite number", formatValue(v), n);
    return v;
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0.0)) fail(key, "must be positive", formatValue(v), n);
    return v;
  }

  Eigen::Vector2d xy(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(key, "must be a world (x, y) pair [m]", "", n);
    return {number(n[0], key + "[0]"), number(n[1], key + "[1]")};
  }

  int axis(const YAML::Node& n, const std::string& key) const {
    const std::string a = str(n, key);
    if (a == "x") return 0;
    if (a == "y") return 1;
    fail(key, "must be x or y (the world axis)", quote(a), n);
  }

  int robot(const YAML::Node& n, const std::string& key) const {
    const std::string name = str(n, key);
    const int r = scene_.robotIndex(name);
    if (r < 0) fail(key, "not a robot of this scene", quote(name), n);
    return r;
  }

  /// `home`: a joint vector for every robot of the scene, within its limits.
  Eigen::VectorXd home(const YAML::Node& n) const {
    if (!n.IsMap()) fail("home", "must be a map from robot name to joint vector", "", n);
    std::vector<Eigen::VectorXd> per_robot(scene_.robots().size());
    for (const auto& kv : n) {
      const std::string rn = kv.first.as<std::string>();
      const int r = scene_.robotIndex(rn);
      const std::string key = "home." + rn;
      if (r < 0) fail(key, "unknown key: not a robot of this scene", quote(rn), kv.first);
      const Robot& robot = scene_.robots()[r];
      const YAML::Node v = kv.second;
      if (!v.IsSequence() || static_cast<int>(v.size()) != robot.dof()) {
        fail(key,
             "must have " + std::to_string(robot.dof()) + " joint values, has " +
                 std::to_string(v.IsSequence() ? v.size() : 0),
             "", v);
      }
      Eigen::VectorXd q(robot.dof());
      for (int j = 0; j < robot.dof(); ++j) {
        const std::string jk = key + "[" + std::to_string(j) + "]";
        q[j] = number(v[j], jk);
        if (q[j] < robot.lower[j] - kLimitTolerance || q[j] > robot.upper[j] + kLimitTolerance) {
          fail(jk,
               "outside the limits [" + formatValue(robot.lower[j]) + ", " + formatValue(robot.upper[j]) +
                   "] of joint " + quote(robot.name + "/" + robot.jointNames()[j]),
               formatValue(q[j]), v[j]);
        }
      }
      per_robot[r] = std::move(q);
    }
    for (size_t r = 0; r < per_robot.size(); ++r) {
      if (per_robot[r].size() == 0) fail("home." + scene_.robots()[r].name, "missing: every robot needs one", "", n);
    }
    return scene_.compose(per_robot);
  }

  Survey read(const YAML::Node& n, const std::string& name) const {
    checkKeys(n, "",
              {"name", "pattern", "transmitter", "receiver", "surface", "height", "height_tolerance", "home", "lines",
               "trace_spacing", "offset", "midpoint", "direction", "offsets", "speed", "mode", "dwell"});
    Survey s;
    s.name = name;
    s.where = where_;
    const std::string pattern = str(require(n, "", "pattern"), "pattern");
    if (pattern == "common_offset") {
      s.pattern = SurveyPattern::CommonOffset;
    } else if (pattern == "common_midpoint") {
      s.pattern = SurveyPattern::CommonMidpoint;
    } else {
      fail("pattern", "must be common_offset or common_midpoint", quote(pattern), n["pattern"]);
    }
    s.transmitter = robot(require(n, "", "transmitter"), "transmitter");
    s.receiver = robot(require(n, "", "receiver"), "receiver");
    if (s.transmitter == s.receiver) {
      fail("receiver", "must be another robot than the transmitter", quote(scene_.robots()[s.receiver].name),
           n["receiver"]);
    }
    const std::string surface = str(require(n, "", "surface"), "surface");
    s.surface = scene_.obstacleIndex(surface);
    if (s.surface < 0) fail("surface", "not an obstacle of this scene", quote(surface), n["surface"]);
    const Obstacle& box = scene_.obstacles()[s.surface];
    if (box.shape.kind != ShapeKind::Box) {
      fail("surface", std::string("must be a box obstacle (it is a ") + toString(box.shape.kind) + ")", quote(surface),
           n["surface"]);
    }
    const Eigen::Vector3d up = box.pose.linear().col(2);
    if (up.z() < 1.0 - 1e-9) {
      fail("surface", "must be a level box (its z axis vertical) so that its top face is level", quote(surface),
           n["surface"]);
    }
    s.surface_z = box.pose.translation().z() + 0.5 * box.shape.size.z();
    s.height = positive(require(n, "", "height"), "height");
    if (n["height_tolerance"]) s.height_tolerance = positive(n["height_tolerance"], "height_tolerance");
    s.home = home(require(n, "", "home"));

    const std::string mode = str(require(n, "", "mode"), "mode");
    if (mode == "continuous") {
      s.mode = SurveyMode::Continuous;
      s.speed = positive(require(n, "", "speed"), "speed");
      forbid(n, "dwell", "continuous mode (only step mode rests at the stations)");
    } else if (mode == "step") {
      s.mode = SurveyMode::Step;
      s.dwell = positive(require(n, "", "dwell"), "dwell");
      if (n["speed"]) s.speed = positive(n["speed"], "speed");
    } else {
      fail("mode", "must be continuous or step", quote(mode), n["mode"]);
    }

    if (s.pattern == SurveyPattern::CommonOffset) {
      for (const char* key : {"midpoint", "direction", "offsets"}) forbid(n, key, "a common_offset survey");
      const YAML::Node lines = require(n, "", "lines");
      checkKeys(lines, "lines", {"direction", "from", "length", "count", "spacing"});
      s.line_axis = axis(require(lines, "lines", "direction"), "lines.direction");
      s.from = xy(require(lines, "lines", "from"), "lines.from");
      s.length = positive(require(lines, "lines", "length"), "lines.length");
      const double count = number(require(lines, "lines", "count"), "lines.count");
      if (!(count >= 1.0) || count != std::floor(count) || count > 1e4) {
        fail("lines.count", "must be a whole number of lines in [1, 10000]", formatValue(count), lines["count"]);
      }
      s.line_count = static_cast<int>(count);
      s.spacing = positive(require(lines, "lines", "spacing"), "lines.spacing");
      s.trace_spacing = positive(require(n, "", "trace_spacing"), "trace_spacing");
      if (s.trace_spacing > s.length) {
        fail("trace_spacing", "must not exceed lines.length " + formatValue(s.length), formatValue(s.trace_spacing),
             n["trace_spacing"]);
      }
      if (s.length / s.trace_spacing > 1e5) {
        fail("trace_spacing", "gives more than 100000 stations a line", formatValue(s.trace_spacing),
             n["trace_spacing"]);
      }
      s.offset = positive(require(n, "", "offset"), "offset");
    } else {
      for (const char* key : {"lines", "trace_spacing", "offset"}) forbid(n, key, "a common_midpoint survey");
      s.midpoint = xy(require(n, "", "midpoint"), "midpoint");
      s.spread_axis = axis(require(n, "", "direction"), "direction");
      const YAML::Node offsets = require(n, "", "offsets");
      checkKeys(offsets, "offsets", {"from", "to", "step"});
      s.offset_from = positive(require(offsets, "offsets", "from"), "offsets.from");
      s.offset_to = positive(require(offsets, "offsets", "to"), "offsets.to");
      s.offset_step = positive(require(offsets, "offsets", "step"), "offsets.step");
      if (!(s.offset_to > s.offset_from)) {
        fail("offsets.to", "must be larger than offsets.from " + formatValue(s.offset_from), formatValue(s.offset_to),
             offsets["to"]);
      }
      if ((s.offset_to - s.offset_from) / s.offset_step > 1e5) {
        fail("offsets.step", "gives more than 100000 stations", formatValue(s.offset_step), offsets["step"]);
      }
    }
    return s;
  }

 private:
  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  const Scene& scene_;
  std::string where_;
};

}  // namespace

const char* toString(SurveyPattern pattern) {
  return pattern == SurveyPattern::CommonOffset ? "common_offset" : "common_midpoint";
}

const char* toString(SurveyMode mode) { return mode == SurveyMode::Continuous ? "continuous" : "step"; }

int Survey::stationsPerLine() const {
  const double span =
      pattern == SurveyPattern::CommonOffset ? length / trace_spacing : (offset_to - offset_from) / offset_step;
  return static_cast<int>(std::floor(span * (1.0 + kCountTolerance))) + 1;
}

std::vector<Survey> loadSurveys(const Scene& scene, const YAML::Node& node, const std::string& source) {
  if (!node.IsSequence()) throw Error(source + ": surveys: must be a list of surveys");
  std::vector<Survey> out;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string index = source + ": surveys[" + std::to_string(i) + "]";
    const YAML::Node entry = node[i];
    const SurveyReader unnamed(scene, index);
    if (!entry.IsMap()) unnamed.fail("", "must be a map", "", entry);
    const std::string name = unnamed.str(unnamed.require(entry, "", "name"), "name");
    if (name.empty()) unnamed.fail("name", "must not be empty", "''", entry["name"]);
    for (const Survey& s : out) {
      if (s.name == name) unnamed.fail("name", "duplicate survey name", quote(name), entry["name"]);
    }
    out.push_back(SurveyReader(scene, index + "(" + name + ")").read(entry, name));
  }
  return out;
}

int Scene::surveyIndex(const std::string& survey_name) const {
  for (size_t i = 0; i < surveys_.size(); ++i) {
    if (surveys_[i].name == survey_name) return static_cast<int>(i);
  }
  return -1;
}

const Survey& Scene::survey(const std::string& survey_name) const {
  const int i = surveyIndex(survey_name);
  if (i < 0) {
    std::string list;
    for (const auto& s : surveys_) list += (list.empty() ? "" : ", ") + s.name;
    throw Error(source_ + ": surveys: no survey named '" + survey_name +
                "' (surveys: " + (list.empty() ? "none" : list) + ")");
  }
  return surveys_[static_cast<size_t>(i)];
}

}  // namespace multiarm::scene
