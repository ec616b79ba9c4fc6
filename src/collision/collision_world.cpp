#include "multiarm/collision/collision_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/box_box.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"

namespace multiarm::collision {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxRobots = 64;  // bits of CollisionRequest::robots / DistanceRequest::robots

/// True when robot r takes part in a query with this robot mask.
inline bool inMask(std::uint64_t mask, int r) { return ((mask >> r) & 1u) != 0; }

/// One FCL shape: a collision element of a robot link, or an obstacle.
struct Body {
  BodyRef ref;
  int chain_link = -1;                                       // robot bodies: index into link_poses
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // shape in link frame (robot) / in world (obstacle)
  bool origin_identity = true;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  scene::ShapeKind kind = scene::ShapeKind::Box;
  double radius = 0.0;                  // bounding sphere about the shape centre [m]
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // half extents in the shape frame [m]
  // A box whose world orientation never changes and is axis-aligned (a gantry's carriage and
  // mast, the pool's walls): its world AABB is the box itself, so AABB tests are exact for a
  // pair of such boxes and FCL is not needed.
  bool aligned_box = false;
};

struct Pair {
  int i, j;  // indices into Geometry::bodies
};

/// The pairs between one robot and another robot (or one obstacle), tested as a group
/// against the robot's AABB first.
struct Group {
  int robot = -1;
  int other_robot = -1;     // robot-robot groups
  int other_body = -1;      // robot-obstacle groups: the obstacle's body index
  std::vector<Pair> pairs;
};

bool isAxisAligned(const Eigen::Matrix3d& r) {
  constexpr double kTol = 1e-12;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double a = std::abs(r(i, j));
      if (a > kTol && std::abs(a - 1.0) > kTol) return false;
    }
  }
  return true;
}

std::shared_ptr<fcl::CollisionGeometryd> makeGeometry(const scene::Shape& s) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (s.kind) {
    case scene::ShapeKind::Box:
      g = std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
      break;
    case scene::ShapeKind::Cylinder:
      g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
      break;
    case scene::ShapeKind::Sphere:
      g = std::make_shared<fcl::Sphered>(s.radius);
      break;
  }
  g->computeLocalAABB();
  return g;
}

/// Farthest distance from the link origin of a shape placed at `origin` in the link frame.
double originRadius(const scene::CollisionShape& cs) {
  if (cs.shape.kind == scene::ShapeKind::Box) {
    const Eigen::Vector3d h = 0.5 * cs.shape.size;
    double r = 0.0;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(), (c & 4) ? h.z() : -h.z());
      r = std::max(r, (cs.origin * corner).norm());
    }
    return r;
  }
  return cs.origin.translation().norm() + cs.shape.boundingRadius();
}

}  // namespace

struct CollisionWorld::Geometry {
  std::vector<Body> bodies;
  std::vector<Pair> robot_pairs, self_pairs, obstacle_pairs;  // flat lists (distance queries)
  std::vector<Group> robot_groups, obstacle_groups, self_groups;  // the same pairs grouped by robot (and other)
  std::vector<std::vector<double>> link_origin_radius;  // [robot][link]
  std::vector<int> first_body;                          // per robot: first index into bodies
  std::vector<int> body_count;                          // per robot
  size_t max_pairs = 0;
  size_t max_groups = 0;
};

struct CollisionWorld::Workspace {
  std::vector<kinematics::ForwardKinematicsResult> fk;     // per robot
  std::vector<std::vector<Eigen::Isometry3d>> link_world;  // [robot][link]
  std::vector<Eigen::Isometry3d> tip_world;                // per robot
  std::vector<Eigen::Isometry3d> pose;                     // per body, world
  std::vector<Eigen::Vector3d> aabb_half;                  // per body, world-axis half extents
  std::vector<Eigen::Vector3d> robot_min, robot_max;       // per robot, AABB of all its bodies
  std::vector<double> bound;                               // distance branch and bound: pair lower bounds
  std::vector<char> refined;                               // pair bound already tightened by separating axes
  std::vector<std::pair<double, int>> group_order;         // groups by lower bound
  std::vector<fcl::ContactPointd> contacts;                // contact buffer (capacity kept)
  fcl::detail::GJKSolver_indep<double> solver;
};

