#include "output_files.hpp"

#include <filesystem>
#include <system_error>

#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "values.hpp"

namespace multiarm::cli {

namespace {

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(io::outputTarget(a), b, ec) && !ec;
}

}  // namespace

std::vector<std::string> inputFiles(const scene::Scene& scene) {
  std::vector<std::string> inputs{scene.source()};
  for (const auto& robot : scene.robots()) inputs.push_back(robot.urdf_path);
  return inputs;
}

void checkOutputFiles(const std::vector<std::pair<std::string, std::optional<std::string>>>& outputs,
                      const scene::Scene& scene) {
  const std::vector<std::string> inputs = inputFiles(scene);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [what, path] = outputs[i];
    if (!path.has_value() || *path == kStandardOutput) continue;
    io::checkOutputPath(*path, what);
    for (const auto& input : inputs) {
      if (sameFile(*path, input)) {
        throw Error(what + " " + *path + ": is an input of this run (" + input + "); refusing to overwrite it");
      }
    }
    for (std::size_t k = 0; k < i; ++k) {
      const auto& other = outputs[k];
      if (other.second && *other.second != kStandardOutput &&
          io::outputTarget(*other.second) == io::outputTarget(*path)) {
        throw Error(what + " " + *path + ": is also " + other.first + "'s file");
      }
    }
  }
}

}  // namespace multiarm::cli
