// planSurvey()'s bad input (issue #16): what needs kinematics and collision to see — a station
// out of reach or off the surface, an offset the rig cannot hold, a speed a joint cannot give,
// home in collision — each a multiarm::Error naming the file, the survey, the key and the value.

#include <gtest/gtest.h>

#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/survey/survey_plan.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace {

using namespace multiarm;

/// The shipped sand pool with @p from replaced by @p to in its surveys block.
scene::Scene edited(const std::string& from, const std::string& to) {
  std::string text = test::readFile(test::sourcePath("environments/sand_pool.yaml"));
  const auto at = text.find(from, text.find("\nsurveys:"));
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return scene::Scene::fromString(text, "pool.yaml", test::sourcePath("environments"));
}

void expectError(const scene::Scene& scene, const std::string& survey, std::initializer_list<std::string> parts,
                 const planning::survey::SurveyOptions& options = {}) {
  try {
    planning::survey::planSurvey(scene, survey, options);
    FAIL() << "planned, expected an error containing " << *parts.begin();
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(SurveyBadInput, StationOutOfReach) {
  // The receiver's tool covers world x 4.5-9.5: a grid from x = 4.0 starts outside it.
  expectError(edited("from: [5.5, 1.5]", "from: [4.0, 1.5]"), "grid_common_offset",
              {"pool.yaml: surveys[0](grid_common_offset).lines", "station 0 (line 0)",
               "receiver antenna at (4, 1.2, 0.65)", "outside what robot 'receiver' can reach", "(value: (4, 1.5))"});
  // Lines running past midpoint y = 5.5 - 0.3 take the transmitter out of reach at the first such station.
  expectError(
      edited("length: 3.0", "length: 4.0"), "grid_common_offset",
      {"surveys[0](grid_common_offset).lines", "station 75 (line 0)", "transmitter antenna at (5.5, 5.55, 0.65)",
       "joint 'transmitter/y_axis' would be at 5.05, outside its limits [0, 5]", "(value: (5.5, 5.25))"});
  // Offsets past 5.0 m put the transmitter beyond y = 5.5.
  expectError(edited("to: 3.0", "to: 5.2"), "cmp_center",
              {"surveys[1](cmp_center).offsets", "station 45", "transmitter antenna at (7, 5.55, 0.65)"});
}

TEST(SurveyBadInput, RunInOutOfReach) {
  // The last station reachable, the run-out 0.08 m beyond it not.
  expectError(edited("from: [5.5, 1.5]", "from: [5.5, 0.85]"), "grid_common_offset",
              {"surveys[0](grid_common_offset).lines", "run-in of line 0", "receiver antenna at (5.5, 0.47",
               "joint 'receiver/x_axis' would be at -0.02"});
}

TEST(SurveyBadInput, StationNotOverTheSurface) {
  const std::string before =
      "  - name: sand\n    type: box\n    size: [10.0, 6.0, 0.5]\n    pose: {xyz: [5.0, 3.0, 0.25]}";
  std::string text = test::readFile(test::sourcePath("environments/sand_pool.yaml"));
  text.replace(text.find(before), before.size(),
               "  - name: sand\n    type: box\n    size: [10.0, 3.0, 0.5]\n    pose: {xyz: [5.0, 1.5, 0.25]}");
  const auto scene = scene::Scene::fromString(text, "pool.yaml", test::sourcePath("environments"));
  expectError(scene, "grid_common_offset", {"surveys[0](grid_common_offset).lines", "not over the surface 'sand'"});
}

TEST(SurveyBadInput, OffsetTooSmall) {
  // 0.3 m: the antennas' 0.3 m boxes touch.
  expectError(edited("offset: 0.6", "offset: 0.3"), "grid_common_offset",
              {"surveys[0](grid_common_offset).offset", "cannot hold this offset without touching", "station 0",
               "safety distance is 0.1", "(value: 0.3)"});
  expectError(edited("from: 0.6, to", "from: 0.35, to"), "cmp_center",
              {"surveys[1](cmp_center).offsets.from", "cannot hold this offset", "(value: 0.35)"});
}

TEST(SurveyBadInput, SpeedTheJointsCannotGive) {
  expectError(edited("speed: 0.2", "speed: 0.6"), "grid_common_offset",
              {"surveys[0](grid_common_offset).speed", "joint 'transmitter/y_axis' at 0.6", "velocity limit 0.5",
               "(value: 0.6)"});
  // Step mode: `speed` caps the moves; the joints must still be able to give it.
  expectError(edited("dwell: 0.2", "dwell: 0.2\n    speed: 0.7"), "cmp_center",
              {"surveys[1](cmp_center).speed", "velocity limit 0.5", "(value: 0.7)"});
}

TEST(SurveyBadInput, HomeInCollision) {
  // The receiver's antenna where the transmitter's is.
  expectError(edited("receiver: [0.62, 4.0, 0.2,", "receiver: [1.22, 4.5, 0.2,"), "grid_common_offset",
              {"surveys[0](grid_common_offset).home: in collision", "transmitter/", "receiver/"});
}

TEST(SurveyBadInput, OptionsAndNames) {
  const auto& scene = test::sandPool();
  expectError(scene, "nope", {"no survey named 'nope'", "grid_common_offset, cmp_center"});
  planning::survey::SurveyOptions from;
  from.from_line = 12;
  expectError(scene, "grid_common_offset", {"from_line must be in [0, 11]", "(value: 12)"}, from);
  planning::survey::SurveyOptions spline;
  spline.plan.profile = trajectory::ProfileType::CubicSpline;
  expectError(scene, "cmp_center", {"surveys[1](cmp_center)", "profile 'spline'", "(value: spline)"}, spline);
}

}  // namespace
