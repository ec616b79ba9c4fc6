// libFuzzer target: the scene loader (YAML guard, yaml-cpp, the strict loader, the URDFs it
// names, the problems). Bad input must end in multiarm::Error; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // URDF paths in the input resolve against the shipped environments (robots/gantry.urdf, ...).
    const multiarm::scene::Scene scene =
        multiarm::scene::Scene::fromString(text, "fuzz.yaml", MULTIARM_ENVIRONMENTS_DIR);
    (void)scene.robotCount();
  } catch (const multiarm::Error&) {
  }
  return 0;
}
