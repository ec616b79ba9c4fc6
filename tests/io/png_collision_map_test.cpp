// Image export of a collision map: a disc-shaped obstacle region in the middle of the map.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "multiarm/core/error.hpp"
#include "multiarm/io/png_collision_map.hpp"

namespace mio = multiarm::io;
namespace mp = multiarm::planning;

namespace {

mp::time_adjustment::CollisionMap discMap() {
  mp::time_adjustment::CollisionMapRequest req;
  req.max_depth = 5;
  return mp::time_adjustment::CollisionMap::compute(
      [](double s1, double s2, double) { return std::hypot(s1 - 0.5, s2 - 0.5) - 0.2; },
      mp::time_adjustment::DisplacementBound::linear(1.0), mp::time_adjustment::DisplacementBound::linear(1.0), req);
}

TEST(CollisionMapImage, WritesPngPpmPgm) {
  const mp::time_adjustment::CollisionMap m = discMap();
  ASSERT_FALSE(m.empty());
  mp::time_adjustment::MapCurve c;
  c.s1 = {0.0, 0.5, 1.0};
  c.s2 = {0.0, 0.2, 1.0};
  for (const char* ext : {".png", ".ppm", ".pgm"}) {
    const std::string path = ::testing::TempDir() + "multiarm_map_test" + ext;
    mio::writeCollisionMapImage(m, path, {c}, 2);
    std::ifstream in(path, std::ios::binary);
    std::string head(8, '\0');
    in.read(head.data(), 8);
    if (std::string(ext) == ".png")
      EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8));
    else
      EXPECT_EQ(head[0], 'P');
    std::remove(path.c_str());
  }
}

TEST(CollisionMapImage, RejectsUnknownExtensionAndScale) {
  const mp::time_adjustment::CollisionMap m = discMap();
  EXPECT_THROW(mio::writeCollisionMapImage(m, "map.bmp"), multiarm::Error);
  EXPECT_THROW(mio::writeCollisionMapImage(m, ::testing::TempDir() + "map.png", {}, 0), multiarm::Error);
}

}  // namespace
