// Hostile inputs from issue #19 (defects 15, 17, 21), each through the real command: exit 2 and
// one line naming the file, the key and the value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using multiarm::test::lineCount;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

/// A folder with a copy of the sand-pool scene and its robots, and files derived from them.
class HostileInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs the tests of this suite in parallel processes.
    dir_ = fs::path(::testing::TempDir()) / ("multiarm_hostile_inputs_" + std::to_string(::getpid()));
    multiarm::test::copySandPoolTo(dir_);
    scene_text_ = multiarm::test::readFile((dir_ / "sand_pool.yaml").string());
    const auto r = runCli("plan " + scene() + " --out " + path("plan.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  static std::string scene() { return path("sand_pool.yaml"); }
  /// Writes a variant of the scene (first match of @p pattern replaced) and returns its path.
  static std::string variant(const std::string& name, const std::string& pattern, const std::string& replacement) {
    const std::string text =
        std::regex_replace(scene_text_, std::regex(pattern), replacement, std::regex_constants::format_first_only);
    EXPECT_NE(text, scene_text_) << pattern;
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  static nlohmann::json plan() {
    std::ifstream in(path("plan.json"));
    return nlohmann::json::parse(in);
  }
  static std::string writeJson(const std::string& name, const nlohmann::json& j) {
    std::ofstream(path(name)) << j.dump();
    return path(name);
  }
  static void expectBadInput(const std::string& args, const std::vector<std::string>& mentions) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    for (const auto& m : mentions) EXPECT_NE(r.err.find(m), std::string::npos) << "'" << m << "' in: " << r.err;
  }
  static fs::path dir_;
  static std::string scene_text_;
};
fs::path HostileInputs::dir_;
std::string HostileInputs::scene_text_;

// Defect 15: a directory where a file is expected.
TEST_F(HostileInputs, ADirectoryWhereAFileIsExpectedIsNamed) {
  expectBadInput("check " + scene() + " --trajectory " + dir_.string(), {dir_.string(), "directory"});
  expectBadInput("view " + scene() + " " + dir_.string() + " --export " + path("export"), {dir_.string(), "directory"});
  expectBadInput("bench --suite " + dir_.string() + " --out " + path("bench"), {dir_.string(), "directory"});
  expectBadInput("plan " + dir_.string(), {dir_.string(), "directory"});
  EXPECT_FALSE(fs::exists(path("export")));
}

// Defect 17: a trajectory made for another scene.
TEST_F(HostileInputs, CheckRefusesATrajectoryOfAnotherScene) {
  nlohmann::json j = plan();
  j["scene"] = "three_gantries";
  expectBadInput("check " + scene() + " --trajectory " + writeJson("other_scene.json", j),
                 {"other_scene.json", "scene", "three_gantries", "sand_pool"});
}

// Defect 21: vague messages now name the file, the key and the value.
TEST_F(HostileInputs, SceneMessagesNameFileKeyAndValue) {
  expectBadInput("plan " + variant("deep.yaml", "name: sand_pool",
                                   "name: sand_pool\ndescription: " + std::string(200, '[') + std::string(200, ']')),
                 {"deep.yaml", "description", "64"});
  expectBadInput("plan " + variant("nul.yaml", "name: sand_pool", std::string("name: sand\0pool", 15)),
                 {"nul.yaml", "NUL byte", "line"});
  expectBadInput("plan " + variant("urdf_dir.yaml", "urdf: robots/gantry.urdf", "urdf: robots"),
                 {"urdf_dir.yaml", "robots[0].urdf", "robots", "directory"});
  expectBadInput("plan " + variant("urdf_empty.yaml", "urdf: robots/gantry.urdf", "urdf: \"\""),
                 {"urdf_empty.yaml", "robots[0].urdf"});
  {
    const std::string urdf = multiarm::test::readFile(path("robots/gantry.urdf"));
    std::ofstream(path("robots/negative.urdf")) << std::regex_replace(
        urdf, std::regex("velocity=\"[0-9.]+\""), "velocity=\"-1\"", std::regex_constants::format_first_only);
  }
  expectBadInput("plan " + variant("negative.yaml", "urdf: robots/gantry.urdf", "urdf: robots/negative.urdf"),
                 {"negative.yaml", "negative.urdf", "velocity=-1"});
  expectBadInput(
      "plan " + variant("long.yaml", "transmitter: \\[[0-9.]+, [0-9.]+, [0-9.]+\\]", "transmitter: [4.0, 1e300, 4.0]"),
      {"long.yaml", "crossing", "transmitter", "1e+300"});
  expectBadInput("plan " + variant("short.yaml", "transmitter: \\[[0-9.]+, [0-9.]+, [0-9.]+\\]",
                                   "transmitter: [4.0, 1e-300, 4.0]"),
                 {"short.yaml", "crossing", "transmitter", "durations[1]", "1e-300"});
}

TEST_F(HostileInputs, TrajectoryEndingAt1e308IsNamed) {
  nlohmann::json j = plan();
  for (auto& robot : j["robots"]) robot["points"].back()["t"] = 1e308;
  expectBadInput("check " + scene() + " --trajectory " + writeJson("t1e308.json", j),
                 {"t1e308.json", "robots[0].points[", "].t", "1e+308", "horizon"});
}

}  // namespace
