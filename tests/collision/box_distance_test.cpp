// The collision module's exact box-box intersection and distance against plain FCL
// (fcl::collide, fcl::distance on fcl::Box) over random poses, general and axis-aligned.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "collision/box_distance.hpp"

namespace multiarm::collision::detail {
namespace {

struct Box {
  Eigen::Vector3d c;
  Eigen::Matrix3d r;
  Eigen::Vector3d h;
  BoxRef ref() const { return BoxRef{c, r, h}; }
  Eigen::Isometry3d pose() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = c;
    return t;
  }
};

enum class Orientation { Random, AxisAligned, NearAligned };

Eigen::Matrix3d rotation(std::mt19937& rng, Orientation o) {
  std::normal_distribution<double> n(0.0, 1.0);
  if (o == Orientation::Random) {
    return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  }
  // A random multiple of 90 degrees about each axis (parallel faces and edges), slightly
  // perturbed for NearAligned.
  std::uniform_int_distribution<int> quarter(0, 3);
  Eigen::Matrix3d r = (Eigen::AngleAxisd(M_PI / 2 * quarter(rng), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(M_PI / 2 * quarter(rng), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(M_PI / 2 * quarter(rng), Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  if (o == Orientation::NearAligned) {
    r = r * Eigen::AngleAxisd(0.02 * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  }
  return r;
}

Box randomBox(std::mt19937& rng, Orientation o, double spread) {
  std::uniform_real_distribution<double> size(0.05, 0.8), pos(-spread, spread);
  return Box{Eigen::Vector3d(pos(rng), pos(rng), pos(rng)), rotation(rng, o),
             Eigen::Vector3d(size(rng), size(rng), size(rng))};
}

bool inside(const Box& b, const Eigen::Vector3d& p, double tol) {
  return ((b.r.transpose() * (p - b.c)).cwiseAbs() - b.h).maxCoeff() <= tol;
}

struct Fcl {
  bool collide;
  double distance;
};

Fcl plainFcl(const Box& a, const Box& b) {
  const fcl::Boxd ga(2 * a.h), gb(2 * b.h);
  fcl::CollisionRequestd creq;
  fcl::CollisionResultd cres;
  const bool hit = fcl::collide(&ga, a.pose(), &gb, b.pose(), creq, cres) > 0;
  fcl::DistanceRequestd dreq(true);
  dreq.gjk_solver_type = fcl::GST_LIBCCD;  // GST_INDEP is off by up to ~0.1 m on some poses
  fcl::DistanceResultd dres;
  const double d = fcl::distance(&ga, a.pose(), &gb, b.pose(), dreq, dres);
  return Fcl{hit, std::max(d, 0.0)};
}

/// Reference distance by enumeration: the nearest points of two separated boxes are a vertex of
/// one and its nearest point on the other, or a point on an edge of each (16 + 144 candidates).
double enumerated(const Box& a, const Box& b) {
  auto corners = [](const Box& x) {
    std::vector<Eigen::Vector3d> out;
    for (int s = 0; s < 8; ++s) {
      out.push_back(x.c + x.r * Eigen::Vector3d((s & 1) ? x.h.x() : -x.h.x(), (s & 2) ? x.h.y() : -x.h.y(),
                                                (s & 4) ? x.h.z() : -x.h.z()));
    }
    return out;
  };
  auto nearest = [](const Box& x, const Eigen::Vector3d& p) {
    return x.c + x.r * (x.r.transpose() * (p - x.c)).cwiseMax(-x.h).cwiseMin(x.h);
  };
  double best = std::numeric_limits<double>::infinity();
  const auto ca = corners(a), cb = corners(b);
  for (const auto& v : ca) best = std::min(best, (v - nearest(b, v)).norm());
  for (const auto& v : cb) best = std::min(best, (v - nearest(a, v)).norm());
  for (int i = 0; i < 8; ++i) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (i & bit) continue;  // edge (i, i | bit) of a
      for (int j = 0; j < 8; ++j) {
        for (int bit2 = 1; bit2 < 8; bit2 <<= 1) {
          if (j & bit2) continue;
          Eigen::Vector3d cp, cq;
          best = std::min(best, segmentSegment(ca[i], ca[i | bit], cb[j], cb[j | bit2], cp, cq));
        }
      }
    }
  }
  return best;
}

/// FCL's GJK is exact to 1e-9 on general poses only: with parallel faces or edges (aligned
/// boxes) it stops early, up to ~1e-3 m above the distance. There the reference is the
/// enumeration, and FCL must never find a pair closer than ours.
void compareWithFcl(Orientation oa, Orientation ob, unsigned seed) {
  const bool fcl_exact = oa == Orientation::Random || ob == Orientation::Random;
  std::mt19937 rng(seed);
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Box a = randomBox(rng, oa, 0.8);
    const Box b = randomBox(rng, ob, 0.8);
    const Fcl f = plainFcl(a, b);
    ASSERT_EQ(boxesIntersect(a.ref(), b.ref()), f.collide) << "pose " << k;
    Eigen::Vector3d pa, pb;
    const double d = boxDistance(a.ref(), b.ref(), pa, pb);
    hits += f.collide;
    if (f.collide) {
      EXPECT_EQ(d, 0.0) << "pose " << k;
      EXPECT_TRUE(inside(b, pb, 1e-12)) << "pose " << k;
      continue;
    }
    if (fcl_exact) {
      EXPECT_NEAR(d, f.distance, 1e-9) << "pose " << k;
    } else {
      EXPECT_LE(d, f.distance + 1e-9) << "pose " << k;
    }
    EXPECT_NEAR(d, enumerated(a, b), 1e-12) << "pose " << k;
    EXPECT_NEAR((pa - pb).norm(), d, 1e-12) << "pose " << k;
    EXPECT_TRUE(inside(a, pa, 1e-12)) << "pose " << k;
    EXPECT_TRUE(inside(b, pb, 1e-12)) << "pose " << k;
    EXPECT_LE(faceAxisBound(a.ref(), b.ref()), d + 1e-12) << "pose " << k;
  }
  // Both outcomes are well represented.
  EXPECT_GT(hits, 300);
  EXPECT_LT(hits, 2700);
}

TEST(BoxDistance, RandomOrientationsMatchFcl) { compareWithFcl(Orientation::Random, Orientation::Random, 1); }

TEST(BoxDistance, OrientedAgainstAxisAlignedMatchesFcl) {
  compareWithFcl(Orientation::Random, Orientation::AxisAligned, 2);
}

TEST(BoxDistance, ParallelFacesAndEdgesMatchFcl) {
  compareWithFcl(Orientation::AxisAligned, Orientation::AxisAligned, 3);
  compareWithFcl(Orientation::NearAligned, Orientation::AxisAligned, 4);
  compareWithFcl(Orientation::NearAligned, Orientation::NearAligned, 5);
}

TEST(BoxDistance, ByHand) {
  // Unit cubes (half 0.5), the second 3 m along x and rotated 45 degrees about z: its edge
  // points at the first one's face, at 3 - 0.5 - sqrt(0.5).
  const Box a{Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(0.5)};
  const Box b{Eigen::Vector3d(3, 0, 0), Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
              Eigen::Vector3d::Constant(0.5)};
  Eigen::Vector3d pa, pb;
  EXPECT_NEAR(boxDistance(a.ref(), b.ref(), pa, pb), 2.5 - std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(pa.x(), 0.5, 1e-15);
  EXPECT_NEAR(pb.x(), 3 - std::sqrt(0.5), 1e-15);
  // Corner to corner along the diagonal: cubes (2, 2, 2) apart, no rotation.
  const Box c{Eigen::Vector3d(2, 2, 2), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(0.5)};
  EXPECT_NEAR(boxDistance(a.ref(), c.ref(), pa, pb), std::sqrt(3.0), 1e-15);  // vertex (0.5)^3 to (1.5)^3
  // Touching faces count as contact.
  const Box d{Eigen::Vector3d(0.75, 0, 0), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(0.25)};
  EXPECT_TRUE(boxesIntersect(a.ref(), d.ref()));
  EXPECT_EQ(boxDistance(a.ref(), d.ref(), pa, pb), 0.0);
}

TEST(BoxDistance, SegmentSegment) {
  Eigen::Vector3d cp, cq;
  // Crossing skew segments 1 apart in z.
  EXPECT_NEAR(segmentSegment(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 1),
                             Eigen::Vector3d(0, 1, 1), cp, cq),
              1.0, 1e-15);
  EXPECT_TRUE(cp.isApprox(Eigen::Vector3d(0, 0, 0)));
  // Parallel, overlapping: 2 apart.
  EXPECT_NEAR(segmentSegment(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(1, 2, 0),
                             Eigen::Vector3d(3, 2, 0), cp, cq),
              2.0, 1e-15);
  // Endpoint to endpoint.
  EXPECT_NEAR(segmentSegment(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 1, 0),
                             Eigen::Vector3d(3, 1, 0), cp, cq),
              std::sqrt(2.0), 1e-15);
  // A point against a segment.
  EXPECT_NEAR(segmentSegment(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0),
                             Eigen::Vector3d(1, 0, 0), cp, cq),
              1.0, 1e-15);
}

}  // namespace
}  // namespace multiarm::collision::detail
