// multiarm view SCENE [PLAN.json] [--port P] [--export DIR] [--viewer-dir DIR]
//
// Shows a scene and a plan in the browser viewer (tools/viewer: three.js + urdf-loader, bundled by the
// build into <build>/viewer). The scene (robots with their URDF text and base pose, obstacles, safety
// distance) and the plan become one JSON object that the page reads from data.js:
//   {"scene": {...}, "plan": {...} | null, "error": "message" | null}
// Serving: an HTTP server on 127.0.0.1 only (port P, default 8000; 0 picks a free one) that prints its
// URL on stdout and serves index.html, viewer.js, viewer.css, data.js, plus scene.json and plan.json.
// --export DIR: writes the same files into DIR; they use classic scripts only, so DIR/index.html opens
// from disk. A scene that does not load is an error (exit 2). A plan that does not fit the scene (missing
// file, not JSON, made for another scene, unknown robots or joints) is an error for --export (nothing
// written, exit 2); when serving, it is printed on stderr and the page shows it over the scene.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "http_server.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/scene/scene.hpp"

#ifndef MULTIARM_VIEWER_BUILD_DIR
#define MULTIARM_VIEWER_BUILD_DIR ""
#endif

namespace multiarm::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr int kDefaultPort = 8000;

/// The bundled page: these files must be in the viewer folder.
const char* const kAssetFiles[] = {"index.html", "viewer.js", "viewer.css"};
/// Optional files copied along when present (licences of the bundled libraries).
const char* const kOptionalAssetFiles[] = {"LICENSE.three.txt", "NOTICE.urdf-loader.txt"};

// ---- the viewer's assets ---------------------------------------------------------------------------

bool hasAssets(const fs::path& dir) {
  for (const char* f : kAssetFiles) {
    if (!fs::is_regular_file(dir / f)) return false;
  }
  return true;
}

/// The folder holding the built page: --viewer-dir, $MULTIARM_VIEWER_DIR, the build tree's, or the
/// installed one (<prefix>/share/multiarm/viewer next to <prefix>/bin/multiarm).
fs::path findAssets(const std::optional<std::string>& option) {
  if (option) {
    if (!hasAssets(*option)) throw Error("--viewer-dir " + *option + ": no index.html/viewer.js/viewer.css there");
    return *option;
  }
  if (const char* env = std::getenv("MULTIARM_VIEWER_DIR"); env && *env) {
    if (!hasAssets(env))
      throw Error(std::string("MULTIARM_VIEWER_DIR=") + env + ": no index.html/viewer.js/viewer.css there");
    return env;
  }
  std::vector<fs::path> candidates;
  if (std::strlen(MULTIARM_VIEWER_BUILD_DIR) > 0) candidates.emplace_back(MULTIARM_VIEWER_BUILD_DIR);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "multiarm" / "viewer");
  for (const auto& c : candidates) {
    if (hasAssets(c)) return c;
  }
  throw Error("the viewer page is not built (looked in " +
              (candidates.empty() ? std::string("no folder") : candidates.front().string()) +
              "): run tools/setup.sh (it installs the npm packages), then re-run cmake and build");
}

// ---- scene and plan as the page's JSON --------------------------------------------------------------

ordered_json poseJson(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  const Eigen::Vector3d p = pose.translation();
  return {{"xyz", {p.x(), p.y(), p.z()}}, {"quaternion", {q.x(), q.y(), q.z(), q.w()}}};
}

ordered_json sceneJson(const scene::Scene& sc) {
  ordered_json robots = ordered_json::array();
  for (const auto& r : sc.robots()) {
    ordered_json robot = {{"name", r.name},
                          {"urdf_file", r.urdf_path},
                          {"urdf", io::readFile(r.urdf_path)},
                          {"joint_names", r.jointNames()}};
    robot.update(poseJson(r.base));
    robots.push_back(robot);
  }
  ordered_json obstacles = ordered_json::array();
  for (const auto& o : sc.obstacles()) {
    ordered_json obstacle = {{"name", o.name}, {"shape", scene::toString(o.shape.kind)}};
    switch (o.shape.kind) {
      case scene::ShapeKind::Box:
        obstacle["size"] = {o.shape.size.x(), o.shape.size.y(), o.shape.size.z()};
        break;
      case scene::ShapeKind::Cylinder:
        obstacle["radius"] = o.shape.radius;
        obstacle["length"] = o.shape.length;
        break;
      case scene::ShapeKind::Sphere:
        obstacle["radius"] = o.shape.radius;
        break;
    }
    obstacle.update(poseJson(o.pose));
    obstacles.push_back(obstacle);
  }
  return {{"name", sc.name()},
          {"file", sc.source()},
          {"safety_distance_m", sc.safetyDistance()},
          {"robots", robots},
          {"obstacles", obstacles}};
}

