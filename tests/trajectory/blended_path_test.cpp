#include "multiarm/trajectory/blended_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multiarm/core/error.hpp"
#include "path_test_util.hpp"

namespace tr = multiarm::trajectory;
using multiarm::test::distanceToPolyline;
using multiarm::test::randomWaypoints;

namespace {

tr::BlendedPath makePath(const Eigen::MatrixXd& w, double tol, Eigen::VectorXd scale = {}) {
  tr::BlendedPathRequest r;
  r.waypoints = w;
  r.tolerance = tol;
  r.blend_scale = std::move(scale);
  return tr::BlendedPath(r);
}

TEST(BlendedPath, DerivativesMatchFiniteDifferencesOnRandomPaths) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd w = randomWaypoints(rng, 2 + trial % 5, 2 + trial % 6);
    const tr::BlendedPath path = makePath(w, 0.1);
    const double h = 1e-5;
    for (int i = 1; i < 400; ++i) {
      const double s = path.length() * i / 400.0;
      // Skip samples whose stencil straddles a piece boundary (q''' jumps there).
      bool near = false;
      for (double b : path.pieceBoundaries()) near = near || std::abs(b - s) < 3 * h;
      if (near) continue;
      const tr::PathPoint p = path.evaluate(s), a = path.evaluate(s - h), b = path.evaluate(s + h);
      EXPECT_LT((p.dq - (b.q - a.q) / (2 * h)).norm(), 1e-6) << trial << " s=" << s;
      EXPECT_LT((p.ddq - (b.dq - a.dq) / (2 * h)).norm(), 1e-4) << trial << " s=" << s;
      EXPECT_LT((p.dddq - (b.ddq - a.ddq) / (2 * h)).norm(), 1e-2 * (1 + p.dddq.norm())) << trial << " s=" << s;
    }
  }
}

TEST(BlendedPath, IsC2AcrossPieceBoundariesAndPassesThroughStartAndGoal) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd w = randomWaypoints(rng, 3 + trial % 4, 3 + trial % 5);
    const tr::BlendedPath path = makePath(w, 0.2);
    EXPECT_EQ(path.evaluate(0.0).q, Eigen::VectorXd(w.col(0)));
    EXPECT_EQ(path.evaluate(path.length()).q, Eigen::VectorXd(w.col(w.cols() - 1)));
    const std::vector<double>& B = path.pieceBoundaries();
    for (size_t k = 1; k + 1 < B.size(); ++k) {
      const tr::PathPoint a = path.evaluate(B[k] - 1e-10), b = path.evaluate(B[k] + 1e-10);
      EXPECT_LT((a.q - b.q).norm(), 1e-9);
      EXPECT_LT((a.dq - b.dq).norm(), 1e-8);
      EXPECT_LT((a.ddq - b.ddq).norm(), 1e-6 * (1 + a.ddq.norm()));
    }
  }
}

TEST(BlendedPath, BlendsStayInsideTheToleranceTubeAndReachIt) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::MatrixXd w = randomWaypoints(rng, 2 + trial % 6, 3 + trial % 5);
    const double tol = 0.02 + 0.01 * (trial % 7);
    const tr::BlendedPath path = makePath(w, tol);
    double worst = 0.0;
    for (int i = 0; i <= 20000; ++i)
      worst = std::max(worst, distanceToPolyline(path.evaluate(path.length() * i / 20000.0).q, w));
    EXPECT_LE(worst, tol + 1e-9) << trial;
    for (int k = 1; k + 1 < w.cols(); ++k) {
      EXPECT_LE(path.blendDeviation(k), tol + 1e-12);
      // The deviation claimed is reached at the blend's middle (the polyline's arc length s_k).
      EXPECT_NEAR(distanceToPolyline(path.evaluate(path.waypointS(k)).q, w), path.blendDeviation(k), 1e-9);
      EXPECT_GT(path.blendHalfLength(k), 0.0);
    }
  }
}

