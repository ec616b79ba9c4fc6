#include "multiarm/scene/coverage.hpp"

namespace multiarm::scene {

std::vector<RobotCoverage> certificateCoverage(const Scene& scene) {
  std::vector<RobotCoverage> out;
  for (const Robot& r : scene.robots()) out.push_back(RobotCoverage{r.name, r.visual_only, {}});
  for (const AllowedPair& p : scene.allowedPairs()) {
    // An allowed pair has at least one robot body (obstacle pairs are never checked anyway).
    const int owner = p.a.isRobot() ? p.a.robot : p.b.robot;
    out[static_cast<size_t>(owner)].allowed_pairs.push_back(
        UncheckedPair{scene.bodyName(p.a), scene.bodyName(p.b), p.reason});
  }
  return out;
}

}  // namespace multiarm::scene
