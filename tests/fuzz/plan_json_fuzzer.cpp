// libFuzzer target: reading a plan / trajectory JSON as `check --trajectory` does. First the
// JSON guard (size, depth, duplicate keys) and nlohmann's parse, with a walk that shows every
// value the way error messages do; then io::readPlanJson against the sand pool (robots, joint
// names, samples and the exact piecewise polynomials of issue #19, defect 20), from a file in
// /dev/shm as the command reads it. Bad input must be a multiarm::Error; anything else escaping
// is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/io/plan_file.hpp"
#include "multiarm/scene/scene.hpp"

namespace {

const multiarm::scene::Scene& sandPool() {
  static const multiarm::scene::Scene s =
      multiarm::scene::Scene::fromFile(std::string(MULTIARM_ENVIRONMENTS_DIR) + "/sand_pool.yaml");
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json doc = multiarm::io::parseJson(text, "fuzz.json");
    volatile std::size_t shown = multiarm::io::shownJson(doc).size();
    if (doc.is_structured()) {
      for (const auto& item : doc.items()) shown = shown + multiarm::io::shownJson(item.value()).size();
    }
    shown = shown + doc.dump().size();  // the depth cap keeps nlohmann's recursive dump shallow
  } catch (const multiarm::Error&) {
    return 0;  // the reader would stop at the same guard
  }
  static const std::string file = "/dev/shm/multiarm_plan_json_fuzz_" + std::to_string(::getpid()) + ".json";
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  try {
    const multiarm::io::PlanFile plan = multiarm::io::readPlanJson(file, sandPool());
    volatile std::size_t n = plan.trajectories.size() + plan.exact.size();
    for (const auto& t : plan.exact) n = n + static_cast<std::size_t>(t.segmentCount());
  } catch (const multiarm::Error&) {
  }
  return 0;
}