TEST(BlendedPath, ShrinkingOneBlendScalesOnlyThatCorner) {
  Eigen::MatrixXd w(2, 4);
  w << 0, 1, 1, 2, 0, 0, 1, 1;
  const tr::BlendedPath full = makePath(w, 0.05);
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(4);
  scale[1] = 0.25;
  const tr::BlendedPath shrunk = makePath(w, 0.05, scale);
  EXPECT_NEAR(shrunk.blendHalfLength(1), 0.25 * full.blendHalfLength(1), 1e-15);
  EXPECT_NEAR(shrunk.blendDeviation(1), 0.25 * full.blendDeviation(1), 1e-15);
  EXPECT_EQ(shrunk.blendHalfLength(2), full.blendHalfLength(2));
  EXPECT_TRUE(shrunk.breakPoints().empty());
  scale[1] = 0.0;
  const tr::BlendedPath stop = makePath(w, 0.05, scale);
  ASSERT_EQ(stop.breakPoints().size(), 1u);
  EXPECT_DOUBLE_EQ(stop.breakPoints()[0], 1.0);
  EXPECT_LT((stop.evaluate(1.0).q - Eigen::Vector2d(1, 0)).norm(), 1e-15);
  // 90° corner: ℓ = tol / (3/16), capped at half the shortest adjacent segment (0.5).
  EXPECT_NEAR(full.blendHalfLength(1), 0.05 * 16 / 3, 1e-12);
  EXPECT_NEAR(makePath(w, 1.0).blendHalfLength(1), 0.5, 1e-12);
}

// A segment is shared by its two corners in proportion to their wishes (tolerance / ((3/16)
// sin θ)) only when both do not fit; the first and last segments belong to one corner, whose
// blend may take all of it (a short set-down after a long transfer); blends never overlap.
TEST(BlendedPath, SegmentsAreSharedFairlyAndEndSegmentsWhole) {
  Eigen::MatrixXd w(2, 4);
  w << 0, 4, 4, 4.2, 0, 0, 3, 3.2;  // 90° then 45°, with a short last segment (0.283)
  const tr::BlendedPath path = makePath(w, 0.5);
  const double wish1 = 0.5 / (3.0 / 16.0);
  // Corner 2 can use no more than its last segment, so corner 1 gets its whole wish of segment 1 (3).
  EXPECT_NEAR(path.blendHalfLength(1), wish1, 1e-12);
  EXPECT_NEAR(path.blendHalfLength(2), std::sqrt(0.08), 1e-12);  // the whole last segment
  // The last blend reaches the goal, which the path still ends at exactly.
  EXPECT_NEAR(path.waypointS(2) + path.blendHalfLength(2), path.length(), 1e-12);
  EXPECT_EQ(path.evaluate(path.length()).q, Eigen::VectorXd(w.col(3)));
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::MatrixXd r = randomWaypoints(rng, 2 + trial % 4, 3 + trial % 6);
    const tr::BlendedPath p = makePath(r, 0.05 + 0.1 * (trial % 5));
    for (int k = 1; k + 1 < p.waypointCount(); ++k) {
      EXPECT_LE(p.waypointS(k) + p.blendHalfLength(k), p.waypointS(k + 1) - p.blendHalfLength(k + 1) + 1e-12);
      EXPECT_GE(p.waypointS(k) - p.blendHalfLength(k), p.waypointS(k - 1) + p.blendHalfLength(k - 1) - 1e-12);
    }
    EXPECT_EQ(p.evaluate(0.0).q, Eigen::VectorXd(r.col(0)));
    EXPECT_EQ(p.evaluate(p.length()).q, Eigen::VectorXd(r.col(r.cols() - 1)));
  }
}

TEST(BlendedPath, ASharpCornerKeepsHalfItsSegmentBesideAnAlmostStraightOne) {
  // 90° at (1, 0), then 0.01 rad at (1, 1): the gentle corner wishes for a blend 100× the segment.
  Eigen::MatrixXd w(2, 4);
  w << 0, 1, 1, 1 + std::sin(0.01), 0, 0, 1, 1 + std::cos(0.01);
  const tr::BlendedPath path = makePath(w, 0.1);
  EXPECT_NEAR(path.blendHalfLength(1), 0.5, 1e-12);  // min(its wish 0.53, half the shared segment)
  EXPECT_NEAR(path.blendHalfLength(2), 0.5, 1e-12);  // what the sharp corner leaves of it
  // A huge tolerance: every wish is infinite, every share stays finite and the path whole.
  const tr::BlendedPath huge = makePath(w, 1e308);
  EXPECT_NEAR(huge.blendHalfLength(1), 0.5, 1e-12);
  for (int i = 0; i <= 200; ++i) {
    const tr::PathPoint p = huge.evaluate(huge.length() * i / 200);
    EXPECT_TRUE(p.q.allFinite() && p.dq.allFinite() && p.ddq.allFinite()) << i;
  }
}

