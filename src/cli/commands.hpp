#pragma once
// The multiarm sub-commands; each lives in its own <name>_command.cpp and is
// dispatched from main.cpp. Each returns the process exit code and throws
// multiarm::Error on bad input (main prints one line, exits 2).

namespace multiarm::cli {

int runKinematicsCommand(int argc, char** argv);  // multiarm kinematics ...
int runProfileCommand(int argc, char** argv);     // multiarm profile ...
int runCheckCommand(int argc, char** argv);       // multiarm check ...

}  // namespace multiarm::cli
