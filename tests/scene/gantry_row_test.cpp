// The generated gantry row (scene/gantry_row.hpp): it loads, it is deterministic, its problems
// send each gantry into ground a neighbour occupies at the start, bad requests are refused, and
// the shipped rows are what the generator writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/gantry_row.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

namespace fs = std::filesystem;

// Writes a generated row into a fresh folder and loads it.
Scene loadRow(const GantryRowRequest& request, const std::string& folder) {
  const GantryRow row = generateGantryRow(request);
  const fs::path dir = fs::path(::testing::TempDir()) / folder;
  fs::remove_all(dir);
  fs::create_directories(dir / "robots");
  std::ofstream(dir / request.urdf_path) << row.urdf;
  const fs::path yaml = dir / (request.name + ".yaml");
  std::ofstream(yaml) << row.scene_yaml;
  return Scene::fromFile(yaml.string());
}

TEST(GantryRow, LoadsWithOneGantryPerCellAndThreeProblems) {
  for (int n : {2, 3, 5, 10, 64}) {
    SCOPED_TRACE(n);
    GantryRowRequest request;
    request.count = n;
    const Scene s = loadRow(request, "gantry_row_load_" + std::to_string(n));
    ASSERT_EQ(s.robotCount(), n);
    EXPECT_EQ(s.totalDof(), 6 * n);
    ASSERT_EQ(s.problems().size(), 3u);
    EXPECT_EQ(s.problems()[0].name, "shift_east");
    ASSERT_EQ(s.obstacles().size(), 1u);
    EXPECT_NEAR(s.obstacles()[0].shape.size.x(), 3.0 * n, 1e-9);  // default: 3 m of bed per gantry
    // The bridge carries the girder and both legs.
    EXPECT_EQ(s.robots()[0].links[s.robots()[0].linkIndex("bridge")].shapes.size(), 3u);
  }
}

TEST(GantryRow, EveryGoalLiesInGroundANeighbourOccupiesAtTheStart) {
  GantryRowRequest request;
  request.count = 6;
  request.seed = 7;
  const Scene s = loadRow(request, "gantry_row_goals");
  const int n = s.robotCount();
  for (const Problem& p : s.problems()) {
    SCOPED_TRACE(p.name);
    int free_ground = 0;
    for (int i = 0; i < n; ++i) {
      const double goal = p.arms[i].goal[0];
      EXPECT_NE(goal, p.arms[i].start[0]) << "every gantry moves";
      // A neighbour's ground: its girder's far face (0.45 m behind its carriage's centre) to its
      // carriage's front (0.2 m ahead).
      bool in_neighbour = false;
      for (int k : {i - 1, i + 1}) {
        if (k < 0 || k >= n) continue;
        const double x = p.arms[k].start[0];
        in_neighbour = in_neighbour || (goal >= x - 0.45 && goal <= x + 0.2);
      }
      if (!in_neighbour) ++free_ground;
      // The order on the rails holds at the goal, with room between carriages.
      if (i > 0) {
        EXPECT_GE(goal - p.arms[i - 1].goal[0], kGantryRowMinSpacing);
      }
    }
    // Only the end gantry of each direction of travel goes to free ground (one or two).
    EXPECT_LE(free_ground, p.name == "split" ? 2 : 1);
  }
}

TEST(GantryRow, SameRequestSameBytesOtherSeedOtherProblems) {
  GantryRowRequest a;
  a.count = 5;
  a.seed = 3;
  GantryRowRequest b = a;
  EXPECT_EQ(generateGantryRow(a).scene_yaml, generateGantryRow(b).scene_yaml);
  b.seed = 4;
  EXPECT_NE(generateGantryRow(a).scene_yaml, generateGantryRow(b).scene_yaml);
  EXPECT_EQ(generateGantryRow(a).urdf, generateGantryRow(b).urdf);  // the rig does not depend on the seed
}

TEST(GantryRow, BedLengthSetsTheRailsAndCells) {
  GantryRowRequest request;
  request.count = 4;
  request.bed_length = 10.0;
  const Scene s = loadRow(request, "gantry_row_bed");
  EXPECT_NEAR(s.obstacles()[0].shape.size.x(), 10.0, 1e-9);
  EXPECT_NEAR(s.problems()[0].arms[1].start[0], 2.5 * 1.5, 1e-6);  // cell centres at 2.5 (i + 0.5)
  // x_axis narrowed by the neighbours always beside it.
  EXPECT_NEAR(s.robots()[1].lower[0], kGantryRowMinSpacing, 1e-9);
  EXPECT_NEAR(s.robots()[1].upper[0], 10.0 - 2 * kGantryRowMinSpacing, 1e-9);
}

TEST(GantryRow, BadRequestsAreRefusedNamingTheValue) {
  auto message = [](const GantryRowRequest& r) {
    try {
      generateGantryRow(r);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  GantryRowRequest r;
  r.count = 1;
  EXPECT_NE(message(r).find("count must be in 2..64 (value: 1)"), std::string::npos) << message(r);
  r.count = 65;
  EXPECT_NE(message(r).find("(value: 65)"), std::string::npos) << message(r);
  r.count = 4;
  r.bed_length = 7.9;
  EXPECT_NE(message(r).find("too short for 4 gantries"), std::string::npos) << message(r);
  r.bed_length = 8.0;
  EXPECT_EQ(message(r), "no error");
  r.bed_length = std::nan("");
  EXPECT_NE(message(r).find("finite"), std::string::npos) << message(r);
  r.bed_length = 2000.0;
  EXPECT_NE(message(r).find("at most"), std::string::npos) << message(r);
}

TEST(GantryRow, ShippedRowsAreWhatTheGeneratorWrites) {
  for (int n : {4, 8}) {
    SCOPED_TRACE(n);
    GantryRowRequest request;
    request.count = n;
    request.name = "gantry_row_" + std::to_string(n);
    request.urdf_path = "robots/" + request.name + ".urdf";
    const GantryRow row = generateGantryRow(request);
    EXPECT_EQ(test::readFile(test::sourcePath("environments/" + request.name + ".yaml")), row.scene_yaml);
    EXPECT_EQ(test::readFile(test::sourcePath("environments/" + request.urdf_path)), row.urdf);
  }
}

}  // namespace
}  // namespace multiarm::scene