TEST(BlendedPath, SingleSegmentCollinearAndDuplicateWaypoints) {
  Eigen::MatrixXd one(3, 2);
  one << 0, 1, 0, 2, 0, 2;
  const tr::BlendedPath line = makePath(one, 0.1);
  EXPECT_DOUBLE_EQ(line.length(), 3.0);
  EXPECT_TRUE(line.breakPoints().empty());
  EXPECT_LT((line.evaluate(1.5).q - Eigen::Vector3d(0.5, 1, 1)).norm(), 1e-15);

  Eigen::MatrixXd col(2, 5);
  col << 0, 1, 1, 2, 3, 0, 1, 1, 2, 3;  // collinear, with a duplicate
  const tr::BlendedPath c = makePath(col, 0.0);
  EXPECT_TRUE(c.breakPoints().empty());  // tolerance 0, yet no corner to stop at
  EXPECT_NEAR(c.length(), 3 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(c.waypointCount(), 5);
  EXPECT_DOUBLE_EQ(c.waypointS(1), c.waypointS(2));
  EXPECT_EQ(c.blendHalfLength(2), 0.0);
  for (int i = 0; i <= 100; ++i) {
    const tr::PathPoint p = c.evaluate(c.length() * i / 100);
    EXPECT_NEAR(p.q[0], p.q[1], 1e-12);
    EXPECT_NEAR(p.dq.norm(), 1.0, 1e-12);
  }
}

TEST(BlendedPath, ZeroToleranceStopsAtEveryCorner) {
  Eigen::MatrixXd w(2, 4);
  w << 0, 1, 1, 0, 0, 0, 1, 1;
  const tr::BlendedPath p = makePath(w, 0.0);
  ASSERT_EQ(p.breakPoints().size(), 2u);
  EXPECT_DOUBLE_EQ(p.breakPoints()[1], 2.0);
  // A reversal is a break point whatever the tolerance.
  Eigen::MatrixXd back(1, 3);
  back << 0, 1, 0.5;
  EXPECT_EQ(makePath(back, 0.5).breakPoints().size(), 1u);
}

TEST(BlendedPath, BadInputThrowsNamingTheField) {
  const auto message = [](const tr::BlendedPathRequest& r) {
    try {
      tr::BlendedPath p(r);
    } catch (const multiarm::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  tr::BlendedPathRequest r;
  r.waypoints = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_NE(message(r).find("2 waypoints"), std::string::npos) << message(r);
  r.waypoints = Eigen::MatrixXd::Zero(2, 3);
  r.waypoints(1, 2) = NAN;
  EXPECT_NE(message(r).find("waypoints[2][1] = nan"), std::string::npos) << message(r);
  r.waypoints(1, 2) = 0.0;
  EXPECT_NE(message(r).find("length 0"), std::string::npos) << message(r);
  r.waypoints(0, 2) = 1.0;
  r.tolerance = -0.1;
  EXPECT_NE(message(r).find("tolerance = -0.1"), std::string::npos) << message(r);
  r.tolerance = NAN;
  EXPECT_NE(message(r).find("tolerance = nan"), std::string::npos) << message(r);
  r.tolerance = 0.1;
  r.blend_scale = Eigen::VectorXd::Ones(2);
  EXPECT_NE(message(r).find("blend_scale has 2 entries, expected 0 or 3"), std::string::npos) << message(r);
  r.blend_scale = Eigen::Vector3d(1, 1.5, 1);
  EXPECT_NE(message(r).find("blend_scale[1] = 1.5"), std::string::npos) << message(r);
  r.blend_scale = Eigen::Vector3d(1, NAN, 1);
  EXPECT_NE(message(r).find("blend_scale[1] = nan"), std::string::npos) << message(r);
}

}  // namespace