CollisionWorld::CollisionWorld(const scene::Scene& scene) : scene_(&scene) {
  auto g = std::make_shared<Geometry>();
  const auto& robots = scene.robots();
  if (scene.robotCount() > kMaxRobots) {
    throw Error(scene.source() + ": robots: a collision world takes at most " + std::to_string(kMaxRobots) +
                " robots (one bit each in the query's robot mask), the scene has " +
                std::to_string(scene.robotCount()));
  }
  g->link_origin_radius.resize(robots.size());
  for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
    g->first_body.push_back(static_cast<int>(g->bodies.size()));
    const scene::Robot& robot = robots[r];
    for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
      const scene::RobotLink& link = robot.links[l];
      double lr = 0.0;
      for (const auto& cs : link.shapes) {
        Body b;
        b.ref = BodyRef{r, l, -1};
        b.chain_link = link.chain_link;
        b.origin = cs.origin;
        b.origin_identity = cs.origin.isApprox(Eigen::Isometry3d::Identity(), 0.0);
        b.geometry = makeGeometry(cs.shape);
        b.kind = cs.shape.kind;
        b.radius = cs.shape.boundingRadius();
        b.half = cs.shape.halfExtents();
        g->bodies.push_back(b);
        lr = std::max(lr, originRadius(cs));
      }
      g->link_origin_radius[r].push_back(lr);
    }
    g->body_count.push_back(static_cast<int>(g->bodies.size()) - g->first_body.back());
  }
  const int robot_bodies = static_cast<int>(g->bodies.size());
  for (int o = 0; o < static_cast<int>(scene.obstacles().size()); ++o) {
    const scene::Obstacle& obs = scene.obstacles()[o];
    Body b;
    b.ref = BodyRef{-1, -1, o};
    b.origin = obs.pose;
    b.geometry = makeGeometry(obs.shape);
    b.kind = obs.shape.kind;
    b.radius = obs.shape.boundingRadius();
    b.half = obs.shape.halfExtents();
    g->bodies.push_back(b);
  }
  const int n = static_cast<int>(g->bodies.size());
  for (int i = 0; i < robot_bodies; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const BodyRef& a = g->bodies[i].ref;
      const BodyRef& b = g->bodies[j].ref;
      if (a.robot == b.robot && a.link == b.link) continue;  // shapes of one link
      if (scene.isAllowed(a, b)) continue;
      if (!b.isRobot()) {
        g->obstacle_pairs.push_back(Pair{i, j});
      } else if (a.robot == b.robot) {
        g->self_pairs.push_back(Pair{i, j});
      } else {
        g->robot_pairs.push_back(Pair{i, j});
      }
    }
  }
  for (int ra = 0; ra < static_cast<int>(robots.size()); ++ra) {
    for (int rb = ra + 1; rb < static_cast<int>(robots.size()); ++rb) {
      Group gr;
      gr.robot = ra;
      gr.other_robot = rb;
      for (const Pair& p : g->robot_pairs) {
        if (g->bodies[p.i].ref.robot == ra && g->bodies[p.j].ref.robot == rb) gr.pairs.push_back(p);
      }
      if (!gr.pairs.empty()) g->robot_groups.push_back(std::move(gr));
    }
  }
  for (int j = robot_bodies; j < n; ++j) {
    for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
      Group gr;
      gr.robot = r;
      gr.other_body = j;
      for (const Pair& p : g->obstacle_pairs) {
        if (p.j == j && g->bodies[p.i].ref.robot == r) gr.pairs.push_back(p);
      }
      if (!gr.pairs.empty()) g->obstacle_groups.push_back(std::move(gr));
    }
  }
  for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
    Group gr;
    gr.robot = r;
    for (const Pair& p : g->self_pairs) {
      if (g->bodies[p.i].ref.robot == r) gr.pairs.push_back(p);
    }
    if (!gr.pairs.empty()) g->self_groups.push_back(std::move(gr));
  }
  g->max_pairs = std::max({g->robot_pairs.size(), g->self_pairs.size(), g->obstacle_pairs.size()});
  g->max_groups = std::max({g->robot_groups.size(), g->self_groups.size(), g->obstacle_groups.size()});

  work_ = std::make_unique<Workspace>();
  Workspace& w = *work_;
  for (const auto& robot : robots) {
    w.fk.push_back(kinematics::makeForwardKinematicsResult(robot.chain));
    w.link_world.emplace_back(robot.links.size(), Eigen::Isometry3d::Identity());
    w.tip_world.push_back(robot.base);
  }
  w.pose.assign(n, Eigen::Isometry3d::Identity());
  w.aabb_half.assign(n, Eigen::Vector3d::Zero());
  for (int i = robot_bodies; i < n; ++i) {
    const Body& b = g->bodies[i];
    w.pose[i] = b.origin;
    w.aabb_half[i] = b.origin.linear().cwiseAbs() * b.half;
  }
  w.robot_min.assign(robots.size(), Eigen::Vector3d::Zero());
  w.robot_max.assign(robots.size(), Eigen::Vector3d::Zero());
  w.bound.reserve(g->max_pairs);
  w.refined.reserve(g->max_pairs);
  w.group_order.reserve(g->max_groups);
  w.contacts.reserve(8);
  geometry_ = g;
  // Pose at the middle of the limits so linkPose/tipPose are defined before any query.
  pose((scene.compositeLower() + scene.compositeUpper()) * 0.5, ~std::uint64_t{0});
  // Boxes whose orientation cannot change (only prismatic joints above them) and is
  // axis-aligned in the world.
  for (int i = 0; i < n; ++i) {
    Body& b = g->bodies[i];
    if (b.geometry->getNodeType() != fcl::GEOM_BOX) continue;
    bool fixed_rotation = true;
    if (b.ref.isRobot()) {
      const scene::Robot& robot = robots[b.ref.robot];
      const int dof = robot.chain.links()[b.chain_link].dof;
      for (int k = 0; k <= dof; ++k) fixed_rotation = fixed_rotation && robot.chain.dofJoints()[k].prismatic;
    }
    b.aligned_box = fixed_rotation && isAxisAligned(w.pose[i].linear());
  }
}