/// Checks that a plan (DESIGN.md trajectory JSON) belongs to the scene; throws naming the plan file,
/// the key path and the value.
void checkPlan(const ordered_json& plan, const std::string& file, const scene::Scene& sc) {
  if (!plan.is_object()) throw Error(file + ": not a JSON object");
  if (plan.contains("scene")) {
    const auto& name = plan["scene"];
    const fs::path source(sc.source());
    if (!name.is_string()) throw Error(file + ": 'scene' must be a string");
    const std::string s = name.get<std::string>();
    if (s != sc.name() && s != source.stem().string() && s != source.filename().string() && s != sc.source()) {
      throw Error(file + ": the plan was made for scene '" + s + "', not for scene '" + sc.name() + "' (" +
                  sc.source() + ")");
    }
  }
  if (!plan.contains("robots") || !plan["robots"].is_array()) throw Error(file + ": 'robots' must be an array");
  if (plan["robots"].empty()) {
    // A plan that was not found (DESIGN.md: status "no_solution" with a reason) has nothing to animate.
    const std::string status = plan.value("status", std::string("?"));
    const std::string reason =
        plan.contains("reason") && plan["reason"].is_string() ? plan["reason"].get<std::string>() : "";
    throw Error(file + ": status '" + status + "'" + (reason.empty() ? "" : " (" + reason + ")") +
                ": the plan has no trajectories to show");
  }
  const auto& robots = plan["robots"];
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string at = file + ": robots[" + std::to_string(i) + "]";
    const auto& r = robots[i];
    if (!r.is_object() || !r.contains("name") || !r["name"].is_string()) throw Error(at + ".name must be a string");
    const std::string name = r["name"].get<std::string>();
    const int index = sc.robotIndex(name);
    if (index < 0) throw Error(at + ".name: '" + name + "' is not a robot of scene '" + sc.name() + "'");
    if (!r.contains("joint_names") || !r["joint_names"].is_array()) throw Error(at + ".joint_names must be an array");
    const auto& known = sc.robots()[static_cast<std::size_t>(index)].jointNames();
    for (std::size_t j = 0; j < r["joint_names"].size(); ++j) {
      const auto& jn = r["joint_names"][j];
      if (!jn.is_string() || std::find(known.begin(), known.end(), jn.get<std::string>()) == known.end()) {
        throw Error(at + ".joint_names[" + std::to_string(j) + "]: " + jn.dump() + " is not a joint of robot '" + name +
                    "'");
      }
    }
    if (!r.contains("points") || !r["points"].is_array() || r["points"].empty()) {
      throw Error(at + ".points must be a non-empty array");
    }
    const std::size_t n = r["joint_names"].size();
    double last_t = -1e300;
    for (std::size_t k = 0; k < r["points"].size(); ++k) {
      const auto& p = r["points"][k];
      const std::string pat = at + ".points[" + std::to_string(k) + "]";
      if (!p.is_object() || !p.contains("t") || !p["t"].is_number()) throw Error(pat + ".t must be a number");
      const double t = p["t"].get<double>();
      if (!(t >= last_t)) throw Error(pat + ".t: " + formatValue(t) + " is before the previous point's time");
      last_t = t;
      for (const char* key : {"positions", "velocities", "accelerations"}) {
        if (!p.contains(key)) {
          if (std::strcmp(key, "positions") == 0) throw Error(pat + ".positions is missing");
          continue;
        }
        const auto& v = p[key];
        if (!v.is_array() || v.size() != n) {
          throw Error(pat + "." + key + " must have " + std::to_string(n) + " entries (joint_names)");
        }
        for (std::size_t j = 0; j < n; ++j) {
          if (!v[j].is_number())
            throw Error(pat + "." + key + "[" + std::to_string(j) + "]: not a number: " + v[j].dump());
        }
      }
    }
  }
}

struct PageData {
  ordered_json scene;
  ordered_json plan;  ///< null when absent or rejected
  std::string error;  ///< why the plan was rejected; empty when it was accepted
};

