#include "collision_map_output.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "multiarm/core/error.hpp"
#include "multiarm/io/collision_map_json.hpp"
#include "multiarm/io/png_collision_map.hpp"
#include "values.hpp"

extern char** environ;

namespace multiarm::cli {
namespace {

/// Debian's interpreter, the one tools/setup.sh gives python3-matplotlib.
constexpr const char* kPython = "/usr/bin/python3";

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

/// tools/plot_collision_map.py: $MULTIARM_TOOLS_DIR, else the source tree the binary was built from.
std::string plotScript() {
  const char* env = std::getenv("MULTIARM_TOOLS_DIR");
  const std::string dir = env && *env ? env : MULTIARM_TOOLS_DIR;
  return (std::filesystem::path(dir) / "plot_collision_map.py").string();
}

void runPlot(const std::string& json_path, const std::string& png_path) {
  const std::string script = plotScript();
  if (!std::filesystem::exists(script)) {
    throw Error("--collision-map " + png_path + ": cannot draw it, " + script +
                " is missing (set MULTIARM_TOOLS_DIR, or write .json)");
  }
  std::vector<std::string> args{kPython, script, json_path, "--out", png_path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), environ) != 0) {
    throw Error("--collision-map " + png_path + ": cannot run " + kPython);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("--collision-map " + png_path + ": " + script + " failed (is python3-matplotlib installed?)");
  }
}

}  // namespace

void checkCollisionMapPath(const std::string& path) {
  if (!endsWith(path, ".json") && !endsWith(path, ".png") && !endsWith(path, ".ppm") && !endsWith(path, ".pgm")) {
    throw Error("--collision-map: the file name must end in .json, .png, .ppm or .pgm, got '" + path + "'");
  }
}

std::string collisionMapBytes(const scene::Scene& scene, const planning::time_adjustment::CoordinationStep& step,
                              const std::string& path) {
  checkCollisionMapPath(path);
  if (!step.map) throw Error("--collision-map " + path + ": the coordination step has no map");
  const bool json = endsWith(path, ".json"), png = endsWith(path, ".png");
  if (!json && !png) return io::stepImage(step, path);
  const std::string data = io::collisionMapToJson(step, scene).dump(1) + "\n";
  if (json) return data;
  // The labelled picture is drawn into temporaries beside the output and read back, so that the
  // PNG is written with the run's other outputs (all of them or none).
  const std::string tmp_json = path + ".json.tmp", tmp_png = path + ".tmp.png";
  writeOutput(tmp_json, data);
  std::string bytes;
  try {
    runPlot(tmp_json, tmp_png);
    std::ifstream in(tmp_png, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (bytes.empty()) throw Error("--collision-map " + path + ": the plot script wrote no picture");
  } catch (...) {
    std::filesystem::remove(tmp_json);
    std::filesystem::remove(tmp_png);
    throw;
  }
  std::filesystem::remove(tmp_json);
  std::filesystem::remove(tmp_png);
  return bytes;
}

}  // namespace multiarm::cli
