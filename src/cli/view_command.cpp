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
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cli_args.hpp"
#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"

#ifndef MULTIARM_VIEWER_BUILD_DIR
#define MULTIARM_VIEWER_BUILD_DIR ""
#endif

namespace multiarm::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr int kDefaultPort = 8000;
constexpr std::size_t kMaxRequestBytes = 64 * 1024;
constexpr int kReceiveTimeoutSeconds = 10;

/// The bundled page: these files must be in the viewer folder.
const char* const kAssetFiles[] = {"index.html", "viewer.js", "viewer.css"};
/// Optional files copied along when present (licences of the bundled libraries).
const char* const kOptionalAssetFiles[] = {"LICENSE.three.txt", "NOTICE.urdf-loader.txt"};

std::string readFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(what + " " + path.string() + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw Error("--export: cannot write " + tmp.string());
    out << content;
    if (!out) throw Error("--export: cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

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
    if (!hasAssets(env)) throw Error(std::string("MULTIARM_VIEWER_DIR=") + env + ": no index.html/viewer.js/viewer.css there");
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
    ordered_json robot = {{"name", r.name}, {"urdf_file", r.urdf_path},
                          {"urdf", readFile(r.urdf_path, "robot '" + r.name + "': URDF")},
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
    const std::string reason = plan.contains("reason") && plan["reason"].is_string() ? plan["reason"].get<std::string>() : "";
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
          if (!v[j].is_number()) throw Error(pat + "." + key + "[" + std::to_string(j) + "]: not a number: " + v[j].dump());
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
  try {
    std::ifstream in(*plan_file);
    if (!in) throw Error(*plan_file + ": cannot open plan file");
    ordered_json plan;
    try {
      plan = ordered_json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw Error(*plan_file + ": not valid JSON: " + e.what());
    }
    checkPlan(plan, *plan_file, sc);
    data.plan = std::move(plan);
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

struct File {
  std::string content_type;
  std::string body;
};

std::string contentType(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  return "text/plain; charset=utf-8";
}

std::map<std::string, File> pageFiles(const fs::path& assets, const PageData& data) {
  std::map<std::string, File> files;
  for (const char* f : kAssetFiles) files[f] = {contentType(f), readFile(assets / f, "viewer asset")};
  for (const char* f : kOptionalAssetFiles) {
    if (fs::is_regular_file(assets / f)) files[f] = {contentType(f), readFile(assets / f, "viewer asset")};
  }
  files["data.js"] = {contentType("data.js"), dataJs(data)};
  return files;
}

// ---- a small HTTP/1.1 server on 127.0.0.1 (GET and HEAD of the in-memory files) ----------------------

void sendAll(int fd, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return;  // the browser went away; nothing to do for this connection
    }
    sent += static_cast<std::size_t>(n);
  }
}

void respond(int fd, int status, const std::string& reason, const std::string& type, const std::string& body,
             bool head) {
  std::ostringstream h;
  h << "HTTP/1.1 " << status << ' ' << reason << "\r\n"
    << "Content-Type: " << type << "\r\n"
    << "Content-Length: " << body.size() << "\r\n"
    << "Cache-Control: no-store\r\n"
    << "X-Content-Type-Options: nosniff\r\n"
    << "Connection: close\r\n\r\n";
  sendAll(fd, head ? h.str() : h.str() + body);
}

void serveConnection(int fd, const std::map<std::string, File>* files) {
  timeval timeout{kReceiveTimeoutSeconds, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string request;
  char buffer[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < kMaxRequestBytes) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    request.append(buffer, static_cast<std::size_t>(n));
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target, version;
  line >> method >> target >> version;
  if (method.empty()) {
    ::close(fd);
    return;
  }
  const bool head = method == "HEAD";
  if (method != "GET" && !head) {
    respond(fd, 405, "Method Not Allowed", "text/plain", "only GET and HEAD\n", false);
  } else {
    std::string path = target.substr(0, target.find_first_of("?#"));
    if (path == "/") path = "/index.html";
    const auto it = files->find(path.substr(1));
    if (path.empty() || path[0] != '/' || it == files->end()) {
      respond(fd, 404, "Not Found", "text/plain", "not found: " + path + "\n", head);
    } else {
      respond(fd, 200, "OK", it->second.content_type, it->second.body, head);
    }
  }
  ::close(fd);
}

[[noreturn]] void serve(int port, const std::map<std::string, File>& files) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) throw Error(std::string("cannot open a socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // 127.0.0.1 only: the page is never exposed
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listener);
    throw Error("--port " + std::to_string(port) + ": cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  if (::listen(listener, 64) != 0) throw Error(std::string("cannot listen: ") + std::strerror(errno));
  socklen_t length = sizeof address;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  std::cout << "multiarm view: serving http://127.0.0.1:" << ntohs(address.sin_port) << "/ (Ctrl-C to stop)"
            << std::endl;
  for (;;) {
    const int fd = ::accept(listener, nullptr, nullptr);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      throw Error(std::string("accept failed: ") + std::strerror(errno));
    }
    // One short-lived thread per connection, so a browser's idle pre-connection cannot stall the
    // others; the files are immutable, so the threads share them read-only.
    std::thread(serveConnection, fd, &files).detach();
  }
}

void exportTo(const fs::path& dir, const std::map<std::string, File>& files) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Error("--export " + dir.string() + ": cannot create the folder: " + ec.message());
  for (const auto& [name, file] : files) writeFile(dir / name, file.body);
}

}  // namespace

int runViewCommand(int argc, char** argv) {
  const Args args(argc, argv, 2, {"port", "export", "viewer-dir"}, {"help"});
  if (args.has("help")) {
    std::cout << "usage: multiarm view SCENE [PLAN.json] [--port P] [--export DIR] [--viewer-dir DIR]\n"
                 "  serves the 3D viewer of SCENE animating PLAN on http://127.0.0.1:P/ (default 8000, 0: any\n"
                 "  free port), or writes it into DIR (--export) as a folder whose index.html opens from disk\n";
    return 0;
  }
  const auto& pos = args.positional();
  if (pos.empty()) throw Error("missing SCENE (usage: multiarm view SCENE [PLAN.json] [--port P] [--export DIR])");
  if (pos.size() > 2) throw Error("unexpected argument '" + pos[2] + "'");
  const long port = args.getInt("port", kDefaultPort);
  if (port < 0 || port > 65535) throw Error("--port: must be 0..65535, got " + std::to_string(port));
  const std::optional<std::string> plan_file = pos.size() == 2 ? std::optional<std::string>(pos[1]) : std::nullopt;

  const fs::path assets = findAssets(args.get("viewer-dir"));
  const PageData data = loadPageData(pos[0], plan_file);
  const auto files = pageFiles(assets, data);

  if (const auto dir = args.get("export")) {
    if (!data.error.empty()) throw Error(data.error);
    exportTo(*dir, files);
    std::cout << "multiarm view: wrote " << (fs::path(*dir) / "index.html").string() << std::endl;
    return 0;
  }
  if (!data.error.empty()) {
    std::cerr << "multiarm view: error: " << data.error << " (the page shows the scene and this message)"
              << std::endl;
  }
  auto served = files;
  served["scene.json"] = {contentType("scene.json"), data.scene.dump(1)};
  served["plan.json"] = {contentType("plan.json"), data.plan.dump(1)};
  serve(static_cast<int>(port), served);
}

}  // namespace multiarm::cli
