// `multiarm plan` and `multiarm bench`: defaults, options, output files, bad input (one line, exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

using multiarm::test::lineCount;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

const std::string kScene = sourcePath("environments/sand_pool.yaml");

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "multiarm_plan_cli";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(PlanCommand, DefaultsPlanTheFirstProblemWithAutoAndSpline) {
  const std::string out = tempPath("default.json");
  const auto r = runCli("plan " + kScene + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("solved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("makespan"), std::string::npos) << r.out;
  const auto j = readJson(out);
  EXPECT_EQ(j["problem"], "crossing");  // the scene's first problem
  EXPECT_EQ(j["profile"], "spline");
  EXPECT_EQ(j["status"], "solved");
  ASSERT_EQ(j["robots"].size(), 2u);
  // dt = 0.01 s by default: consecutive sample times 10 ms apart.
  const auto& pts = j["robots"][0]["points"];
  ASSERT_GT(pts.size(), 2u);
  EXPECT_NEAR(pts[1]["t"].get<double>() - pts[0]["t"].get<double>(), 0.01, 1e-12);
  // The file is whole: no temporary of it left beside it (NAME.tmp.PID; the folder is shared with
  // the other cases, which may be writing their own at this moment).
  const std::string temporary = std::filesystem::path(out).filename().string() + ".tmp.";
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path())) {
    EXPECT_NE(e.path().filename().string().rfind(temporary, 0), 0u) << e.path();
  }
}

