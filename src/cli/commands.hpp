#pragma once
// The multiarm sub-commands. Each <name>_command.cpp adds its CLI11 sub-command to the app (its
// options with their defaults and units, so `multiarm <name> --help` lists them) and returns what
// runs once the command line is parsed: the process exit code. Bad input throws multiarm::Error;
// main() prints it on one line and exits 2.

#include <functional>

#include <CLI/CLI.hpp>

namespace multiarm::cli {

/// Runs a parsed sub-command; returns the exit code.
using Run = std::function<int()>;

Run addPlanCommand(CLI::App& app);        // multiarm plan SCENE ...
Run addBenchCommand(CLI::App& app);       // multiarm bench SCENE... --out DIR
Run addKinematicsCommand(CLI::App& app);  // multiarm kinematics --urdf FILE --q ...
Run addCheckCommand(CLI::App& app);       // multiarm check SCENE [--problem NAME | --trajectory FILE]
Run addViewCommand(CLI::App& app);        // multiarm view SCENE [PLAN.json] ...
Run addProfileCommand(CLI::App& app);     // multiarm profile --type ... --knots ... --durations ...
Run addSurveyCommand(CLI::App& app);      // multiarm survey SCENE [--survey NAME] ...
Run addGenerateCommand(CLI::App& app);    // multiarm generate gantry-row --count N ...

}  // namespace multiarm::cli