CollisionWorld::CollisionWorld(const CollisionWorld& other)
    : scene_(other.scene_), geometry_(other.geometry_), work_(std::make_unique<Workspace>(*other.work_)) {
  reserve();
}

CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) {
    scene_ = other.scene_;
    geometry_ = other.geometry_;
    work_ = std::make_unique<Workspace>(*other.work_);
    reserve();
  }
  return *this;
}

void CollisionWorld::reserve() {
  work_->bound.reserve(geometry_->max_pairs);
  work_->refined.reserve(geometry_->max_pairs);
  work_->group_order.reserve(geometry_->max_groups);
  work_->contacts.reserve(8);
}

CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::checkSize(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != scene_->totalDof()) {
    throw Error(scene_->source() + ": a composite joint vector of this scene has " +
                std::to_string(scene_->totalDof()) + " entries, got " + std::to_string(q.size()));
  }
}

void CollisionWorld::setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) {
  checkSize(q);
  pose(q, ~std::uint64_t{0});
}

void CollisionWorld::pose(const Eigen::Ref<const Eigen::VectorXd>& q, std::uint64_t mask) {
  Workspace& w = *work_;
  const Geometry& g = *geometry_;
  const auto& robots = scene_->robots();
  for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
    if (!inMask(mask, r)) continue;  // not posed: its joint values may be anything
    const scene::Robot& robot = robots[r];
    kinematics::forwardKinematics(robot.chain, q.segment(robot.offset, robot.dof()), w.fk[r]);
    // Link and tip world poses are composed on demand (linkPose, tipPose); the hot path
    // only needs the shapes' poses.
    const int first = g.first_body[r];
    for (int k = first; k < first + g.body_count[r]; ++k) {
      const Body& b = g.bodies[k];
      const Eigen::Isometry3d& link = w.fk[r].link_poses[b.chain_link];
      Eigen::Isometry3d& out = w.pose[k];
      // out = base * link * origin, written out so that it inlines (Eigen's Isometry product does not).
      if (b.origin_identity) {
        out.linear().noalias() = robot.base.linear() * link.linear();
        out.translation().noalias() = robot.base.linear() * link.translation();
      } else {
        const Eigen::Matrix3d lr = link.linear() * b.origin.linear();
        const Eigen::Vector3d lt = link.linear() * b.origin.translation() + link.translation();
        out.linear().noalias() = robot.base.linear() * lr;
        out.translation().noalias() = robot.base.linear() * lt;
      }
      out.translation() += robot.base.translation();
      w.aabb_half[k].noalias() = w.pose[k].linear().cwiseAbs() * b.half;
      const Eigen::Vector3d lo = w.pose[k].translation() - w.aabb_half[k];
      const Eigen::Vector3d hi = w.pose[k].translation() + w.aabb_half[k];
      if (k == first) {
        w.robot_min[r] = lo;
        w.robot_max[r] = hi;
      } else {
        w.robot_min[r] = w.robot_min[r].cwiseMin(lo);
        w.robot_max[r] = w.robot_max[r].cwiseMax(hi);
      }
    }
  }
}

