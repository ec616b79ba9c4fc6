// multiarm generate gantry-row: writes a scene and its URDF that load and check, the same bytes
// for the same options; each bad input is one line on stderr and exit 2, with no file written.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using multiarm::test::lineCount;
using multiarm::test::readFile;
using multiarm::test::runCli;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(GenerateCommand, WritesASceneThatChecks) {
  const fs::path dir = freshDir("generate_ok");
  const std::string out = (dir / "row.yaml").string();
  const auto r = runCli("generate gantry-row --count 3 --seed 2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lineCount(r.out), 1) << r.out;
  ASSERT_TRUE(fs::exists(dir / "robots" / "row.urdf"));
  // `check` loads it and finds every start and goal valid (exit 0).
  const auto check = runCli("check " + out);
  EXPECT_EQ(check.exit_code, 0) << check.err << check.out;
  // Same options, same bytes.
  const std::string first = readFile(out);
  ASSERT_EQ(runCli("generate gantry-row --count 3 --seed 2 --out " + out).exit_code, 0);
  EXPECT_EQ(readFile(out), first);
  ASSERT_EQ(runCli("generate gantry-row --count 3 --seed 3 --out " + out).exit_code, 0);
  EXPECT_NE(readFile(out), first);
}

TEST(GenerateCommand, BedLengthIsUsed) {
  const fs::path dir = freshDir("generate_bed");
  const std::string out = (dir / "row.yaml").string();
  ASSERT_EQ(runCli("generate gantry-row --count 2 --bed-length 4.5 --out " + out).exit_code, 0);
  EXPECT_NE(readFile(out).find("size: [4.5, 3.0, 0.8]"), std::string::npos) << readFile(out);
}

TEST(GenerateCommand, BadInputIsOneLineAndExitTwo) {
  const fs::path dir = freshDir("generate_bad");
  const std::string out = (dir / "row.yaml").string();
  fs::create_directories(dir / "folder.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--count 1 --out " + out, "count must be in 2..64 (value: 1)"},
      {"--count 65 --out " + out, "count must be in 2..64 (value: 65)"},
      {"--count 4 --bed-length 7 --out " + out, "too short for 4 gantries"},
      {"--count 4 --bed-length nan --out " + out, "bed length must be finite"},
      {"--count 4 --bed-length -3 --out " + out, "too short"},
      {"--out " + out, "--count is required"},
      {"--count 4 --out " + (dir / "row.txt").string(), "must end in .yaml"},
      {"--count 4 --out " + (dir / "missing" / "row.yaml").string(), "--out"},
      {"--count 4 --out " + (dir / "folder.yaml").string(), "--out"},
      {"--count four --out " + out, "--count"},
  };
  for (const auto& [args, needle] : cases) {
    SCOPED_TRACE(args);
    const auto r = runCli("generate gantry-row " + args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("multiarm generate", 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "robots" / "row.urdf"));
  // An unknown kind of scene is a parse error too.
  const auto kind = runCli("generate portal-row --count 4");
  EXPECT_EQ(kind.exit_code, 2);
  EXPECT_EQ(lineCount(kind.err), 1) << kind.err;
}

}  // namespace
