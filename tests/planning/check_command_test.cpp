// `multiarm check`: the problems of the sand pool, and the re-check of good and bad trajectory files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm {
namespace {

using nlohmann::json;

const std::string kScene = test::sourcePath("environments/sand_pool.yaml");

const scene::Scene& sandPool() {
  static const scene::Scene s = scene::Scene::fromFile(kScene);
  return s;
}

/// Rest-to-rest quintic from a to b in T seconds, sampled every dt: q, q̇, q̈.
struct Sample {
  double t;
  Eigen::VectorXd q, v, a;
};
std::vector<Sample> quintic(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double T, double dt) {
  std::vector<Sample> out;
  const int n = static_cast<int>(std::round(T / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt, u = t / T;
    const double s = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    const double ds = (30 * u * u - 60 * u * u * u + 30 * std::pow(u, 4)) / T;
    const double dds = (60 * u - 180 * u * u + 120 * u * u * u) / (T * T);
    out.push_back({t, a + s * (b - a), ds * (b - a), dds * (b - a)});
  }
  return out;
}

json robotJson(const scene::Robot& robot, const std::vector<Sample>& samples) {
  json points = json::array();
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  for (const Sample& s : samples) {
    points.push_back({{"t", s.t}, {"positions", vec(s.q)}, {"velocities", vec(s.v)}, {"accelerations", vec(s.a)}});
  }
  return {{"name", robot.name}, {"joint_names", robot.jointNames()}, {"points", points}};
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

/// `first` then `second` back to back, the second shifted by the first's duration.
std::vector<Sample> then(std::vector<Sample> first, const std::vector<Sample>& second) {
  const double t0 = first.back().t;
  for (std::size_t k = 1; k < second.size(); ++k) {
    first.push_back(second[k]);
    first.back().t += t0;
  }
  return first;
}

/// The crossing problem solved by taking turns: the receiver scans its line while the transmitter
/// waits 2 m away, then the transmitter scans while the receiver waits at its goal, 2 m off the
/// line. With `blocker`, the transmitter instead stays parked on the receiver's line.
json crossingTrajectory(bool blocker) {
  const scene::Scene& scene = sandPool();
  const scene::Problem& p = scene.problem("crossing");
  const double T = 16.0, dt = 0.1;  // each move: 4 m, peak 0.47 m/s and 0.09 m/s² (limits 0.5, 0.5)
  const Eigen::VectorXd tx0 = p.arms[0].start, tx1 = p.arms[0].goal, rx0 = p.arms[1].start, rx1 = p.arms[1].goal;
  json j;
  j["scene"] = scene.name();
  j["strategy"] = "test";
  j["status"] = "solved";
  if (blocker) {
    Eigen::VectorXd tx = tx0;
    tx.head(3) << 6.5, 2.5, 1.0;  // transmitter antenna at (7, 3), on the receiver's line
    j["problem"] = nullptr;
    j["robots"] = {robotJson(scene.robots()[0], quintic(tx, tx, T, dt)),
                   robotJson(scene.robots()[1], quintic(rx0, rx1, T, dt))};
  } else {
    // The transmitter lifts its antenna over the receiver's girder, the receiver crosses under it,
    // then the transmitter travels lifted and sets down (its lowered mast cannot cross the girder).
    Eigen::VectorXd up0 = tx0, up1 = tx1;
    up0[2] = up1[2] = 0.04;
    j["problem"] = "crossing";
    j["robots"] = {robotJson(scene.robots()[0], then(then(quintic(tx0, up0, T, dt), quintic(up0, up0, T, dt)),
                                                     then(quintic(up0, up1, T, dt), quintic(up1, tx1, T, dt)))),
                   robotJson(scene.robots()[1], then(then(quintic(rx0, rx0, T, dt), quintic(rx0, rx1, T, dt)),
                                                     then(quintic(rx1, rx1, T, dt), quintic(rx1, rx1, T, dt))))};
  }
  return j;
}

// The portal cell's loader runs through the press on its own straight path; the unloader passes
// above it.
TEST(CheckCommand, NamesTheRobotWhosePathHitsAnObstacle) {
  const auto r = test::runCli("check " + test::sourcePath("environments/portal_cell.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  ASSERT_EQ(out["problems"].size(), 1u);
  const json& hits = out["problems"][0]["path_obstacle_hits"];
  ASSERT_EQ(hits.size(), 1u) << hits.dump();
  EXPECT_EQ(hits[0]["robot"], "loader");
  EXPECT_EQ(hits[0]["colliding_pair"][1], "press");
  EXPECT_GT(hits[0]["s"].get<double>(), 0.0);
  EXPECT_LT(hits[0]["s"].get<double>(), 1.0);
}

TEST(CheckCommand, ProblemsOfTheSandPool) {
  const auto r = test::runCli("check " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["scene"], "sand_pool");
  ASSERT_EQ(out["problems"].size(), 5u);
  const std::map<std::string, std::pair<std::string, bool>> expected = {{"crossing", {"perpendicular", true}},
                                                                        {"acute", {"acute", true}},
                                                                        {"obtuse", {"obtuse", true}},
                                                                        {"head_on", {"head-on", false}},
                                                                        {"san_diego", {"san-diego", false}}};
  for (const json& p : out["problems"]) {
    SCOPED_TRACE(p["name"].get<std::string>());
    const auto& e = expected.at(p["name"]);
    EXPECT_EQ(p["collision_type"], e.first);
    EXPECT_EQ(p["time_adjustable"], e.second);       // from the collision map of the profiled motion
    EXPECT_EQ(p["rule_time_adjustable"], e.second);  // the sec. 4.1 angle rule agrees on the sand pool
    EXPECT_EQ(p["rule_agrees_with_map"], true);
    EXPECT_EQ(p["time_adjustment"]["solved"], e.second);
    EXPECT_TRUE(p["path_obstacle_hits"].empty()) << p["path_obstacle_hits"].dump();  // antennas stay above the sand
    for (const char* state : {"start", "goal"}) {
      EXPECT_EQ(p[state]["valid"], true);
      EXPECT_TRUE(p[state]["colliding_pair"].is_null());
      EXPECT_GT(p[state]["robot_distance_m"].get<double>(), 0.1);
      EXPECT_GT(p[state]["obstacle_distance_m"].get<double>(), 0.0);
    }
  }
  const auto one = test::runCli("check " + kScene + " --problem head_on");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(json::parse(one.out)["problems"].size(), 1u);
}

TEST(CheckCommand, GoodTrajectoryPasses) {
  const std::string file = writeFile("check_good.json", crossingTrajectory(false).dump());
  const auto r = test::runCli("check " + kScene + " --trajectory " + file);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["ok"], true);
  EXPECT_EQ(out["problem"], "crossing");
  for (const char* c :
       {"position_limits", "velocity_limits", "acceleration_limits", "continuity", "endpoints", "collision"}) {
    EXPECT_EQ(out["checks"][c]["ok"], true) << c;
  }
  EXPECT_EQ(out["checks"]["collision"]["samples"], 641);
  EXPECT_EQ(out["checks"]["collision"]["segments_certified"], 640);
  EXPECT_GT(out["checks"]["collision"]["min_robot_distance_m"].get<double>(), 0.1);
  EXPECT_NEAR(out["checks"]["collision"]["min_obstacle_distance_m"].get<double>(), 0.1,
              1e-6);  // the receiver's girder over the walls
}

// Issue #19, defect 20: a plan written at a coarse --dt checks, because check certifies the exact
// trajectory the file carries; the same file without it falls back to the samples (and at 0.2 s
// the chords between them cannot carry the certificate, as before).
TEST(CheckCommand, CoarsePlanChecksOnItsExactTrajectoryAndSampleOnlyFilesFallBack) {
  const std::string file = writeFile("check_coarse.json", "");
  const auto planned = test::runCli("plan " + kScene + " --problem crossing --dt 0.2 --out " + file + " --force");
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const auto r = test::runCli("check " + kScene + " --trajectory " + file);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["certified_from"], "piecewise_polynomial");
  EXPECT_EQ(out["checks"]["samples_match"]["ok"], true);
  json old = json::parse(test::readFile(file));
  for (json& robot : old["robots"]) robot.erase("piecewise_polynomial");
  const auto s = test::runCli("check " + kScene + " --trajectory " + writeFile("check_coarse_old.json", old.dump()));
  ASSERT_NE(s.exit_code, 2) << s.err;
  EXPECT_EQ(json::parse(s.out)["certified_from"], "samples");
}

TEST(CheckCommand, CollidingTrajectoryFails) {
  const std::string file = writeFile("check_collide.json", crossingTrajectory(true).dump());
  const auto r = test::runCli("check " + kScene + " --trajectory " + file);
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["ok"], false);
  EXPECT_EQ(out["checks"]["collision"]["ok"], false);
  EXPECT_EQ(out["checks"]["position_limits"]["ok"], true);
  const json& first = out["checks"]["collision"]["first"];
  EXPECT_GT(first["t"].get<double>(), 0.0);
  EXPECT_LT(first["t"].get<double>(), 8.0);  // before the receiver reaches the line's middle
}

TEST(CheckCommand, LimitAndContinuityViolationsFail) {
  json j = crossingTrajectory(false);
  // Velocity over the limit at one sample, and a jump in position at another.
  j["robots"][1]["points"][80]["velocities"][0] = 0.9;
  j["robots"][1]["points"][40]["positions"][1] = 2.6;
  const auto r = test::runCli("check " + kScene + " --trajectory " + writeFile("check_limits.json", j.dump()));
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["checks"]["velocity_limits"]["ok"], false);
  EXPECT_EQ(out["checks"]["velocity_limits"]["first"]["robot"], "receiver");
  EXPECT_EQ(out["checks"]["velocity_limits"]["first"]["joint"], "x_axis");
  EXPECT_NEAR(out["checks"]["velocity_limits"]["first"]["t"].get<double>(), 8.0, 1e-9);
  EXPECT_EQ(out["checks"]["continuity"]["ok"], false);
  EXPECT_EQ(out["checks"]["position_limits"]["ok"], true);
  // Endpoints that are not the problem's.
  json e = crossingTrajectory(false);
  e["problem"] = "acute";
  const auto r2 = test::runCli("check " + kScene + " --trajectory " + writeFile("check_ends.json", e.dump()));
  ASSERT_EQ(r2.exit_code, 1) << r2.out << r2.err;
  EXPECT_EQ(json::parse(r2.out)["checks"]["endpoints"]["ok"], false);
}

TEST(CheckCommand, BadInputIsOneLineAndExitTwo) {
  json wrong_length = crossingTrajectory(false);
  wrong_length["robots"][1]["points"][3]["positions"].erase(0);
  json unknown_robot = crossingTrajectory(false);
  unknown_robot["robots"][0]["name"] = "sender";
  json missing_robot = crossingTrajectory(false);
  missing_robot["robots"].erase(0);
  json bad_number = crossingTrajectory(false);
  bad_number["robots"][0]["points"][2]["t"] = "soon";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"check", "missing the scene file"},
      {"check " + kScene + " --problem nowhere", "nowhere"},
      {"check " + kScene + " --trajectory /nonexistent/plan.json", "/nonexistent/plan.json"},
      {"check " + kScene + " --trajectory " + writeFile("bad.json", "{\"robots\": ["), "not valid JSON"},
      {"check " + kScene + " --trajectory " + writeFile("len.json", wrong_length.dump()),
       "robots[1].points[3].positions: expected 6 numbers"},
      {"check " + kScene + " --trajectory " + writeFile("who.json", unknown_robot.dump()), "robots[0].name"},
      {"check " + kScene + " --trajectory " + writeFile("miss.json", missing_robot.dump()), "'transmitter'"},
      {"check " + kScene + " --trajectory " + writeFile("num.json", bad_number.dump()), "robots[0].points[2].t"},
      {"check " + kScene + " --trajectory x.json --problem crossing", "exclude each other"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = test::runCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_EQ(test::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace multiarm