namespace {

/// Lower bound on the distance between two bodies from their bounding spheres and world AABBs.
inline double lowerBound(const Eigen::Vector3d& ci, const Eigen::Vector3d& cj, double ri, double rj,
                         const Eigen::Vector3d& hi, const Eigen::Vector3d& hj) {
  const Eigen::Vector3d d = ci - cj;
  const double sphere = d.norm() - ri - rj;
  const Eigen::Vector3d gap = (d.cwiseAbs() - hi - hj).cwiseMax(0.0);
  return std::max(sphere, gap.norm());
}

/// True when the bounds prove the bodies are farther apart than margin.
inline bool separated(const Eigen::Vector3d& ci, const Eigen::Vector3d& cj, double ri, double rj,
                      const Eigen::Vector3d& hi, const Eigen::Vector3d& hj, double margin) {
  const Eigen::Vector3d d = ci - cj;
  const double rr = ri + rj + margin;
  if (d.squaredNorm() > rr * rr) return true;
  return ((d.cwiseAbs() - hi - hj).array() > margin).any();
}

/// True when the robot's AABB is farther than margin from the box [lo, hi] along some axis.
inline bool separatedAabb(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a, const Eigen::Vector3d& lo_b,
                          const Eigen::Vector3d& hi_b, double margin) {
  return ((lo_a.array() - hi_b.array()) > margin).any() || ((lo_b.array() - hi_a.array()) > margin).any();
}

/// Exact distance and nearest points of two axis-aligned boxes (centre, half extents).
inline double alignedBoxDistance(const Eigen::Vector3d& ci, const Eigen::Vector3d& hi, const Eigen::Vector3d& cj,
                                 const Eigen::Vector3d& hj, Eigen::Vector3d& pi, Eigen::Vector3d& pj) {
  for (int k = 0; k < 3; ++k) {
    const double lo_i = ci[k] - hi[k], hi_i = ci[k] + hi[k];
    const double lo_j = cj[k] - hj[k], hi_j = cj[k] + hj[k];
    if (hi_i < lo_j) {
      pi[k] = hi_i;
      pj[k] = lo_j;
    } else if (hi_j < lo_i) {
      pi[k] = lo_i;
      pj[k] = hi_j;
    } else {  // the intervals overlap: any common coordinate, take the overlap's middle
      pi[k] = pj[k] = 0.5 * (std::max(lo_i, lo_j) + std::min(hi_i, hi_j));
    }
  }
  return (pi - pj).norm();
}

}  // namespace

