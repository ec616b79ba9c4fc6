// `multiarm plan`'s output files (issue #19, defects 9-12): an output is never an input, outputs are
// written only when all of them can be, an unsolved plan only when asked and never over a solved
// one without --force, the collision map also without a plan, symlinks are written through and
// non-regular files refused.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using multiarm::test::lineCount;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

/// A fresh folder with a copy of the sand-pool scene and its robots (the scene may be overwritten).
class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("multiarm_outputs_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    multiarm::test::copySandPoolTo(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string scene() const { return path("sand_pool.yaml"); }
  static std::string status(const std::string& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in)["status"].get<std::string>();
  }
  bool noTemporaryLeft() const {
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) return false;
    }
    return true;
  }
  fs::path dir_;
};

TEST_F(OutputFiles, AnOutputThatIsAnInputIsRefused) {
  const std::string before = multiarm::test::readFile(scene());
  for (const std::string opt : {"--out", "--csv"}) {
    const auto r = runCli("plan " + scene() + " " + opt + " " + scene());
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("is an input"), std::string::npos) << r.err;
  }
  const auto urdf = runCli("plan " + scene() + " --csv " + path("robots/gantry.urdf"));
  EXPECT_EQ(urdf.exit_code, 2) << urdf.err;
  EXPECT_NE(urdf.err.find("gantry.urdf"), std::string::npos) << urdf.err;
  // Through a symlink to the scene, too.
  fs::create_symlink(scene(), path("alias.json"));
  EXPECT_EQ(runCli("plan " + scene() + " --out " + path("alias.json")).exit_code, 2);
  EXPECT_EQ(multiarm::test::readFile(scene()), before);
  const auto same = runCli("plan " + scene() + " --out " + path("x.json") + " --csv " + path("x.json"));
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("also --out"), std::string::npos) << same.err;
}

TEST_F(OutputFiles, ABadOutputLeavesTheOthersUntouched) {
  const auto r = runCli("plan " + scene() + " --out " + path("a.json") + " --csv /nonexistent/x.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("a.json")));
  EXPECT_TRUE(noTemporaryLeft());
}

TEST_F(OutputFiles, UnsolvedPlanIsWrittenOnlyWhenAskedAndNeverOverASolvedOneWithoutForce) {
  const std::string out = path("plan.json"), csv = path("plan.csv"), map = path("map.png");
  ASSERT_EQ(runCli("plan " + scene() + " --problem head_on --out " + out + " --csv " + csv).exit_code, 0);
  ASSERT_EQ(status(out), "solved");
  const std::string solved_csv = multiarm::test::readFile(csv);
  const std::string unsolved =
      "plan " + scene() + " --problem head_on --strategy time-adjust --out " + out + " --csv " + csv;
  // Not asked: nothing replaced, and the collision map (why there is no plan) is written.
  auto r = runCli(unsolved + " --collision-map " + map);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("--write-unsolved"), std::string::npos) << r.out;
  EXPECT_EQ(status(out), "solved");
  EXPECT_EQ(multiarm::test::readFile(csv), solved_csv);
  EXPECT_GT(fs::file_size(map), 100u);
  // Asked, but over a solved plan: kept.
  r = runCli(unsolved + " --write-unsolved");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
  EXPECT_EQ(status(out), "solved");
  EXPECT_EQ(multiarm::test::readFile(csv), solved_csv);
  // With --force: replaced. A fresh file: written with --write-unsolved alone.
  EXPECT_EQ(runCli(unsolved + " --write-unsolved --force").exit_code, 1);
  EXPECT_EQ(status(out), "no_solution");
  EXPECT_EQ(lineCount(multiarm::test::readFile(csv)), 1);
  const std::string fresh = path("fresh.json");
  EXPECT_EQ(
      runCli("plan " + scene() + " --problem head_on --strategy time-adjust --write-unsolved --out " + fresh).exit_code,
      1);
  EXPECT_EQ(status(fresh), "no_solution");
  EXPECT_TRUE(noTemporaryLeft());
}

TEST_F(OutputFiles, SymlinksAreWrittenThroughAndNonRegularFilesRefused) {
  fs::create_symlink("target.json", path("link.json"));  // dangling until written
  ASSERT_EQ(runCli("plan " + scene() + " --out " + path("link.json")).exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(path("link.json")));
  EXPECT_EQ(status(path("target.json")), "solved");

  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);
  auto r = runCli("plan " + scene() + " --out " + path("fifo"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("FIFO"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
  r = runCli("plan " + scene() + " --csv /dev/null");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("device"), std::string::npos) << r.err;
  r = runCli("plan " + scene() + " --collision-map " + dir_.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
}

TEST_F(OutputFiles, VagueOutputNamesAreNamed) {
  // Defect 21: --out '' and --out /proc/version name the option and the path.
  auto r = runCli("plan " + scene() + " --out ''");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out: empty file name"), std::string::npos) << r.err;
  r = runCli("plan " + scene() + " --out /proc/version");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--out: /proc/version: cannot write"), std::string::npos) << r.err;
  r = runCli("plan " + scene() + " --collision-map " + path("map.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".png"), std::string::npos) << r.err;
}

}  // namespace
