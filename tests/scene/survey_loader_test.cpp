// The strict loader of a scene's `surveys:` block (issue #16): what it keeps, and each bad input
// it refuses with a message naming the file, the survey, the key and the value.

#include <gtest/gtest.h>

#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace {

using multiarm::Error;
using multiarm::scene::Scene;
using multiarm::scene::SurveyMode;
using multiarm::scene::SurveyPattern;

/// The shipped sand pool without its own surveys, plus @p block.
std::string sandPoolWith(const std::string& block, const std::string& extra_obstacle = "") {
  std::string text = multiarm::test::readFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  const auto at = text.find("\nsurveys:");
  if (at != std::string::npos) text.resize(at + 1);
  if (!extra_obstacle.empty()) {
    const auto obstacles = text.find("\nobstacles:\n");
    text.insert(obstacles + 12, extra_obstacle);
  }
  return text + block;
}

const std::string kGrid = R"(
surveys:
  - name: grid
    pattern: common_offset
    transmitter: transmitter
    receiver: receiver
    surface: sand
    height: 0.15
    home: {transmitter: [5.0, 1.3, 0.7, 0, 0, 0], receiver: [0.7, 4.0, 0.2, 0, 0, 0]}
    lines: {direction: y, from: [5.5, 1.5], length: 3.0, count: 12, spacing: 0.25}
    trace_spacing: 0.05
    offset: 0.6
    speed: 0.2
    mode: continuous
  - name: cmp
    pattern: common_midpoint
    transmitter: transmitter
    receiver: receiver
    surface: sand
    height: 0.15
    height_tolerance: 0.001
    home: {transmitter: [6.5, 2.5, 0.7, 0, 0, 0], receiver: [2.5, 2.5, 0.2, 0, 0, 0]}
    midpoint: [7.0, 3.0]
    direction: y
    offsets: {from: 0.6, to: 3.0, step: 0.1}
    mode: step
    dwell: 0.2
)";

Scene load(const std::string& yaml) {
  return Scene::fromString(yaml, "survey.yaml", multiarm::test::sourcePath("environments"));
}

/// Loads @p yaml expecting an Error whose message holds every one of @p parts.
void expectError(const std::string& yaml, std::initializer_list<std::string> parts) {
  try {
    load(yaml);
    FAIL() << "loaded, expected an error containing " << *parts.begin();
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

/// kGrid with the first occurrence of @p from replaced by @p to.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kGrid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return sandPoolWith(s.replace(at, from.size(), to));
}

TEST(SurveyLoader, KeepsEveryField) {
  const Scene scene = load(sandPoolWith(kGrid));
  ASSERT_EQ(scene.surveys().size(), 2u);
  const auto& g = scene.survey("grid");
  EXPECT_EQ(g.pattern, SurveyPattern::CommonOffset);
  EXPECT_EQ(g.mode, SurveyMode::Continuous);
  EXPECT_EQ(g.transmitter, scene.robotIndex("transmitter"));
  EXPECT_EQ(g.receiver, scene.robotIndex("receiver"));
  EXPECT_EQ(g.surface, scene.obstacleIndex("sand"));
  EXPECT_DOUBLE_EQ(g.surface_z, 0.5);
  EXPECT_DOUBLE_EQ(g.height_tolerance, 0.002);  // the default
  EXPECT_EQ(g.line_axis, 1);
  EXPECT_EQ(g.line_count, 12);
  EXPECT_EQ(g.lineCount(), 12);
  EXPECT_EQ(g.stationsPerLine(), 61);  // k = 0..⌊3.0/0.05⌋, not 60 by rounding down 59.999
  EXPECT_DOUBLE_EQ(g.offset, 0.6);
  EXPECT_EQ(g.home.size(), scene.totalDof());
  EXPECT_DOUBLE_EQ(g.home[scene.robots()[g.receiver].offset + 2], 0.2);
  const auto& c = scene.survey("cmp");
  EXPECT_EQ(c.pattern, SurveyPattern::CommonMidpoint);
  EXPECT_EQ(c.mode, SurveyMode::Step);
  EXPECT_EQ(c.lineCount(), 1);
  EXPECT_EQ(c.stationsPerLine(), 25);
  EXPECT_DOUBLE_EQ(c.dwell, 0.2);
  EXPECT_DOUBLE_EQ(c.speed, 0.0);  // step mode without speed: the joint limits alone
  EXPECT_DOUBLE_EQ(c.height_tolerance, 0.001);
  EXPECT_EQ(scene.surveyIndex("nope"), -1);
}

TEST(SurveyLoader, SceneWithoutSurveysHasNone) { EXPECT_TRUE(load(sandPoolWith("")).surveys().empty()); }

TEST(SurveyLoader, UnknownSurveyNameIsAnError) {
  const Scene scene = load(sandPoolWith(kGrid));
  try {
    scene.survey("nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no survey named 'nope' (surveys: grid, cmp)"), std::string::npos);
  }
}

