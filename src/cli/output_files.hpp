#pragma once
// Output files of the planning commands (plan, survey), checked before anything is planned: each
// writable (a regular file or none, in a writable folder), none an input of the run (the scene,
// its URDFs), no two the same file. `-` (standard output) is not checked.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {

/// The files a run reads: the scene and its robots' URDFs.
std::vector<std::string> inputFiles(const scene::Scene& scene);

/// Checks every given output (option name, path when given); throws multiarm::Error naming the
/// option and the path at the first that cannot be written.
void checkOutputFiles(const std::vector<std::pair<std::string, std::optional<std::string>>>& outputs,
                      const scene::Scene& scene);

}  // namespace multiarm::cli
