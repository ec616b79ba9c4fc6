#pragma once
/// @file
/// The sand pool with thousands of far-away obstacles (issue #19, defect 6): they change no
/// answer, only what every collision model, query and certification costs. Shared by the
/// time-limit test and benchmarks/time_limit_benchmark.cpp (no gtest here).

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "multiarm/scene/scene.hpp"

namespace multiarm::test {

/// environments/sand_pool.yaml with @p count boxes of 0.1 m on a 0.5 m grid from (100, 100) m,
/// 90 m and more away from the pool. Needs MULTIARM_SOURCE_DIR.
inline scene::Scene sandPoolWithFarObstacles(int count) {
  const std::string dir = std::string(MULTIARM_SOURCE_DIR) + "/environments";
  std::ifstream in(dir + "/sand_pool.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "\nobstacles:\n";
  const std::size_t at = yaml.find(key);
  if (at == std::string::npos) throw std::runtime_error(dir + "/sand_pool.yaml has no obstacles list");
  std::ostringstream boxes;
  for (int k = 0; k < count; ++k) {
    boxes << "  - name: far_" << k << "\n    type: box\n    size: [0.1, 0.1, 0.1]\n    pose: {xyz: ["
          << 100.0 + 0.5 * (k % 60) << ", " << 100.0 + 0.5 * (k / 60) << ", 0.05]}\n";
  }
  yaml.insert(at + key.size(), boxes.str());
  return scene::Scene::fromString(yaml, "far_obstacles.yaml", dir);
}

}  // namespace multiarm::test