TEST(PlanCommand, EveryOptionIsAcceptedAndShapesTheOutput) {
  const std::string out = tempPath("all.json"), csv = tempPath("all.csv"), map = tempPath("all.png");
  const auto r = runCli("plan " + kScene +
                        " --problem acute --strategy time-adjust --profile 434 --planner PRM --time-limit 3 --seed 7"
                        " --dt 0.05 --out " +
                        out + " --csv " + csv + " --collision-map " + map);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = readJson(out);
  EXPECT_EQ(j["problem"], "acute");
  EXPECT_EQ(j["strategy"], "time-adjust");
  EXPECT_EQ(j["profile"], "434");
  // Never a silent fallback: the profile the fixed paths used, and why the transmitter's is not 434.
  EXPECT_EQ(j["report"]["profile_used"], "434 (rest-at-knots for transmitter)");
  EXPECT_NE(j["report"]["profile_fallback_reason"].get<std::string>().find("transmitter: the 434 profile"),
            std::string::npos);
  EXPECT_NE(r.out.find("profile used:   434 (rest-at-knots for transmitter)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("profile fallback: transmitter: the 434 profile through 4 knots: z_axis reaches"),
            std::string::npos)
      << r.out;
  const auto& pts = j["robots"][0]["points"];
  EXPECT_NEAR(pts[1]["t"].get<double>(), 0.05, 1e-12);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,transmitter/x_axis,", 0), 0u) << header;
  std::ifstream png(map, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

// --path-timing: path modification's blended path timed smoothly (the default: within the time of
// resting at the corners, less jerk) or time-optimally (the fastest): both solved and certified,
// the time-optimal one no longer, the smooth one no more squared jerk.
TEST(PlanCommand, PathTimingChoosesSmoothOrTimeOptimal) {
  const std::string smooth = tempPath("timing_smooth.json"), fastest = tempPath("timing_fastest.json");
  const std::string base = "plan " + kScene + " --problem crossing --strategy path-modify --seed 3 --out ";
  const auto a = runCli(base + smooth);
  const auto b = runCli(base + fastest + " --path-timing=time-optimal");
  ASSERT_EQ(a.exit_code, 0) << a.err << a.out;
  ASSERT_EQ(b.exit_code, 0) << b.err << b.out;
  const auto js = readJson(smooth)["report"], jt = readJson(fastest)["report"];
  EXPECT_TRUE(js["certified"].get<bool>());
  EXPECT_TRUE(jt["certified"].get<bool>());
  EXPECT_LE(jt["makespan_s"].get<double>(), js["makespan_s"].get<double>() + 1e-9);
  EXPECT_NE(js["method"].get<std::string>(), jt["method"].get<std::string>());
  const auto jerk = [](const nlohmann::json& report) {
    double sum = 0.0;
    for (const auto& value : report["integrated_squared_jerk"]) sum += value.get<double>();
    return sum;
  };
  EXPECT_LE(jerk(js), jerk(jt) + 1e-9);
}

// --schedule picks the time-adjustment schedule; --collision-map map.json writes the map's data
// with the chosen schedule (a delay schedule names its delay, a space-time one has none).
TEST(PlanCommand, ScheduleChoiceAndCollisionMapData) {
  for (const std::string schedule : {"delay", "space-time"}) {
    const std::string map = tempPath("map_" + schedule + ".json");
    const auto r = runCli("plan " + kScene + " --problem acute --strategy time-adjust --schedule " + schedule +
                          " --collision-map " + map);
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    const auto j = readJson(map);
    EXPECT_EQ(j["schedule"]["method"], schedule);
    EXPECT_TRUE(j["schedule"]["found"].get<bool>());
    EXPECT_EQ(j["schedule"]["s1"].size(), j["schedule"]["s2"].size());
    EXPECT_GT(j["obstacle"].size() + j["uncertain"].size(), 0u);
    EXPECT_EQ(j["axis1"]["robots"][0], "transmitter");
    EXPECT_EQ(j["axis2"]["robots"][0], "receiver");
    if (schedule == "delay") {
      EXPECT_GT(j["schedule"]["delay_s"].get<double>(), 0.0);
      EXPECT_FALSE(j["space_time"]["found"].get<bool>());
    } else {
      EXPECT_FALSE(j["delay"]["found"].get<bool>());
    }
    EXPECT_NE(r.out.find("strategy:       time-adjust (" + schedule), std::string::npos) << r.out;
  }
}

// Issue #13: the output files reuse what planning made. After a time-adjustment plan, --out
// (its distance series) and --collision-map (the plan's own map) run no time adjustment again
// and build no collision model; a path-modification plan made no map, so the CLI draws the
// fixed paths' map and says so.
TEST(PlanCommand, OutputFilesAfterATimeAdjustmentPlanAddNoTimeAdjustmentRun) {
  const std::string out = tempPath("reuse.json"), map = tempPath("reuse.png");
  const auto r =
      runCli("plan " + kScene + " --problem crossing --strategy time-adjust --out " + out + " --collision-map " + map);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("1 time-adjustment run(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("output files:   0 more time-adjustment run(s), 0 more collision model(s)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("the time-adjustment map of this plan"), std::string::npos) << r.out;
  const auto j = readJson(out);
  EXPECT_EQ(j["report"]["statistics"]["time_adjustment_runs"], 1);
  EXPECT_EQ(j["report"]["statistics"]["fixed_path_builds"], 1);
  EXPECT_GT(j["report"]["statistics"]["distance_queries"]["distance_series"].get<long>(), 0);
  EXPECT_EQ(j["report"]["min_distance_series"]["t"].size(), j["robots"][0]["points"].size());

  const auto pm = runCli("plan " + kScene + " --problem crossing --strategy path-modify --collision-map " + map);
  ASSERT_EQ(pm.exit_code, 0) << pm.err << pm.out;
  EXPECT_NE(pm.out.find("the fixed paths' map"), std::string::npos) << pm.out;
  EXPECT_NE(pm.out.find("output files:   0 more time-adjustment run(s)"), std::string::npos) << pm.out;
}

TEST(PlanCommand, HeadOnWithTimeAdjustmentAloneIsNoSolutionExitOne) {
  const std::string out = tempPath("head_on.json");
  const auto r = runCli("plan " + kScene + " --problem head_on --strategy time-adjust --write-unsolved --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("no_solution"), std::string::npos) << r.out;
  const auto j = readJson(out);
  EXPECT_EQ(j["status"], "no_solution");
  EXPECT_EQ(j["collision_type"], "head-on");
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
}

struct BadInput {
  std::string args;
  std::string mentions;
};

// "plan --problem nope" -> "plan_problem_nope": readable ctest names.
std::string badInputName(const ::testing::TestParamInfo<BadInput>& info) {
  std::string name = info.param.args.substr(0, info.param.args.find(' ')) + "_" + info.param.mentions;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name + "_" + std::to_string(info.index);
}

class PlanCommandBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(PlanCommandBadInput, OneLineExitTwo) {
  const auto r = runCli(GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().mentions), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlanCommandBadInput,
    ::testing::Values(
        BadInput{"plan " + kScene + " --problem nope", "nope"},
        BadInput{"plan " + kScene + " --strategy sideways", "sideways"},
        BadInput{"plan " + kScene + " --planner NoSuchPlanner", "NoSuchPlanner"},
        BadInput{"plan " + kScene + " --profile 747", "747"}, BadInput{"plan " + kScene + " --schedule soon", "soon"},
        BadInput{"plan " + kScene + " --collision-map map.bmp", "--collision-map"},
        BadInput{"plan " + kScene + " --time-limit -1", "--time-limit"}, BadInput{"plan " + kScene + " --dt 0", "--dt"},
        BadInput{"plan " + kScene + " --blend-tolerance -0.1", "--blend-tolerance"},
        BadInput{"plan " + kScene + " --path-timing fastest", "--path-timing"},
        BadInput{"plan " + kScene + " --jerk-scaling 0", "--jerk-scaling"},
        BadInput{"plan " + kScene + " --acceleration-scaling 1.5", "--acceleration-scaling"},
        BadInput{"plan " + kScene + " --velocity-scaling nan", "--velocity-scaling"},
        BadInput{"plan " + kScene + " --seed x", "--seed"}, BadInput{"plan " + kScene + " --bogus 1", "--bogus"},
        BadInput{"plan /nonexistent/scene.yaml", "/nonexistent/scene.yaml"}, BadInput{"plan", "SCENE"},
        BadInput{"bench --out /tmp/x", "SCENE"}, BadInput{"bench " + kScene + " --runs 0 --out /tmp/x", "--runs"},
        BadInput{"bench " + kScene + " --planners Nope --out /tmp/x", "Nope"},
        BadInput{"bench " + kScene + " --problems nope --out /tmp/x", "nope"}, BadInput{"bench " + kScene, "--out"}),
    badInputName);

}  // namespace

namespace {

// Random pairs keep the sand pool's antennas within their 2° tilt tolerance: before, ±0.3 rad
// wrists made every random pair `no_solution` by definition (the start already tilted).
TEST(BenchCommand, RandomPairsHoldTheAntennasLevel) {
  const std::string out = tempPath("bench_random");
  std::filesystem::remove_all(out);
  const auto r = runCli("bench " + kScene +
                        " --problems crossing --random-problems 4 --seed 7 --runs 1 --strategies time-adjust "
                        "--planners RRTConnect --time-limit 1 --out " +
                        out);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::ifstream runs(out + "/runs.csv");
  std::string line;
  int random = 0, impossible = 0;
  while (std::getline(runs, line)) {
    if (line.find("random_") == std::string::npos) continue;
    ++random;
    if (line.find(",no_solution,") != std::string::npos) ++impossible;
  }
  EXPECT_EQ(random, 4);
  EXPECT_LT(impossible, random) << "every random pair is impossible";
}

}  // namespace