TEST(SurveyLoader, UnknownKey) {
  expectError(edited("    trace_spacing: 0.05", "    trace_spacing: 0.05\n    triger: 1"),
              {"survey.yaml", "surveys[0](grid).triger", "unknown key", "'triger'"});
  expectError(edited("count: 12,", "count: 12, angle: 3,"), {"surveys[0](grid).lines.angle", "unknown key"});
}

TEST(SurveyLoader, UnknownPatternOrMode) {
  expectError(edited("pattern: common_offset", "pattern: zigzag"),
              {"surveys[0](grid).pattern", "common_offset or common_midpoint", "'zigzag'"});
  expectError(edited("mode: continuous", "mode: fly"), {"surveys[0](grid).mode", "'fly'"});
  expectError(edited("direction: y,", "direction: z,"), {"surveys[0](grid).lines.direction", "'z'"});
}

TEST(SurveyLoader, KeysOfTheOtherPatternOrMode) {
  expectError(edited("    midpoint: [7.0, 3.0]", "    midpoint: [7.0, 3.0]\n    offset: 0.5"),
              {"surveys[1](cmp).offset", "does not apply to a common_midpoint survey"});
  expectError(edited("    mode: continuous", "    mode: continuous\n    dwell: 0.3"),
              {"surveys[0](grid).dwell", "does not apply to continuous mode"});
  expectError(edited("    speed: 0.2\n", ""), {"surveys[0](grid).speed", "missing required key"});
}

TEST(SurveyLoader, BadNumbers) {
  expectError(edited("speed: 0.2", "speed: -0.2"), {"surveys[0](grid).speed", "must be positive", "-0.2"});
  expectError(edited("count: 12", "count: 2.5"), {"surveys[0](grid).lines.count", "whole number", "2.5"});
  expectError(edited("height: 0.15", "height: .nan"), {"surveys[0](grid).height", "finite"});
  expectError(edited("to: 3.0", "to: 0.4"), {"surveys[1](cmp).offsets.to", "larger than offsets.from", "0.4"});
  expectError(edited("trace_spacing: 0.05", "trace_spacing: 4"), {"surveys[0](grid).trace_spacing", "4"});
  expectError(edited("from: [5.5, 1.5]", "from: [5.5]"), {"surveys[0](grid).lines.from", "(x, y) pair"});
}

TEST(SurveyLoader, Robots) {
  expectError(edited("receiver: receiver", "receiver: ghost"), {"surveys[0](grid).receiver", "'ghost'"});
  expectError(edited("receiver: receiver", "receiver: transmitter"),
              {"surveys[0](grid).receiver", "another robot than the transmitter"});
}

TEST(SurveyLoader, SurfaceMustBeABoxObstacle) {
  expectError(edited("surface: sand", "surface: beach"), {"surveys[0](grid).surface", "not an obstacle", "'beach'"});
  const std::string post =
      "  - {name: post, type: cylinder, radius: 0.1, length: 0.5, pose: {xyz: [1.0, 1.0, 0.75]}}\n";
  std::string s = kGrid;
  s.replace(s.find("surface: sand"), 13, "surface: post");
  expectError(sandPoolWith(s, post),
              {"surveys[0](grid).surface", "must be a box obstacle (it is a cylinder)", "'post'"});
}

TEST(SurveyLoader, Home) {
  expectError(edited("receiver: [0.7, 4.0, 0.2, 0, 0, 0]", "receiver: [0.7, 4.0, 0.2, 0, 0]"),
              {"surveys[0](grid).home.receiver", "must have 6 joint values, has 5"});
  expectError(edited("receiver: [0.7, 4.0, 0.2, 0, 0, 0]", "receiver: [0.7, 4.0, 0.9, 0, 0, 0]"),
              {"surveys[0](grid).home.receiver[2]", "outside the limits", "receiver/z_axis", "0.9"});
  expectError(edited(", receiver: [0.7, 4.0, 0.2, 0, 0, 0]", ""),
              {"surveys[0](grid).home.receiver", "missing: every robot needs one"});
  expectError(edited("home: {transmitter", "home: {rover: [1], transmitter"),
              {"surveys[0](grid).home.rover", "not a robot"});
}

TEST(SurveyLoader, Names) {
  expectError(edited("name: cmp", "name: grid"), {"surveys[1]", "duplicate survey name", "'grid'"});
  expectError(sandPoolWith("surveys: {a: 1}\n"), {"survey.yaml: surveys: must be a list"});
  expectError(edited("  - name: grid\n", "  - pattern_only: 1\n"), {"surveys[0]", "name", "missing required key"});
}

}  // namespace
