// io::readPlanJson: a plan file back into samples per robot, and every kind of bad file it rejects.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "multiarm/core/error.hpp"
#include "multiarm/io/plan_file.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace {

using nlohmann::json;
namespace io = multiarm::io;

using multiarm::test::sandPool;

std::vector<double> vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

/// Both robots resting at the crossing's start for 1 s (two points each), the receiver's joints
/// written in reverse order.
json restingPlan() {
  const auto& scene = sandPool();
  const auto& p = scene.problem("crossing");
  json robots = json::array();
  for (int r = 0; r < 2; ++r) {
    const auto& robot = scene.robots()[static_cast<std::size_t>(r)];
    std::vector<std::string> names = robot.jointNames();
    std::vector<double> q = vec(p.arms[static_cast<std::size_t>(r)].start);
    if (r == 1) {
      std::reverse(names.begin(), names.end());
      std::reverse(q.begin(), q.end());
    }
    const std::vector<double> zero(q.size(), 0.0);
    json points = json::array();
    for (double t : {0.0, 1.0}) {
      points.push_back({{"t", t}, {"positions", q}, {"velocities", zero}, {"accelerations", zero}});
    }
    robots.push_back({{"name", robot.name}, {"joint_names", names}, {"points", points}});
  }
  return {{"scene", "sand_pool"}, {"problem", "crossing"}, {"status", "solved"}, {"robots", robots}};
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "plan_file_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(PlanFile, ReadsSamplesInSceneAndJointOrder) {
  const io::PlanFile f = io::readPlanJson(write("good.json", restingPlan().dump()), sandPool());
  ASSERT_TRUE(f.problem.has_value());
  EXPECT_EQ(*f.problem, "crossing");
  EXPECT_EQ(f.status, "solved");
  ASSERT_EQ(f.trajectories.size(), 2u);
  const auto& p = sandPool().problem("crossing");
  for (std::size_t r = 0; r < 2; ++r) {
    ASSERT_EQ(f.trajectories[r].t.size(), 2u);
    EXPECT_DOUBLE_EQ(f.trajectories[r].t[1], 1.0);
    // The receiver's reversed joint list comes back in the robot's own order.
    EXPECT_TRUE(multiarm::test::matrixNear(f.trajectories[r].positions[0], p.arms[r].start, 0.0));
    EXPECT_EQ(f.trajectories[r].velocities[1].size(), 6);
  }
}

TEST(PlanFile, BadFilesNameTheFileTheFieldAndTheValue) {
  json wrong_length = restingPlan();
  wrong_length["robots"][1]["points"][1]["positions"].erase(0);
  json unknown_robot = restingPlan();
  unknown_robot["robots"][0]["name"] = "sender";
  json twice = restingPlan();
  twice["robots"][1]["name"] = "transmitter";
  json missing_robot = restingPlan();
  missing_robot["robots"].erase(0);
  json bad_number = restingPlan();
  bad_number["robots"][0]["points"][1]["t"] = "soon";
  json unknown_joint = restingPlan();
  unknown_joint["robots"][0]["joint_names"][2] = "z_axle";
  json repeated_joint = restingPlan();
  repeated_joint["robots"][0]["joint_names"][2] = "x_axis";
  json other_problem = restingPlan();
  other_problem["problem"] = "elsewhere";
  json unsolved = restingPlan();
  unsolved["status"] = "no_solution";
  unsolved["robots"][0]["points"] = json::array();
  json no_velocities = restingPlan();
  no_velocities["robots"][1]["points"][0].erase("velocities");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not_json.json|{\"robots\": [", "not valid JSON"},
      {"len.json|" + wrong_length.dump(), "robots[1].points[1].positions: expected 6 numbers"},
      {"who.json|" + unknown_robot.dump(), "robots[0].name: robot 'sender'"},
      {"twice.json|" + twice.dump(), "appears twice"},
      {"miss.json|" + missing_robot.dump(), "'transmitter'"},
      {"num.json|" + bad_number.dump(), "robots[0].points[1].t: expected a number"},
      {"joint.json|" + unknown_joint.dump(), "robots[0].joint_names[2]: 'z_axle'"},
      {"joint2.json|" + repeated_joint.dump(), "joint 'x_axis' appears twice"},
      {"problem.json|" + other_problem.dump(), "problem: 'elsewhere'"},
      {"unsolved.json|" + unsolved.dump(), "status is 'no_solution'"},
      {"novel.json|" + no_velocities.dump(), "robots[1].points[0].velocities: missing"},
      {"array.json|[]", "(root): expected an object"},
  };
  for (const auto& [spec, needle] : cases) {
    const std::string name = spec.substr(0, spec.find('|'));
    SCOPED_TRACE(name);
    const std::string path = write(name, spec.substr(spec.find('|') + 1));
    try {
      io::readPlanJson(path, sandPool());
      ADD_FAILURE() << "accepted";
    } catch (const multiarm::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  }
  EXPECT_THROW(io::readPlanJson("/nonexistent/plan.json", sandPool()), multiarm::Error);
}

}  // namespace