namespace {

/// Calls f with the body's FCL shape as its concrete type.
template <typename F>
bool visitShape(const Body& body, F&& f) {
  switch (body.kind) {
    case scene::ShapeKind::Box:
      return f(static_cast<const fcl::Boxd&>(*body.geometry));
    case scene::ShapeKind::Cylinder:
      return f(static_cast<const fcl::Cylinderd&>(*body.geometry));
    case scene::ShapeKind::Sphere:
      return f(static_cast<const fcl::Sphered&>(*body.geometry));
  }
  return false;
}

/// FCL's narrow-phase intersection test of two shapes; box-box goes to FCL's exact boxBox2
/// directly with our contact buffer (FCL's boxBoxIntersect wrapper allocates a vector per call).
/// `contacts` is cleared and receives up to 4 contact points (world frame).
bool narrowIntersect(const fcl::detail::GJKSolver_indep<double>& solver, const Body& a, const Eigen::Isometry3d& ta,
                     const Body& b, const Eigen::Isometry3d& tb, std::vector<fcl::ContactPointd>& contacts) {
  contacts.clear();
  if (a.kind == scene::ShapeKind::Box && b.kind == scene::ShapeKind::Box) {
    Eigen::Vector3d normal;
    double depth = 0.0;
    int code = 0;
    fcl::detail::boxBox2(static_cast<const fcl::Boxd&>(*a.geometry).side, ta,
                         static_cast<const fcl::Boxd&>(*b.geometry).side, tb, normal, &depth, &code, 4, contacts);
    return code != 0;
  }
  return visitShape(a, [&](const auto& sa) {
    return visitShape(b, [&](const auto& sb) { return solver.shapeIntersect(sa, ta, sb, tb, &contacts); });
  });
}

/// FCL's narrow-phase distance (GJK); false when the shapes intersect. Points in the world frame.
bool narrowDistance(const fcl::detail::GJKSolver_indep<double>& solver, const Body& a, const Eigen::Isometry3d& ta,
                    const Body& b, const Eigen::Isometry3d& tb, double& d, Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  return visitShape(a, [&](const auto& sa) {
    return visitShape(b, [&](const auto& sb) { return solver.shapeDistance(sa, ta, sb, tb, &d, &pa, &pb); });
  });
}

/// Exact distance of a box `a` (any orientation: centre c, rotation r, half extents h, world
/// AABB half extents ah) to an axis-aligned box `b` (centre cb, half extents hb) when a's AABB
/// lies within b's extent on two axes and is separated from b on the third: the slab between
/// them then is as wide as the AABB gap, and a's extreme vertex projects into b's face.
/// Returns false when that does not hold (the caller falls back to FCL).
inline bool faceDistance(const Eigen::Vector3d& c, const Eigen::Matrix3d& r, const Eigen::Vector3d& h,
                         const Eigen::Vector3d& ah, const Eigen::Vector3d& cb, const Eigen::Vector3d& hb, double& d,
                         Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    const double lo = c[k] - ah[k], hi = c[k] + ah[k];
    const double blo = cb[k] - hb[k], bhi = cb[k] + hb[k];
    if (lo >= blo && hi <= bhi) continue;                   // inside b's extent on this axis
    if (axis >= 0 || (hi > blo && lo < bhi)) return false;  // a second such axis, or a partial overlap
    axis = k;
  }
  if (axis < 0) return false;  // a's AABB inside b: let FCL decide
  const double dir = cb[axis] > c[axis] ? 1.0 : -1.0;  // from a towards b
  // a's extreme vertex in direction dir * e_axis: the signs of that direction in a's frame.
  Eigen::Vector3d s;
  for (int i = 0; i < 3; ++i) s[i] = r(axis, i) * dir >= 0.0 ? 1.0 : -1.0;
  pa = c + r * h.cwiseProduct(s);
  pb = pa;
  pb[axis] = dir > 0 ? cb[axis] - hb[axis] : cb[axis] + hb[axis];
  d = std::abs(pb[axis] - pa[axis]);
  return true;
}

/// Separating-axis lower bound on the distance of two boxes (centre, rotation, half extents):
/// the largest gap between their projections on the six face normals. A projection onto a unit
/// axis never increases distances, so this is a lower bound; it is exact when the boxes are
/// separated along a face normal with the nearer face spanning the other box. Used to prune
/// pairs before calling GJK (the nine edge-edge axes rarely help and cost more).
inline double separatingAxisBound(const Eigen::Vector3d& ca, const Eigen::Matrix3d& ra, const Eigen::Vector3d& ha,
                                  const Eigen::Vector3d& cb, const Eigen::Matrix3d& rb, const Eigen::Vector3d& hb) {
  const Eigen::Vector3d t = cb - ca;
  const Eigen::Matrix3d c = (ra.transpose() * rb).cwiseAbs();  // |a_i . b_j|
  const Eigen::Vector3d ta = ra.transpose() * t;                // t in a's frame
  const Eigen::Vector3d tb = rb.transpose() * t;                // t in b's frame
  const Eigen::Vector3d gap_a = ta.cwiseAbs() - ha - c * hb;              // along a's axes
  const Eigen::Vector3d gap_b = tb.cwiseAbs() - hb - c.transpose() * ha;  // along b's axes
  return std::max({0.0, gap_a.maxCoeff(), gap_b.maxCoeff()});
}

/// Distance between two AABBs [lo, hi] (0 when they overlap).
inline double aabbGap(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a, const Eigen::Vector3d& lo_b,
                      const Eigen::Vector3d& hi_b) {
  return (lo_a - hi_b).cwiseMax(lo_b - hi_a).cwiseMax(0.0).norm();
}

}  // namespace

