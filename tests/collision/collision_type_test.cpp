// The sec. 4.1 classifier on synthetic straight-line tip paths.
#include <gtest/gtest.h>

#include <cmath>

#include "multiarm/collision/collision_type.hpp"
#include "multiarm/core/error.hpp"

namespace multiarm::collision {
namespace {

std::vector<Eigen::Vector3d> line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int n = 101) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < n; ++k) p.push_back(from + (to - from) * (double(k) / (n - 1)));
  return p;
}

Eigen::Vector3d dir(double degrees) {
  const double a = degrees * M_PI / 180.0;
  return Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
}

TEST(CollisionType, EachTypeByAngle) {
  const auto a = line(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0));
  struct Case {
    double degrees;
    CollisionType type;
    bool adjustable;
  };
  for (const Case& c : {Case{45, CollisionType::Acute, true}, Case{135, CollisionType::Obtuse, true},
                        Case{90, CollisionType::Perpendicular, true}, Case{93, CollisionType::Perpendicular, true},
                        Case{0, CollisionType::SanDiego, false}, Case{180, CollisionType::HeadOn, false},
                        Case{20, CollisionType::Acute, true}, Case{172, CollisionType::HeadOn, false},
                        Case{8, CollisionType::SanDiego, false}}) {
    SCOPED_TRACE(c.degrees);
    const auto b = line(-dir(c.degrees), dir(c.degrees));
    const CollisionTypeResult r = classifyCollision(a, b, 50);
    EXPECT_EQ(r.type, c.type) << toString(r.type);
    EXPECT_EQ(r.time_adjustable, c.adjustable);
    EXPECT_NEAR(r.angle, c.degrees * M_PI / 180.0, 1e-9);
    EXPECT_EQ(r.sample, 50);
  }
}

TEST(CollisionType, NoneAndStanding) {
  const auto a = line(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0));
  const CollisionTypeResult none = classifyCollision(a, a, -1);
  EXPECT_EQ(none.type, CollisionType::None);
  EXPECT_TRUE(none.time_adjustable);
  // b stands still on a's path: the front object with speed 0, only a path change helps.
  const std::vector<Eigen::Vector3d> standing(a.size(), Eigen::Vector3d(0.5, 0, 0));
  const CollisionTypeResult r = classifyCollision(a, standing, 70);
  EXPECT_EQ(r.type, CollisionType::SanDiego);
  EXPECT_FALSE(r.time_adjustable);
}

TEST(CollisionType, DirectionIsLocalToTheCollision) {
  // a rises vertically, then runs along x (a lift-off); the collision is on the level part.
  std::vector<Eigen::Vector3d> a = line(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 50);
  const auto level = line(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(2, 0, 1), 51);
  a.insert(a.end(), level.begin(), level.end());
  const auto b = line(Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(1, 1, 1), 101);
  const CollisionTypeResult r = classifyCollision(a, b, 75);
  EXPECT_EQ(r.type, CollisionType::Perpendicular);
  EXPECT_NEAR(r.direction_a.x(), 1.0, 1e-9);
}

TEST(CollisionType, Strings) {
  EXPECT_STREQ(toString(CollisionType::SanDiego), "san-diego");
  EXPECT_STREQ(toString(CollisionType::HeadOn), "head-on");
  EXPECT_STREQ(toString(CollisionType::None), "none");
  EXPECT_TRUE(timeAdjustable(CollisionType::Obtuse));
  EXPECT_FALSE(timeAdjustable(CollisionType::HeadOn));
}

TEST(CollisionType, BadInput) {
  const auto a = line(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0));
  const auto b = line(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0), 50);
  EXPECT_THROW(classifyCollision(a, b, 10), Error);
  EXPECT_THROW(classifyCollision(a, a, 101), Error);
}

}  // namespace
}  // namespace multiarm::collision
