// The multiarm command: dispatches to the sub-commands of commands.hpp.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "multiarm/core/error.hpp"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

const Command kCommands[] = {
    {"plan", "plan collision-free trajectories for a scene's problem (JSON/CSV out)",
     multiarm::cli::runPlanCommand},
    {"bench", "benchmark suites: OMPL logs (Planner Arena) and the strategy comparison table",
     multiarm::cli::runBenchCommand},
    {"kinematics", "forward kinematics, SOA operators and Jacobian of a URDF chain",
     multiarm::cli::runKinematicsCommand},
    {"check", "validity of a scene's problems, or re-check of a trajectory file (limits, continuity, certified collisions)",
     multiarm::cli::runCheckCommand},
    {"view", "the 3D browser viewer of a scene and a plan (serves on 127.0.0.1, or --export DIR)",
     multiarm::cli::runViewCommand},
    {"profile", "a 434/353/five-cubic/spline joint profile (optionally time-scaled) as JSON",
     multiarm::cli::runProfileCommand},
};

void printUsage(std::ostream& out) {
  out << "usage: multiarm <command> [options]\n\ncommands:\n";
  for (const auto& c : kCommands) out << "  " << c.name << "  " << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    printUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  for (const auto& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    try {
      // Sub-commands see argv[2..]; argv[0] stays the program name for messages.
      return c.run(argc, argv);
    } catch (const multiarm::Error& e) {
      std::cerr << "multiarm " << c.name << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "multiarm " << c.name << ": internal error: " << e.what() << "\n";
      return 3;
    }
  }
  std::cerr << "multiarm: error: unknown command '" << argv[1] << "' (try multiarm --help)\n";
  return 2;
}