CollisionResult CollisionWorld::collide(const Eigen::Ref<const Eigen::VectorXd>& q, const CollisionRequest& request) {
  checkSize(q);
  const std::uint64_t mask = request.robots;
  pose(q, mask);
  Workspace& w = *work_;
  const Geometry& g = *geometry_;
  CollisionResult result;
  auto contact = [&](const Pair& p) {
    const Body& a = g.bodies[p.i];
    const Body& b = g.bodies[p.j];
    if (separated(w.pose[p.i].translation(), w.pose[p.j].translation(), a.radius, b.radius, w.aabb_half[p.i],
                  w.aabb_half[p.j], 0.0)) {
      return false;
    }
    if (a.aligned_box && b.aligned_box) return true;  // overlapping AABBs of aligned boxes: exact contact
    ++result.narrow_phase_checks;
    return narrowIntersect(w.solver, a, w.pose[p.i], b, w.pose[p.j], w.contacts);
  };
  auto scan = [&](const std::vector<Pair>& pairs) {
    for (const Pair& p : pairs) {
      if (contact(p)) {
        result.in_collision = true;
        result.first_a = g.bodies[p.i].ref;
        result.first_b = g.bodies[p.j].ref;
        return true;
      }
    }
    return false;
  };
  auto scanRobots = [&]() {
    for (const Group& gr : g.robot_groups) {
      if (!inMask(mask, gr.robot) || !inMask(mask, gr.other_robot)) continue;
      if (separatedAabb(w.robot_min[gr.robot], w.robot_max[gr.robot], w.robot_min[gr.other_robot],
                        w.robot_max[gr.other_robot], 0.0)) {
        continue;
      }
      if (scan(gr.pairs)) return true;
    }
    return false;
  };
  auto scanObstacles = [&]() {
    for (const Group& gr : g.obstacle_groups) {
      if (!inMask(mask, gr.robot)) continue;
      const Eigen::Vector3d& c = w.pose[gr.other_body].translation();
      const Eigen::Vector3d& h = w.aabb_half[gr.other_body];
      if (separatedAabb(w.robot_min[gr.robot], w.robot_max[gr.robot], c - h, c + h, 0.0)) continue;
      if (scan(gr.pairs)) return true;
    }
    return false;
  };
  auto scanSelf = [&]() {
    for (const Group& gr : g.self_groups) {
      if (inMask(mask, gr.robot) && scan(gr.pairs)) return true;
    }
    return false;
  };
  if ((request.robot_robot && scanRobots()) || (request.obstacles && scanObstacles()) ||
      (request.self_collision && scanSelf())) {
    if (request.enforce_safety_distance && result.first_a.isRobot() && result.first_b.isRobot() &&
        result.first_a.robot != result.first_b.robot) {
      result.safety_violation = true;  // contact between robots violates any safety distance
    }
    return result;
  }
  const double margin = scene_->safetyDistance();
  if (request.enforce_safety_distance && request.robot_robot && margin > 0.0) {
    for (const Group& gr : g.robot_groups) {
      if (!inMask(mask, gr.robot) || !inMask(mask, gr.other_robot)) continue;
      if (separatedAabb(w.robot_min[gr.robot], w.robot_max[gr.robot], w.robot_min[gr.other_robot],
                        w.robot_max[gr.other_robot], margin)) {
        continue;
      }
      for (const Pair& p : gr.pairs) {
        const Body& a = g.bodies[p.i];
        const Body& b = g.bodies[p.j];
        if (separated(w.pose[p.i].translation(), w.pose[p.j].translation(), a.radius, b.radius, w.aabb_half[p.i],
                      w.aabb_half[p.j], margin)) {
          continue;
        }
        double d = 0.0;
        if (a.aligned_box && b.aligned_box) {
          d = ((w.pose[p.i].translation() - w.pose[p.j].translation()).cwiseAbs() - w.aabb_half[p.i] - w.aabb_half[p.j])
                  .cwiseMax(0.0)
                  .norm();
        } else {
          ++result.narrow_phase_checks;
          Eigen::Vector3d pa, pb;
          if (!narrowDistance(w.solver, a, w.pose[p.i], b, w.pose[p.j], d, pa, pb)) d = 0.0;
        }
        if (d < margin) {
          result.safety_violation = true;
          result.first_a = a.ref;
          result.first_b = b.ref;
          return result;
        }
      }
    }
  }
  return result;
}

