#pragma once
// The scene loader's strict YAML reading: every message is "<file>: <key path>: <what>
// (value: V) [line N]". Shared by the loaders of scene.cpp, problem_loader.cpp and
// tip_path.cpp (internal to the scene module, not installed).

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>

#include "multiarm/core/error.hpp"

namespace multiarm::scene {

/// Typed, checked reads of YAML nodes, failing with the file, the key path, the value and the line.
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  static std::string quote(const std::string& s) { return "'" + s + "'"; }

  [[noreturn]] void fail(const std::string& path, const std::string& what, const std::string& value,
                         const YAML::Node& node = YAML::Node()) const {
    std::string msg = source_ + ": " + (path.empty() ? std::string("(top level)") : path) + ": " + what;
    if (!value.empty()) msg += " (value: " + value + ")";
    if (node.IsDefined() && node.Mark().line >= 0) msg += " [line " + std::to_string(node.Mark().line + 1) + "]";
    throw Error(msg);
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  void checkKeys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(path, "must be a map", "", map);
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok = ok || key == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(join(path, key), "unknown key (allowed here: " + list + ")", quote(key), kv.first);
      }
    }
  }

  YAML::Node require(const YAML::Node& map, const std::string& path, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) fail(join(path, key), "missing required key", "", map);
    return n;
  }

  std::string str(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "must be a string", "", n);
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "must be true or false", "", n);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(path, "must be true or false", quote(n.Scalar()), n);
    }
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "must be a number", "", n);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "must be a number", quote(n.Scalar()), n);
    }
    if (!std::isfinite(v)) fail(path, "must be a finite number", formatValue(v), n);
    return v;
  }

  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0.0)) fail(path, "must be positive", formatValue(v), n);
    return v;
  }

  double nonNegative(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (v < 0.0) fail(path, "must not be negative", formatValue(v), n);
    return v;
  }

  Eigen::VectorXd vector(const YAML::Node& n, const std::string& path, int size) const {
    if (!n.IsSequence()) fail(path, "must be a list of " + std::to_string(size) + " numbers", "", n);
    if (static_cast<int>(n.size()) != size) {
      fail(path, "must have " + std::to_string(size) + " entries, has " + std::to_string(n.size()), "", n);
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = number(n[i], path + "[" + std::to_string(i) + "]");
    return v;
  }

  /// A scalar applying to every joint, or one value per joint; all > 0.
  Eigen::VectorXd perJoint(const YAML::Node& n, const std::string& path, int size) const {
    Eigen::VectorXd v;
    if (n.IsScalar()) {
      v = Eigen::VectorXd::Constant(size, number(n, path));
      if (!(v[0] > 0.0)) fail(path, "must be positive", formatValue(v[0]), n);
      return v;
    }
    v = vector(n, path, size);
    for (int i = 0; i < size; ++i) {
      if (!(v[i] > 0.0)) fail(path + "[" + std::to_string(i) + "]", "must be positive", formatValue(v[i]), n[i]);
    }
    return v;
  }

  Eigen::Isometry3d pose(const YAML::Node& n, const std::string& path) const {
    checkKeys(n, path, {"xyz", "rpy"});
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (n["xyz"]) t.translation() = vector(n["xyz"], path + ".xyz", 3);
    if (n["rpy"]) {
      // URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z.
      const Eigen::Vector3d rpy = vector(n["rpy"], path + ".rpy", 3);
      t.linear() =
          (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
    }
    return t;
  }

 protected:
  std::string source_;
};

}  // namespace multiarm::scene
