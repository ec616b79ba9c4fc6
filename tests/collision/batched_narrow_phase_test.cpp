// The batched SIMD narrow phase (src/collision/box_batch.hpp) against the scalar exact box code
// (box_distance.hpp) on random box pairs, and the whole CollisionWorld against a per-pair scalar
// reference on random states of the shipped scenes; the CollisionModel / CollisionWorld split
// (one model shared by many worlds, masks answering for subsets of robots, the model counter).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "collision/box_batch.hpp"
#include "collision/box_distance.hpp"
#include "collision/model_data.hpp"
#include "multiarm/collision/collision_model.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "support/test_support.hpp"

namespace multiarm::collision {
namespace {

using scene::Scene;
using test::sourcePath;

Eigen::Matrix3d randomRotation(std::mt19937& rng, int kind) {
  std::normal_distribution<double> n(0.0, 1.0);
  if (kind == 0) return Eigen::Matrix3d::Identity();  // an aligned box as the kernels take it
  if (kind == 1) {  // a multiple of 90 degrees about z (the gantries' wrist yaw at rest)
    return Eigen::AngleAxisd(M_PI / 2 * std::uniform_int_distribution<int>(0, 3)(rng), Eigen::Vector3d::UnitZ())
        .toRotationMatrix();
  }
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

/// Random box pairs through both SIMD passes: rows of three fixed boxes against runs of 1 to 13
/// boxes (so partial vectors occur), some lanes masked out, the boxes random, turned about z by
/// quarter turns, or of rotation I (aligned: two of them are decided by their AABBs); against
/// boxesIntersect (contact decisions identical) and boxDistance (bounds below the distance, exact
/// for two aligned boxes; the safety-margin scan consistent with it).
TEST(BoxBatch, MatchesTheScalarBoxCodeOnRandomRows) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> size(0.02, 0.8), pos(-1.0, 1.0), unit(0.0, 1.0);
  constexpr int kFixed = 3;
  constexpr double kMargin = 0.1;
  int touching = 0, separated = 0, refined = 0, near_margin = 0, pruned = 0, both_checked = 0;
  for (int round = 0; round < 600; ++round) {
    const int count = 1 + round % 13;
    const int n = kFixed + count;
    detail::BodyColumns cols;
    cols.resize(n);
    std::vector<detail::BoxRef> boxes;
    for (int k = 0; k < n; ++k) {
      const int kind = (k + round) % 3;
      detail::BoxRef b{Eigen::Vector3d(pos(rng), pos(rng), pos(rng)), randomRotation(rng, kind),
                       Eigen::Vector3d(size(rng), size(rng), size(rng))};
      boxes.push_back(b);
      cols.cx[k] = b.c.x();
      cols.cy[k] = b.c.y();
      cols.cz[k] = b.c.z();
      for (int e = 0; e < 9; ++e) cols.r[e][k] = b.r(e / 3, e % 3);
      cols.hx[k] = b.h.x();
      cols.hy[k] = b.h.y();
      cols.hz[k] = b.h.z();
      const Eigen::Vector3d ah = b.r.cwiseAbs() * b.h;
      cols.ax[k] = ah.x();
      cols.ay[k] = ah.y();
      cols.az[k] = ah.z();
      cols.radius[k] = b.h.norm();
      cols.box[k] = 1.0;
      cols.aligned[k] = kind == 0 ? 1.0 : 0.0;
    }
    detail::RowSet set;
    for (int f = 0; f < kFixed; ++f) {
      detail::Row row;
      row.fixed = f;
      row.start = kFixed;
      row.count = count;
      row.lanes = set.lanes;
      const int padded = (count + detail::kRowLanes - 1) / detail::kRowLanes * detail::kRowLanes;
      for (int k = 0; k < padded; ++k) set.valid.push_back(k < count && unit(rng) < 0.85 ? 1.0 : 0.0);
      set.lanes += padded;
      set.rows.push_back(row);
    }
    const std::vector<int> active = round % 2 ? std::vector<int>{0, 1, 2} : std::vector<int>{2, 0};
    detail::LaneResults contact, safety, bound;
    for (auto* r : {&contact, &safety}) r->value.assign(set.lanes, -1.0);
    bound.resize(set.lanes);
    const int scanned = detail::scanRows(cols, set, active.data(), static_cast<int>(active.size()), 0.0,
                                         detail::ScanMode::Contact, contact);
    const int scanned_safety = detail::scanRows(cols, set, active.data(), static_cast<int>(active.size()), kMargin,
                                                detail::ScanMode::Margin, safety);
    detail::LaneResults both;
    both.value.assign(set.lanes, -1.0);
    const int scanned_both = detail::scanRows(cols, set, active.data(), static_cast<int>(active.size()), kMargin,
                                              detail::ScanMode::ContactAndMargin, both);
    // Distance pass: no cap on even rounds, a cap at 0.2 m on odd ones.
    const double cap = round % 2 ? 0.2 : std::numeric_limits<double>::infinity();
    detail::candidateRows(cols, set, active.data(), static_cast<int>(active.size()), cap, bound);
    double least = std::numeric_limits<double>::infinity();
    int contact_rows = 0;  // the contact scan stops after the first row with a contact
    for (int a = 0; a < static_cast<int>(active.size()); ++a) {
      const detail::Row& row = set.rows[active[a]];
      for (int k = 0; k < row.count; ++k) {
        SCOPED_TRACE("round " + std::to_string(round) + " row " + std::to_string(active[a]) + " lane " +
                     std::to_string(k));
        const double s = contact.value[row.lanes + k], v = safety.value[row.lanes + k], t = both.value[row.lanes + k];
        if (set.valid[row.lanes + k] == 0.0) {
          if (a < scanned) {
            EXPECT_EQ(s, 0.0);
          }
          if (a < scanned_safety) {
            EXPECT_EQ(v, 0.0);
          }
          continue;
        }
        const detail::BoxRef& fa = boxes[row.fixed];
        const detail::BoxRef& fb = boxes[row.start + k];
        Eigen::Vector3d pa, pb;
        const double exact = detail::boxDistance(fa, fb, pa, pb);
        const bool intersect = detail::boxesIntersect(fa, fb);
        least = std::min(least, exact);
        if (a < scanned_both) {  // contact and margin at once
          EXPECT_EQ(t == 1.0, intersect);
          if (t == 3.0) {
            EXPECT_TRUE(cols.aligned[row.fixed] > 0 && cols.aligned[row.start + k] > 0);
            EXPECT_LT(exact, kMargin);
          }
          if (t == 0.0) {
            EXPECT_GE(exact, kMargin - 1e-12);
          }
          EXPECT_NE(t, 4.0);  // boxes only
          both_checked += 1;
        }
        if (a < scanned) {
          EXPECT_EQ(s == 1.0, intersect);
          EXPECT_NE(s, 2.0);  // boxes only: no scalar test needed
        }
        if (a >= scanned_safety) {
          // not reached: the safety scan stopped at an earlier row's violation
        } else if (v == 1.0) {
          EXPECT_LT(exact, kMargin);
        } else if (v == 0.0) {
          EXPECT_GE(exact, kMargin - 1e-12);
        } else {
          EXPECT_EQ(v, 2.0);
          EXPECT_FALSE(intersect);
        }
        touching += intersect;
        separated += !intersect;
        near_margin += v == 2.0;
      }
      if (a < scanned) {
        bool row_contact = false;
        for (int k = 0; k < row.count; ++k) row_contact = row_contact || contact.value[row.lanes + k] == 1.0;
        contact_rows += row_contact;
        if (a + 1 < scanned) {
          EXPECT_FALSE(row_contact) << "round " << round;  // the scan went on past a contact
        }
      }
    }
    EXPECT_TRUE(scanned == static_cast<int>(active.size()) || contact_rows == 1) << "round " << round;
    // Distance pass: every candidate's bound is below its distance (equal for two aligned boxes),
    // the minimum is among the candidates (or, capped, the floor is a lower bound >= cap), and
    // upper is an upper bound on it.
    EXPECT_GE(bound.upper, least - 1e-12);
    double least_candidate = std::numeric_limits<double>::infinity();
    for (int c = 0; c < bound.candidates; ++c) {
      const std::int64_t id = bound.candidate_id[c];
      const detail::Row& row = set.rows[active[id / detail::kLaneIdStride]];
      const int k = static_cast<int>(id % detail::kLaneIdStride);
      ASSERT_LT(k, row.count);
      ASSERT_GT(set.valid[row.lanes + k], 0.0);
      const detail::BoxRef& fa = boxes[row.fixed];
      const detail::BoxRef& fb = boxes[row.start + k];
      Eigen::Vector3d pa, pb;
      const double exact = detail::boxDistance(fa, fb, pa, pb);
      EXPECT_LE(bound.candidate_bound[c], exact + 1e-12);
      EXPECT_LT(bound.candidate_bound[c], cap);
      if (cols.aligned[row.fixed] > 0 && cols.aligned[row.start + k] > 0) {
        EXPECT_NEAR(bound.candidate_bound[c], exact, 1e-12);
      }
      refined += bound.candidate_bound[c] > 0.0 && bound.candidate_bound[c] >= detail::faceAxisBound(fa, fb) - 1e-12 &&
                 !(cols.aligned[row.fixed] > 0 && cols.aligned[row.start + k] > 0);
      least_candidate = std::min(least_candidate, exact);
    }
    // What distance() reports: the least candidate measured exactly, unless the floor is lower.
    if (std::isinf(least)) {
      EXPECT_EQ(bound.candidates, 0);  // every lane masked out
    } else if (least_candidate <= bound.floor) {
      EXPECT_NEAR(least_candidate, least, 1e-12) << "round " << round;
    } else {
      EXPECT_GE(bound.floor, cap) << "round " << round;
      EXPECT_LE(bound.floor, least + 1e-12) << "round " << round;
    }
    pruned += bound.candidates < [&] {
      int valid = 0;
      for (const int r : active) {
        for (int k = 0; k < set.rows[r].count; ++k) valid += set.valid[set.rows[r].lanes + k] > 0.0;
      }
      return valid;
    }();
  }
  EXPECT_GT(touching, 500);  // the sample covers both outcomes and the edge axes' own gaps
  EXPECT_GT(separated, 500);
  EXPECT_GT(refined, 50);
  EXPECT_GT(pruned, 100);  // the upper bound leaves pairs out
  EXPECT_GT(both_checked, 1000);
  EXPECT_GT(near_margin, 50);
}

/// Reference: every candidate pair of the model, one at a time with the scalar exact code on the
/// poses the world reports (no broad phase, no batching).
struct Reference {
  bool contact = false;
  double robot_robot = std::numeric_limits<double>::infinity();
  double self = std::numeric_limits<double>::infinity();
  double obstacle = std::numeric_limits<double>::infinity();
};

Reference reference(const CollisionModel& model, const CollisionWorld& w) {
  const detail::ModelData& m = model.data();
  const Scene& s = model.scene();
  auto pose = [&](int k) -> Eigen::Isometry3d {
    const detail::Body& b = m.bodies[k];
    if (!b.ref.isRobot()) return s.obstacles()[b.ref.obstacle].pose;
    const int shape = k - m.link_first_body[b.ref.robot][b.ref.link];
    return w.shapePose(b.ref.robot, b.ref.link, shape);
  };
  Reference out;
  auto visit = [&](const std::vector<detail::Pair>& pairs, double& slot) {
    for (const detail::Pair& p : pairs) {
      const Eigen::Isometry3d ta = pose(p.i), tb = pose(p.j);
      const detail::BoxRef a{ta.translation(), ta.linear(), m.bodies[p.i].half};
      const detail::BoxRef b{tb.translation(), tb.linear(), m.bodies[p.j].half};
      Eigen::Vector3d pa, pb;
      slot = std::min(slot, detail::boxDistance(a, b, pa, pb));
      out.contact = out.contact || detail::boxesIntersect(a, b);
    }
  };
  visit(m.robot_pairs, out.robot_robot);
  visit(m.self_pairs, out.self);
  visit(m.obstacle_pairs, out.obstacle);
  return out;
}

bool same(double a, double b) { return (std::isinf(a) && std::isinf(b)) || std::abs(a - b) <= 1e-9; }

TEST(BatchedNarrowPhase, WorldMatchesThePerPairExactCodeOnRandomStates) {
  // Box-only scenes (every shape of the shipped robots and scenes is a box).
  for (const char* file : {"environments/sand_pool.yaml", "environments/three_gantries.yaml",
                           "environments/portal_cell.yaml", "environments/thesis_robots.yaml"}) {
    SCOPED_TRACE(file);
    const Scene s = Scene::fromFile(sourcePath(file));
    const auto model = CollisionModel::build(s);
    CollisionWorld w(model);
    std::mt19937 rng(43);
    const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
    CollisionRequest contact_only;
    contact_only.enforce_safety_distance = false;
    int contacts = 0;
    for (int k = 0; k < 1500; ++k) {
      Eigen::VectorXd q(s.totalDof());
      for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      const DistanceResult d = w.distance(q);
      const Reference ref = reference(*model, w);
      ASSERT_EQ(w.collide(q, contact_only).in_collision, ref.contact) << "state " << k;
      EXPECT_TRUE(same(d.robot_robot.distance, ref.robot_robot)) << "state " << k;
      EXPECT_TRUE(same(d.self.distance, ref.self)) << "state " << k;
      EXPECT_TRUE(same(d.obstacle.distance, ref.obstacle)) << "state " << k;
      // The safety query: a violation exactly when some robot pair is nearer than the margin.
      const CollisionResult v = w.collide(q);
      if (!ref.contact) {
        EXPECT_EQ(v.safety_violation, ref.robot_robot < s.safetyDistance()) << "state " << k;
      }
      contacts += ref.contact;
    }
    EXPECT_GT(contacts, 50);
    EXPECT_LT(contacts, 1450);
  }
}

TEST(CollisionModel, OneModelSharedByWorldsAndCopiesIsCountedOnce) {
  const Scene s = Scene::fromFile(sourcePath("environments/sand_pool.yaml"));
  const long before = collisionModelsBuilt();
  const auto model = CollisionModel::build(s);
  EXPECT_EQ(collisionModelsBuilt() - before, 1);
  CollisionWorld a(model), b(model);
  const CollisionWorld c = a;
  EXPECT_EQ(collisionModelsBuilt() - before, 1);
  EXPECT_EQ(a.model().get(), model.get());
  EXPECT_EQ(c.model().get(), model.get());
  const CollisionWorld own(s);  // the convenience constructor builds its own model
  EXPECT_EQ(collisionModelsBuilt() - before, 2);
  EXPECT_NE(own.model().get(), model.get());
  // Worlds of one model are independent workspaces with the same answers.
  std::mt19937 rng(3);
  const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(s.totalDof()), r(s.totalDof());
    for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    for (int i = 0; i < r.size(); ++i) r[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    a.setConfiguration(r);  // posing a must not move b
    EXPECT_EQ(b.distance(q).minimum(), CollisionWorld(s).distance(q).minimum()) << "state " << k;
    EXPECT_EQ(b.collide(q).valid(), a.collide(q).valid()) << "state " << k;
  }
  EXPECT_THROW(CollisionWorld(std::shared_ptr<const CollisionModel>()), Error);
}

/// One model of the whole scene, queried with a robot mask, answers as a model of the scene
/// restricted to those robots (Scene::withRobots): what lets planning build one model per plan.
TEST(CollisionModel, WholeSceneModelAnswersForSubsetsThroughMasks) {
  const Scene s = Scene::fromFile(sourcePath("environments/three_gantries.yaml"));
  CollisionWorld whole(CollisionModel::build(s));
  std::mt19937 rng(47);
  const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
  const std::vector<std::vector<int>> subsets = {{0}, {1}, {2}, {0, 1}, {0, 2}, {1, 2}};
  int compared = 0, invalid = 0;
  for (const auto& subset : subsets) {
    const Scene part = s.withRobots(subset);
    CollisionWorld sub(part);
    std::uint64_t mask = 0;
    for (int r : subset) mask |= std::uint64_t{1} << r;
    for (int k = 0; k < 150; ++k) {
      Eigen::VectorXd q(s.totalDof());
      for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      std::vector<Eigen::VectorXd> per_robot;
      for (int r : subset) per_robot.push_back(s.slice(q, r));
      const Eigen::VectorXd qs = part.compose(per_robot);
      CollisionRequest cr;
      cr.robots = mask;
      DistanceRequest dr;
      dr.robots = mask;
      const CollisionResult c = whole.collide(q, cr), c_sub = sub.collide(qs);
      EXPECT_EQ(c.in_collision, c_sub.in_collision);
      EXPECT_EQ(c.safety_violation, c_sub.safety_violation);
      const DistanceResult d = whole.distance(q, dr), d_sub = sub.distance(qs);
      EXPECT_TRUE(same(d.robot_robot.distance, d_sub.robot_robot.distance));
      EXPECT_TRUE(same(d.self.distance, d_sub.self.distance));
      EXPECT_TRUE(same(d.obstacle.distance, d_sub.obstacle.distance));
      invalid += !c.valid();
      ++compared;
    }
  }
  EXPECT_EQ(compared, 900);
  EXPECT_GT(invalid, 50);
}

}  // namespace
}  // namespace multiarm::collision