DistanceResult CollisionWorld::distance(const Eigen::Ref<const Eigen::VectorXd>& q, const DistanceRequest& request) {
  checkSize(q);
  const std::uint64_t mask = request.robots;
  pose(q, mask);
  Workspace& w = *work_;
  const Geometry& g = *geometry_;
  DistanceResult result;
  // Branch and bound: groups in increasing lower bound (robot-level AABB gap), inside a group
  // pairs in increasing lower bound (spheres, AABBs); a pair is measured only while its bound
  // is below both the best distance so far and the cap.
  auto minimum = [&](const std::vector<Group>& groups, PairDistance& out) {
    if (groups.empty()) return;
    w.group_order.clear();
    for (int k = 0; k < static_cast<int>(groups.size()); ++k) {
      const Group& gr = groups[k];
      if (!inMask(mask, gr.robot) || (gr.other_robot >= 0 && !inMask(mask, gr.other_robot))) continue;
      double bound = 0.0;
      if (gr.other_robot >= 0) {
        bound = aabbGap(w.robot_min[gr.robot], w.robot_max[gr.robot], w.robot_min[gr.other_robot],
                        w.robot_max[gr.other_robot]);
      } else if (gr.other_body >= 0) {
        const Eigen::Vector3d& c = w.pose[gr.other_body].translation();
        const Eigen::Vector3d& h = w.aabb_half[gr.other_body];
        bound = aabbGap(w.robot_min[gr.robot], w.robot_max[gr.robot], c - h, c + h);
      }
      w.group_order.emplace_back(bound, k);
    }
    std::sort(w.group_order.begin(), w.group_order.end());
    double best = kInf;
    double smallest_unmeasured = kInf;  // least lower bound left unmeasured because of the cap
    const Pair* unmeasured = nullptr;
    for (const auto& [group_bound, gk] : w.group_order) {
      if (group_bound >= best) break;
      const std::vector<Pair>& pairs = groups[gk].pairs;
      w.bound.clear();
      w.refined.assign(pairs.size(), 0);
      for (const Pair& p : pairs) {
        w.bound.push_back(std::max(group_bound, lowerBound(w.pose[p.i].translation(), w.pose[p.j].translation(),
                                                           g.bodies[p.i].radius, g.bodies[p.j].radius,
                                                           w.aabb_half[p.i], w.aabb_half[p.j])));
      }
      while (true) {
        int k = -1;
        double bound = kInf;
        for (int i = 0; i < static_cast<int>(w.bound.size()); ++i) {
          if (w.bound[i] < bound) {
            bound = w.bound[i];
            k = i;
          }
        }
        if (k < 0 || bound >= best) break;
        const Pair& p = pairs[k];
        if (!w.refined[k] && bound < request.cap && g.bodies[p.i].kind == scene::ShapeKind::Box &&
            g.bodies[p.j].kind == scene::ShapeKind::Box && !(g.bodies[p.i].aligned_box && g.bodies[p.j].aligned_box)) {
          // Tighten the bound before paying for GJK; re-select if another pair is now lower.
          w.refined[k] = 1;
          const double sat = separatingAxisBound(w.pose[p.i].translation(), w.pose[p.i].linear(), g.bodies[p.i].half,
                                                 w.pose[p.j].translation(), w.pose[p.j].linear(), g.bodies[p.j].half);
          if (sat > bound) {
            w.bound[k] = sat;
            continue;
          }
        }
        w.bound[k] = kInf;
        if (bound >= request.cap) {
          if (bound < smallest_unmeasured) {
            smallest_unmeasured = bound;
            unmeasured = &p;
          }
          break;  // every other pair of this group has a larger bound
        }
        const Body& a = g.bodies[p.i];
        const Body& b = g.bodies[p.j];
        double d = 0.0;
        Eigen::Vector3d pa, pb;
        bool done = false;
        if (a.aligned_box && b.aligned_box) {
          d = alignedBoxDistance(w.pose[p.i].translation(), w.aabb_half[p.i], w.pose[p.j].translation(),
                                 w.aabb_half[p.j], pa, pb);
          done = true;
        } else if (b.aligned_box && a.kind == scene::ShapeKind::Box) {
          done = faceDistance(w.pose[p.i].translation(), w.pose[p.i].linear(), a.half, w.aabb_half[p.i],
                              w.pose[p.j].translation(), w.aabb_half[p.j], d, pa, pb);
        } else if (a.aligned_box && b.kind == scene::ShapeKind::Box) {
          done = faceDistance(w.pose[p.j].translation(), w.pose[p.j].linear(), b.half, w.aabb_half[p.j],
                              w.pose[p.i].translation(), w.aabb_half[p.i], d, pb, pa);
        }
        if (!done) {
          ++result.narrow_phase_checks;
          // The exact intersection test first: GJK's distance is unreliable for shapes in
          // shallow contact (it may report a small positive distance).
          if (narrowIntersect(w.solver, a, w.pose[p.i], b, w.pose[p.j], w.contacts)) {
            d = 0.0;  // in contact: a contact point as both nearest points
            pa = pb = w.contacts.empty() ? Eigen::Vector3d(0.5 * (w.pose[p.i].translation() + w.pose[p.j].translation()))
                                         : w.contacts.front().pos;
          } else if (!narrowDistance(w.solver, a, w.pose[p.i], b, w.pose[p.j], d, pa, pb)) {
            // GJK claims contact where the exact test found none: the shapes are barely apart;
            // report the (conservative) lower bound.
            d = std::max(bound, 0.0);
            pa = w.pose[p.i].translation();
            pb = w.pose[p.j].translation();
          }
        }
        if (d < best) {
          best = d;
          out.distance = d;
          out.exact = true;
          out.a = a.ref;
          out.b = b.ref;
          out.point_a = pa;
          out.point_b = pb;
        }
        if (best <= 0.0) return;
      }
    }
    if (unmeasured && smallest_unmeasured < best) {
      // Nothing measured below the cap beats this bound: report it as a lower bound >= cap.
      out.distance = smallest_unmeasured;
      out.exact = false;
      out.a = g.bodies[unmeasured->i].ref;
      out.b = g.bodies[unmeasured->j].ref;
      out.point_a = w.pose[unmeasured->i].translation();
      out.point_b = w.pose[unmeasured->j].translation();
    }
  };
  if (request.robot_robot) minimum(g.robot_groups, result.robot_robot);
  if (request.self) minimum(g.self_groups, result.self);
  if (request.obstacles) minimum(g.obstacle_groups, result.obstacle);
  return result;
}