PageData loadPageData(const std::string& scene_file, const std::optional<std::string>& plan_file) {
  const scene::Scene sc = scene::Scene::fromFile(scene_file);
  PageData data;
  data.scene = sceneJson(sc);
  if (!plan_file) return data;
  // A plan that cannot be read (missing, a directory, too large) is bad input: exit 2 naming it.
  const std::string text = io::readJsonFile(*plan_file);
  try {
    // The JSON guard (depth, duplicate keys), then the ordered document the page shows.
    io::checkJson(text, *plan_file);
    const ordered_json plan = ordered_json::parse(text);
    checkPlan(plan, *plan_file, sc);
    data.plan = plan;
  } catch (const Error& e) {
    data.error = e.what();
  }
  return data;
}

std::string dataJs(const PageData& d) {
  ordered_json all = {{"scene", d.scene}, {"plan", d.plan}, {"error", nullptr}};
  if (!d.error.empty()) all["error"] = d.error;
  // JSON is valid JavaScript; error_handler::replace keeps odd bytes from aborting the dump.
  return "window.MULTIARM_DATA = " + all.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + ";\n";
}

// ---- files of the page -------------------------------------------------------------------------------

std::map<std::string, HttpFile> pageFiles(const fs::path& assets, const PageData& data) {
  std::map<std::string, HttpFile> files;
  for (const char* f : kAssetFiles) files[f] = {contentType(f), io::readFile((assets / f).string())};
  for (const char* f : kOptionalAssetFiles) {
    if (fs::is_regular_file(assets / f)) files[f] = {contentType(f), io::readFile((assets / f).string())};
  }
  files["data.js"] = {contentType("data.js"), dataJs(data)};
  return files;
}

void exportTo(const fs::path& dir, const std::map<std::string, HttpFile>& files) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw Error("--export " + dir.string() + ": cannot create the folder: " + ec.message());
  }
  for (const auto& [name, file] : files) io::writeFileAtomically((dir / name).string(), file.body);
}

struct ViewArgs {
  std::string scene, plan;
  int port = kDefaultPort;
  std::string export_dir, viewer_dir;
};

int runView(const ViewArgs& a, const CLI::App& cmd) {
  if (a.scene.empty()) throw Error("missing SCENE (usage: multiarm view SCENE [PLAN.json] [--port P] [--export DIR])");
  if (a.port < 0 || a.port > 65535) throw Error("--port: must be 0..65535, got " + std::to_string(a.port));
  const std::optional<std::string> plan_file = a.plan.empty() ? std::nullopt : std::optional<std::string>(a.plan);
  const bool exporting = cmd.count("--export") > 0;

  const fs::path assets =
      findAssets(cmd.count("--viewer-dir") ? std::optional<std::string>(a.viewer_dir) : std::nullopt);
  const PageData data = loadPageData(a.scene, plan_file);
  const auto files = pageFiles(assets, data);

  if (exporting) {
    if (!data.error.empty()) throw Error(data.error);
    exportTo(a.export_dir, files);
    std::cout << "multiarm view: wrote " << (fs::path(a.export_dir) / "index.html").string() << std::endl;
    return 0;
  }
  if (!data.error.empty()) {
    std::cerr << "multiarm view: error: " << data.error << " (the page shows the scene and this message)" << std::endl;
  }
  auto served = files;
  served["scene.json"] = {contentType("scene.json"), data.scene.dump(1)};
  served["plan.json"] = {contentType("plan.json"), data.plan.dump(1)};
  serveHttp(a.port, served);
}

}  // namespace

Run addViewCommand(CLI::App& app) {
  auto a = std::make_shared<ViewArgs>();
  CLI::App* cmd =
      app.add_subcommand("view", "the 3D browser viewer of a scene and a plan (serves on 127.0.0.1, or --export DIR)");
  cmd->footer(
      "Serves the viewer of SCENE animating PLAN on http://127.0.0.1:PORT/ (127.0.0.1 only; the URL is printed), "
      "or writes it into DIR (--export) as a folder whose index.html opens from disk.");
  cmd->add_option("SCENE", a->scene, "scene file (YAML)");
  cmd->add_option("PLAN", a->plan, "trajectory JSON of `multiarm plan` (optional)");
  cmd->add_option("--port", a->port, "TCP port on 127.0.0.1; 0 picks a free one (printed)")->capture_default_str();
  cmd->add_option("--export", a->export_dir, "write the page into this folder instead of serving it");
  cmd->add_option("--viewer-dir", a->viewer_dir,
                  "folder of the built page (default: $MULTIARM_VIEWER_DIR, the build tree's, or the installed one)");
  return [a, cmd] { return runView(*a, *cmd); };
}

}  // namespace multiarm::cli
