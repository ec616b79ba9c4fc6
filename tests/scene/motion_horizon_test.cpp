// Defect 5 of issue #19: limits so small that a problem's motion outlasts the horizon are bad
// input, refused when the scene loads (planning used to loop for ever or run out of memory).
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/motion_horizon.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

std::string scene(const std::string& velocity, const std::string& acceleration, const std::string& extra = "") {
  return R"(name: slow
units: SI
robots:
  - name: only
    urdf: robots/gantry.urdf
    velocity_limits: )" +
         velocity + "\n    acceleration_limits: " + acceleration + R"(
problems:
  - name: move
    start: {only: [1, 1, 0, 0, 0, 0]}
    goal: {only: [3, 1, 0, 0, 0, 0]}
)" + extra;
}

Scene load(const std::string& yaml) { return Scene::fromString(yaml, "slow.yaml", test::sourcePath("environments")); }

std::string loadError(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MotionHorizon, MinimumDurationIsTheVelocityOrAccelerationBound) {
  // 2 m on x_axis: at 0.5 m/s at least 4 s; from rest to rest at 0.5 m/s² at least 2·sqrt(4) = 4 s.
  const Scene a = load(scene("0.5", "0.5"));
  int joint = -2;
  EXPECT_DOUBLE_EQ(minimumMotionDuration(a.robots()[0], a.problems()[0].arms[0], &joint), 4.0);
  EXPECT_EQ(joint, 0);
  // Slow acceleration dominates: 2·sqrt(2 / 0.02) = 20 s > 2 / 0.5.
  const Scene b = load(scene("0.5", "0.02"));
  EXPECT_DOUBLE_EQ(minimumMotionDuration(b.robots()[0], b.problems()[0].arms[0]), 20.0);
  // Lift-off and set-down knots lengthen the path the velocity bound sees.
  const Scene c = load(scene("0.5", "100", R"(  - name: via
    start: {only: [1, 1, 0, 0, 0, 0]}
    lift_off: {only: [1, 1, 0.5, 0, 0, 0]}
    set_down: {only: [3, 1, 0.5, 0, 0, 0]}
    goal: {only: [3, 1, 0, 0, 0, 0]}
)"));
  EXPECT_DOUBLE_EQ(minimumMotionDuration(c.robots()[0], c.problems()[1].arms[0], &joint), 4.0);  // z: 1 m at 0.3 < 4
  EXPECT_EQ(joint, 0);
}

TEST(MotionHorizon, TinyLimitsAreRefusedNamingTheJoint) {
  for (const auto& [v, shown] : {std::pair<std::string, std::string>{"1e-300", "1e-300"}, {"1e-5", "1e-05"}}) {
    const std::string m = loadError(scene(v, "0.5"));
    EXPECT_NE(m.find("slow.yaml: problem 'move': robot 'only': needs at least "), std::string::npos) << m;
    EXPECT_NE(m.find("(joint 'x_axis': velocity limit " + shown), std::string::npos) << m;
    EXPECT_NE(m.find("beyond the motion horizon of 3600 s"), std::string::npos) << m;
  }
  EXPECT_NE(loadError(scene("0.5", "1e-300")).find("acceleration limit 1e-300"), std::string::npos);
  // Slow but real: 2 m at 1 mm/s is 2000 s, inside the hour.
  EXPECT_EQ(loadError(scene("0.001", "0.5")), "no error");
}

TEST(MotionHorizon, GivenDurationsBeyondTheHorizonAreRefused) {
  const std::string via = R"(  - name: long
    start: {only: [1, 1, 0, 0, 0, 0]}
    lift_off: {only: [1, 1, 0.5, 0, 0, 0]}
    set_down: {only: [3, 1, 0.5, 0, 0, 0]}
    goal: {only: [3, 1, 0, 0, 0, 0]}
    durations: {only: [1, 1e300, 1]}
)";
  const std::string m = loadError(scene("0.5", "0.5", via));
  EXPECT_NE(m.find("problem 'long': robot 'only': durations add up to 1e+300 s, beyond the motion horizon"),
            std::string::npos)
      << m;
  const Scene ok = load(scene("0.5", "0.5"));
  EXPECT_THROW(checkMotionHorizon(ok, 1.0), Error);  // the horizon is the caller's to choose
  EXPECT_NO_THROW(checkMotionHorizon(ok, 4.0));
}

}  // namespace
}  // namespace multiarm::scene