double DistanceResult::minimum() const {
  return std::min({robot_robot.distance, self.distance, obstacle.distance});
}

const Eigen::Isometry3d& CollisionWorld::linkPose(int robot, int link) const {
  if (robot < 0 || robot >= scene_->robotCount() || link < 0 ||
      link >= static_cast<int>(work_->link_world[robot].size())) {
    throw Error(scene_->source() + ": no collision link " + std::to_string(link) + " of robot " +
                std::to_string(robot));
  }
  const scene::Robot& r = scene_->robots()[robot];
  work_->link_world[robot][link] = r.base * work_->fk[robot].link_poses[r.links[link].chain_link];
  return work_->link_world[robot][link];
}

const Eigen::Isometry3d& CollisionWorld::tipPose(int robot) const {
  if (robot < 0 || robot >= scene_->robotCount()) {
    throw Error(scene_->source() + ": no robot " + std::to_string(robot));
  }
  work_->tip_world[robot] = scene_->robots()[robot].base * work_->fk[robot].tip_pose;
  return work_->tip_world[robot];
}

double CollisionWorld::linkOriginRadius(int robot, int link) const {
  if (robot < 0 || robot >= scene_->robotCount() || link < 0 ||
      link >= static_cast<int>(geometry_->link_origin_radius[robot].size())) {
    throw Error(scene_->source() + ": no collision link " + std::to_string(link) + " of robot " +
                std::to_string(robot));
  }
  return geometry_->link_origin_radius[robot][link];
}

std::string CollisionWorld::bodyName(const BodyRef& body) const { return scene_->bodyName(body); }

int CollisionWorld::robotRobotPairCount() const { return static_cast<int>(geometry_->robot_pairs.size()); }
int CollisionWorld::selfPairCount() const { return static_cast<int>(geometry_->self_pairs.size()); }
int CollisionWorld::obstaclePairCount() const { return static_cast<int>(geometry_->obstacle_pairs.size()); }

}  // namespace multiarm::collision
