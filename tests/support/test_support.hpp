#pragma once
// Helpers shared by all multiarm tests.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <Eigen/Core>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace multiarm::test {

/// Absolute path of a file in the source tree, e.g. sourcePath("environments/sand_pool.yaml").
inline std::string sourcePath(const std::string& relative) { return std::string(MULTIARM_SOURCE_DIR) + "/" + relative; }

/// A fresh folder @p dir (removed first) holding a copy of the sand-pool scene and its robots, for
/// tests that write or derive files next to the scene.
inline void copySandPoolTo(const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy(sourcePath("environments/sand_pool.yaml"), dir / "sand_pool.yaml");
  std::filesystem::copy(sourcePath("environments/robots"), dir / "robots", std::filesystem::copy_options::recursive);
}

/// The whole text of a file ("" when it cannot be read; the test then fails on its content).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Element-wise |a - b| <= tol, with a readable failure showing both matrices.
template <typename A, typename B>
::testing::AssertionResult matrixNear(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x"
                                         << b.cols();
  }
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  Eigen::IOFormat fmt(8, 0, ", ", "\n", "[", "]");
  return ::testing::AssertionFailure() << "max |a-b| = " << err << " > " << tol << "\na =\n"
                                       << a.format(fmt) << "\nb =\n"
                                       << b.format(fmt);
}

/// Result of running the multiarm command.
struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs the built `multiarm` binary with the given argument string (shell-quoted by the caller).
inline CommandResult runCli(const std::string& args) {
  static int counter = 0;
  const std::string err_path = ::testing::TempDir() + "multiarm_cli_err_" + std::to_string(::getpid()) + "_" +
                               std::to_string(counter++) + ".txt";
  const std::string cmd = std::string(MULTIARM_CLI_PATH) + " " + args + " 2>" + err_path;
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = std::fopen(err_path.c_str(), "r")) {
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    std::fclose(f);
    std::remove(err_path.c_str());
  }
  return r;
}

/// Number of lines in a string (a trailing newline does not start a new line).
inline int lineCount(const std::string& s) {
  int n = 0;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace multiarm::test
