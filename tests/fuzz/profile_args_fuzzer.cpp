// libFuzzer target: `multiarm profile`'s arguments, parsed by CLI11 and run as main() does. The
// input is the argument list, one argument per line ('\n'), after `multiarm profile`. Every
// input must end in a result (printed JSON, discarded here), a CLI11 parse error or a
// multiarm::Error (the one-line exit 2): any other exception is main()'s "internal error", exit 3,
// a finding (std::abort). Tip mode (--urdf FILE) is left out: it reads files.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "multiarm/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  std::vector<std::string> args{"multiarm", "profile"};
  std::string arg;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.push_back(arg);
      arg.clear();
    } else {
      arg += c;
    }
  }
  if (!arg.empty()) args.push_back(arg);
  for (const std::string& a : args)
    if (a == "--urdf" || a.rfind("--urdf=", 0) == 0) return 0;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());

  CLI::App app{"multiarm", "multiarm"};
  app.require_subcommand(1);
  const multiarm::cli::Run run = multiarm::cli::addProfileCommand(app);
  std::ostringstream sink;
  std::streambuf* const out = std::cout.rdbuf(sink.rdbuf());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    run();
  } catch (const CLI::ParseError&) {
  } catch (const multiarm::Error&) {
  } catch (const std::exception& e) {
    std::cout.rdbuf(out);
    std::cerr << "internal error: " << e.what() << "\n";
    std::abort();
  }
  std::cout.rdbuf(out);
  return 0;
}
