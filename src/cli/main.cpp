// The multiarm command: a CLI11 app with one sub-command per <name>_command.cpp (commands.hpp).
// Errors are one line on stderr, "multiarm <command>: error: ...", and exit code 2; --help and
// --version print to stdout and exit 0.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "multiarm/core/error.hpp"

#ifndef MULTIARM_VERSION
#define MULTIARM_VERSION "unknown"
#endif

namespace {

/// "multiarm plan" when a sub-command was selected, else "multiarm".
std::string prefix(const CLI::App& app) {
  const auto selected = app.get_subcommands();
  return selected.empty() ? "multiarm" : "multiarm " + selected.front()->get_name();
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = multiarm::cli;
  CLI::App app{
      "multiarm: collision-free, smooth, time-parameterized motions for several Cartesian (gantry) arms "
      "sharing one workspace. Units are SI (m, rad, s).",
      "multiarm"};
  app.set_version_flag("--version", std::string("multiarm ") + MULTIARM_VERSION);
  app.require_subcommand(1);
  app.footer("See `multiarm <command> --help` for each command's options.");
  std::vector<std::pair<CLI::App*, cli::Run>> commands;
  for (auto add : {cli::addPlanCommand, cli::addSurveyCommand, cli::addBenchCommand, cli::addKinematicsCommand,
                   cli::addCheckCommand, cli::addViewCommand, cli::addProfileCommand, cli::addGenerateCommand}) {
    cli::Run run = add(app);
    commands.emplace_back(app.get_subcommands({}).back(), std::move(run));
  }

  std::string names;
  for (const auto& c : commands) names += (names.empty() ? "" : ", ") + c.first->get_name();
  if (argc < 2) {
    std::cerr << "multiarm: error: a command is required (" << names << "; try multiarm --help)\n";
    return 2;
  }
  if (argv[1][0] != '-') {
    bool known = false;
    for (const auto& c : commands) known = known || c.first->get_name() == argv[1];
    if (!known) {
      std::cerr << "multiarm: error: unknown command '" << argv[1] << "' (commands: " << names
                << "; try multiarm --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: to stdout, exit 0
    std::string message = e.what();
    if (e.get_name() == "ArgumentMismatch" && message.find("At Most") != std::string::npos) {
      message += " (each option may be given once)";
    }
    std::cerr << prefix(app) << ": error: " << message << "\n";
    return 2;
  }
  for (const auto& [command, run] : commands) {
    if (!command->parsed()) continue;
    try {
      return run();
    } catch (const multiarm::Error& e) {
      std::cerr << "multiarm " << command->get_name() << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "multiarm " << command->get_name() << ": internal error: " << e.what() << "\n";
      return 3;
    }
  }
  return 2;  // unreachable: require_subcommand(1)
}
