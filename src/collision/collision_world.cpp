#include "multiarm/collision/collision_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "box_distance.hpp"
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
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // shape in link frame (robot) / in world (obstacle)
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  scene::ShapeKind kind = scene::ShapeKind::Box;
  double radius = 0.0;                             // bounding sphere about the shape centre [m]
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // half extents in the shape frame [m]
  // A box whose world orientation never changes and is axis-aligned (a gantry's carriage and
  // mast, the pool's walls): its world AABB is the box itself, so AABB tests are exact for a
  // pair of such boxes and FCL is not needed.
  bool aligned_box = false;
  // Posing (robot bodies): the actuated joint whose child frame carries the shape (-1: the
  // robot's base; the pose then is constant) and the shape's frame in that joint's child frame.
  int attach_dof = -1;
  Eigen::Matrix3d attach_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d attach_t = Eigen::Vector3d::Zero();
  bool attach_rotates = false;
  // Only prismatic joints above: the world rotation (and so the AABB half extents) is constant
  // and the shape's centre is the joint frame's position plus fixed_offset (world frame).
  bool fixed_rotation = false;
  Eigen::Vector3d fixed_offset = Eigen::Vector3d::Zero();
};

/// One actuated joint of a robot, prepared for posing straight in the world frame:
/// frame_i = frame_{i-1} * parent_offset * motion(q_i), frame_{-1} = the robot's base pose
/// (kinematics::forwardKinematics's recursion, eq. 2.24, with the base folded in).
struct KinStep {
  bool prismatic = true;
  int axis_index = -1;       // 0/1/2: the local axis is ±x/±y/±z (axis_sign), -1: general
  int mix_a = 1, mix_b = 2;  // axis_index >= 0: the two columns a rotation about it mixes
  double axis_sign = 1.0;
  Eigen::Vector3d local_axis = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d offset_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset_t = Eigen::Vector3d::Zero();
  bool offset_rotates = false;
  bool offset_translates = false;  // offset_t != 0 (a spherical wrist's joints share one origin)
  // No revolute joint above: the rotation after the parent offset is the constant fixed_r, the
  // offset moves the frame by fixed_delta and a prismatic motion by fixed_axis * q (world).
  bool fixed_rotation = false;
  Eigen::Matrix3d fixed_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d fixed_delta = Eigen::Vector3d::Zero();
  Eigen::Vector3d fixed_axis = Eigen::Vector3d::Zero();
};

struct Pair {
  int i, j;  // indices into Geometry::bodies
};

/// The pairs between one robot and another robot (or one obstacle), tested as a group
/// against the robot's AABB first.
struct Group {
  int robot = -1;
  int other_robot = -1;  // robot-robot groups
  int other_body = -1;   // robot-obstacle groups: the obstacle's body index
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
  std::vector<Pair> robot_pairs, self_pairs, obstacle_pairs;      // flat lists (distance queries)
  std::vector<Group> robot_groups, obstacle_groups, self_groups;  // the same pairs grouped by robot (and other)
  std::vector<std::vector<double>> link_origin_radius;            // [robot][link]
  std::vector<std::vector<int>> link_first_body;                  // [robot][link]: index into bodies of its first shape
  std::vector<int> first_body;                                    // per robot: first index into bodies
  std::vector<int> body_count;                                    // per robot
  std::vector<std::vector<KinStep>> kin;                          // per robot: its actuated joints
  size_t max_pairs = 0;
  size_t max_groups = 0;
};

struct CollisionWorld::Workspace {
  std::vector<kinematics::ForwardKinematicsResult> fk;  // per robot, for linkPose/tipPose (lazy)
  std::vector<Eigen::VectorXd> last_q;                  // per robot: the joint values last posed
  std::vector<char> fk_valid;                           // per robot: fk matches last_q
  std::vector<Eigen::Matrix3d> frame_r;                 // per actuated joint of the robot being posed
  std::vector<Eigen::Vector3d> frame_t;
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

namespace {
thread_local long models_built = 0;
}  // namespace

long collisionModelsBuilt() { return models_built; }

CollisionWorld::CollisionWorld(const scene::Scene& scene) : scene_(&scene) {
  ++models_built;
  auto g = std::make_shared<Geometry>();
  const auto& robots = scene.robots();
  if (scene.robotCount() > kMaxRobots) {
    throw Error(scene.source() + ": robots: a collision world takes at most " + std::to_string(kMaxRobots) +
                " robots (one bit each in the query's robot mask), the scene has " +
                std::to_string(scene.robotCount()));
  }
  g->link_origin_radius.resize(robots.size());
  g->link_first_body.resize(robots.size());
  for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
    g->first_body.push_back(static_cast<int>(g->bodies.size()));
    const scene::Robot& robot = robots[r];
    for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
      const scene::RobotLink& link = robot.links[l];
      g->link_first_body[r].push_back(static_cast<int>(g->bodies.size()));
      double lr = 0.0;
      for (const auto& cs : link.shapes) {
        Body b;
        b.ref = BodyRef{r, l, -1};
        b.origin = cs.origin;
        b.geometry = makeGeometry(cs.shape);
        b.kind = cs.shape.kind;
        b.radius = cs.shape.boundingRadius();
        b.half = cs.shape.halfExtents();
        const kinematics::ChainLink& cl = robot.chain.links()[link.chain_link];
        const Eigen::Isometry3d attach = cl.dof_offset * cs.origin;
        b.attach_dof = cl.dof;
        b.attach_r = attach.linear();
        b.attach_t = attach.translation();
        b.attach_rotates = !b.attach_r.isApprox(Eigen::Matrix3d::Identity(), 0.0);
        g->bodies.push_back(b);
        lr = std::max(lr, originRadius(cs));
      }
      g->link_origin_radius[r].push_back(lr);
    }
    g->body_count.push_back(static_cast<int>(g->bodies.size()) - g->first_body.back());
    // The joints, with the constant part of the prismatic prefix precomputed in the world frame.
    std::vector<KinStep> steps;
    Eigen::Matrix3d rot = robot.base.linear();  // while only prismatic joints were passed: constant
    bool fixed = true;
    for (const kinematics::DofJoint& d : robot.chain.dofJoints()) {
      KinStep st;
      st.prismatic = d.prismatic;
      st.axis_index = d.axis_index;
      if (d.axis_index >= 0) {
        st.mix_a = (d.axis_index + 1) % 3;
        st.mix_b = (d.axis_index + 2) % 3;
      }
      st.axis_sign = d.axis_sign;
      st.local_axis = d.local_axis;
      st.offset_r = d.parent_offset.linear();
      st.offset_t = d.parent_offset.translation();
      st.offset_rotates = d.offset_rotates;
      st.offset_translates = !st.offset_t.isZero(0.0);
      st.fixed_rotation = fixed;
      if (fixed) {
        st.fixed_delta = rot * st.offset_t;
        st.fixed_r = st.offset_rotates ? Eigen::Matrix3d(rot * st.offset_r) : rot;
        st.fixed_axis = st.fixed_r * st.local_axis;
        rot = st.fixed_r;
        fixed = d.prismatic;
      }
      steps.push_back(st);
    }
    for (int k = g->first_body.back(); k < static_cast<int>(g->bodies.size()); ++k) {
      Body& b = g->bodies[k];
      if (b.attach_dof < 0) continue;
      bool prismatic_above = true;
      for (int i = 0; i <= b.attach_dof; ++i) prismatic_above = prismatic_above && steps[i].prismatic;
      if (prismatic_above) {
        b.fixed_rotation = true;
        b.fixed_offset = steps[b.attach_dof].fixed_r * b.attach_t;
      }
    }
    g->kin.push_back(std::move(steps));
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
  int max_dof = 0;
  for (const auto& robot : robots) {
    w.fk.push_back(kinematics::makeForwardKinematicsResult(robot.chain));
    w.last_q.push_back(Eigen::VectorXd::Zero(robot.dof()));
    w.fk_valid.push_back(0);
    w.link_world.emplace_back(robot.links.size(), Eigen::Isometry3d::Identity());
    w.tip_world.push_back(robot.base);
    max_dof = std::max(max_dof, robot.dof());
  }
  w.frame_r.assign(max_dof, Eigen::Matrix3d::Identity());
  w.frame_t.assign(max_dof, Eigen::Vector3d::Zero());
  w.pose.assign(n, Eigen::Isometry3d::Identity());
  w.aabb_half.assign(n, Eigen::Vector3d::Zero());
  // Robot shapes whose world rotation is constant: rotation and AABB half extents once here.
  for (int i = 0; i < robot_bodies; ++i) {
    const Body& b = g->bodies[i];
    const Eigen::Isometry3d& base = robots[b.ref.robot].base;
    if (b.attach_dof < 0) {  // on the base: the whole pose is constant
      w.pose[i].linear() = base.linear() * b.attach_r;
      w.pose[i].translation() = base * b.attach_t;
    } else if (b.fixed_rotation) {
      w.pose[i].linear() = g->kin[b.ref.robot][b.attach_dof].fixed_r * b.attach_r;
    } else {
      continue;
    }
    w.aabb_half[i] = w.pose[i].linear().cwiseAbs() * b.half;
  }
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
    const bool fixed_rotation = !b.ref.isRobot() || b.attach_dof < 0 || b.fixed_rotation;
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
    const int dof = robot.dof();
    const double* qr = q.data() + robot.offset;
    // linkPose/tipPose run the full forward kinematics on demand from these values.
    w.last_q[r] = q.segment(robot.offset, dof);
    w.fk_valid[r] = 0;
    // The joint frames in the world (kinematics::forwardKinematics's recursion from the base).
    const std::vector<KinStep>& steps = g.kin[r];
    Eigen::Matrix3d rot = robot.base.linear();
    Eigen::Vector3d pos = robot.base.translation();
    for (int i = 0; i < dof; ++i) {
      const KinStep& st = steps[i];
      if (st.fixed_rotation) {
        pos += st.fixed_delta;
        if (st.prismatic) {
          pos += st.fixed_axis * qr[i];
          w.frame_t[i] = pos;  // frame_r of a fixed step is never read (fixed_r is used instead)
          continue;
        }
        rot = st.fixed_r;
      } else {
        if (st.offset_translates) pos.noalias() += rot * st.offset_t;
        if (st.offset_rotates) rot = (rot * st.offset_r).eval();
        if (st.prismatic) pos.noalias() += rot * (st.local_axis * qr[i]);
      }
      if (!st.prismatic) {
        if (st.axis_index >= 0) {
          // Rodrigues about a coordinate axis: only the other two columns mix.
          const double angle = st.axis_sign * qr[i];
          const double sn = std::sin(angle), cs = std::cos(angle);
          const Eigen::Vector3d ca = rot.col(st.mix_a), cb = rot.col(st.mix_b);
          rot.col(st.mix_a) = cs * ca + sn * cb;
          rot.col(st.mix_b) = cs * cb - sn * ca;
        } else {
          rot = (rot * kinematics::rodrigues(st.local_axis, qr[i])).eval();
        }
      }
      w.frame_r[i] = rot;
      w.frame_t[i] = pos;
    }
    const int first = g.first_body[r];
    for (int k = first; k < first + g.body_count[r]; ++k) {
      const Body& b = g.bodies[k];
      Eigen::Isometry3d& out = w.pose[k];
      if (b.fixed_rotation) {
        out.translation() = w.frame_t[b.attach_dof] + b.fixed_offset;
      } else if (b.attach_dof >= 0) {
        const Eigen::Matrix3d& fr = w.frame_r[b.attach_dof];
        if (b.attach_rotates) {
          out.linear().noalias() = fr * b.attach_r;
        } else {
          out.linear() = fr;
        }
        out.translation() = w.frame_t[b.attach_dof];
        out.translation().noalias() += fr * b.attach_t;
        w.aabb_half[k].noalias() = out.linear().cwiseAbs() * b.half;
      }
      const Eigen::Vector3d lo = out.translation() - w.aabb_half[k];
      const Eigen::Vector3d hi = out.translation() + w.aabb_half[k];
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

void CollisionWorld::updateKinematics(int robot) const {
  Workspace& w = *work_;
  if (w.fk_valid[robot]) return;
  kinematics::forwardKinematics(scene_->robots()[robot].chain, w.last_q[robot], w.fk[robot]);
  w.fk_valid[robot] = 1;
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

/// FCL's narrow-phase intersection test of two shapes (pairs with a cylinder or a sphere).
/// `contacts` is cleared and receives FCL's contact points (world frame).
bool fclIntersect(const fcl::detail::GJKSolver_indep<double>& solver, const Body& a, const Eigen::Isometry3d& ta,
                  const Body& b, const Eigen::Isometry3d& tb, std::vector<fcl::ContactPointd>& contacts) {
  contacts.clear();
  return visitShape(a, [&](const auto& sa) {
    return visitShape(b, [&](const auto& sb) { return solver.shapeIntersect(sa, ta, sb, tb, &contacts); });
  });
}

/// FCL's narrow-phase distance (GJK); false when the shapes intersect. Points in the world frame.
bool fclDistance(const fcl::detail::GJKSolver_indep<double>& solver, const Body& a, const Eigen::Isometry3d& ta,
                 const Body& b, const Eigen::Isometry3d& tb, double& d, Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  return visitShape(a, [&](const auto& sa) {
    return visitShape(b, [&](const auto& sb) { return solver.shapeDistance(sa, ta, sb, tb, &d, &pa, &pb); });
  });
}

inline detail::BoxRef boxRef(const Body& b, const Eigen::Isometry3d& pose) {
  return detail::BoxRef{pose.translation(), pose.linear(), b.half};
}

/// Box a (any orientation: centre c, rotation r, half extents h, world AABB half extents ah)
/// against the axis-aligned box b (centre cb, half extents hb) when a's AABB lies within b's
/// extent on at least two axes. Then the AABB test on the third axis is exact (a box's AABB is
/// tight: its extreme vertices reach it, and a convex a spanning the slab there meets b): when
/// the AABBs overlap the boxes touch (d = 0, pa = pb = b's point nearest to a's centre), else
/// the gap is the distance, from a's extreme vertex, which projects into b's face.
/// Returns false when a's AABB leaves b's extent on two or more axes (undecided).
inline bool slabDistance(const Eigen::Vector3d& c, const Eigen::Matrix3d& r, const Eigen::Vector3d& h,
                         const Eigen::Vector3d& ah, const Eigen::Vector3d& cb, const Eigen::Vector3d& hb, double& d,
                         Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (c[k] - ah[k] >= cb[k] - hb[k] && c[k] + ah[k] <= cb[k] + hb[k]) continue;  // inside b's extent
    if (axis >= 0) return false;                                                   // a second such axis
    axis = k;
  }
  if (axis < 0 || (c[axis] + ah[axis] >= cb[axis] - hb[axis] && c[axis] - ah[axis] <= cb[axis] + hb[axis])) {
    d = 0.0;  // contact
    pb = c.cwiseMax(cb - hb).cwiseMin(cb + hb);
    pa = pb;
    return true;
  }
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

/// True when a's AABB (centre c, half extents ah) lies within the box [cb - hb, cb + hb] on at
/// least two axes (then, for a box a and an aligned box b, overlapping AABBs mean contact).
inline bool withinOnTwoAxes(const Eigen::Vector3d& c, const Eigen::Vector3d& ah, const Eigen::Vector3d& cb,
                            const Eigen::Vector3d& hb) {
  int inside = 0;
  for (int k = 0; k < 3; ++k) inside += (c[k] - ah[k] >= cb[k] - hb[k] && c[k] + ah[k] <= cb[k] + hb[k]);
  return inside >= 2;
}

/// Distance between two AABBs [lo, hi] (0 when they overlap).
inline double aabbGap(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a, const Eigen::Vector3d& lo_b,
                      const Eigen::Vector3d& hi_b) {
  return (lo_a - hi_b).cwiseMax(lo_b - hi_a).cwiseMax(0.0).norm();
}

}  // namespace

bool CollisionWorld::intersects(int i, int j) const {
  Workspace& w = *work_;
  const Body& a = geometry_->bodies[i];
  const Body& b = geometry_->bodies[j];
  if (a.kind == scene::ShapeKind::Box && b.kind == scene::ShapeKind::Box) {
    // An aligned box and a box whose AABB (overlapping the aligned one's) lies within its extent
    // on two axes touch (see slabDistance).
    if (b.aligned_box &&
        withinOnTwoAxes(w.pose[i].translation(), w.aabb_half[i], w.pose[j].translation(), w.aabb_half[j])) {
      return true;
    }
    if (a.aligned_box &&
        withinOnTwoAxes(w.pose[j].translation(), w.aabb_half[j], w.pose[i].translation(), w.aabb_half[i])) {
      return true;
    }
    return detail::boxesIntersect(boxRef(a, w.pose[i]), boxRef(b, w.pose[j]));
  }
  return fclIntersect(w.solver, a, w.pose[i], b, w.pose[j], w.contacts);
}

double CollisionWorld::pairDistance(int i, int j, double bound, Eigen::Vector3d& pa, Eigen::Vector3d& pb,
                                    int& narrow_checks) const {
  Workspace& w = *work_;
  const Body& a = geometry_->bodies[i];
  const Body& b = geometry_->bodies[j];
  const Eigen::Vector3d& ca = w.pose[i].translation();
  const Eigen::Vector3d& cb = w.pose[j].translation();
  // An aligned box is its world AABB (half extents aabb_half: its own, permuted by its rotation).
  const Eigen::Vector3d& ha = w.aabb_half[i];
  const Eigen::Vector3d& hb = w.aabb_half[j];
  if (a.aligned_box && b.aligned_box) {
    // Per axis: the gap between the intervals, or a common coordinate.
    for (int k = 0; k < 3; ++k) {
      const double lo_a = ca[k] - ha[k], hi_a = ca[k] + ha[k];
      const double lo_b = cb[k] - hb[k], hi_b = cb[k] + hb[k];
      if (hi_a < lo_b) {
        pa[k] = hi_a;
        pb[k] = lo_b;
      } else if (hi_b < lo_a) {
        pa[k] = lo_a;
        pb[k] = hi_b;
      } else {  // overlap: the middle of the common interval
        pa[k] = pb[k] = 0.5 * (std::max(lo_a, lo_b) + std::min(hi_a, hi_b));
      }
    }
    return (pa - pb).norm();
  }
  double d = 0.0;
  if (b.aligned_box && a.kind == scene::ShapeKind::Box &&
      slabDistance(ca, w.pose[i].linear(), a.half, ha, cb, hb, d, pa, pb)) {
    return d;
  }
  if (a.aligned_box && b.kind == scene::ShapeKind::Box &&
      slabDistance(cb, w.pose[j].linear(), b.half, hb, ca, ha, d, pb, pa)) {
    return d;
  }
  ++narrow_checks;
  if (a.kind == scene::ShapeKind::Box && b.kind == scene::ShapeKind::Box) {
    return detail::boxDistance(boxRef(a, w.pose[i]), boxRef(b, w.pose[j]), pa, pb);
  }
  // FCL for cylinders and spheres. The exact intersection test first: GJK's distance is
  // unreliable for shapes in shallow contact (it may report a small positive distance).
  if (fclIntersect(w.solver, a, w.pose[i], b, w.pose[j], w.contacts)) {
    pa = pb = w.contacts.empty() ? Eigen::Vector3d(0.5 * (ca + cb)) : w.contacts.front().pos;
    return 0.0;
  }
  if (!fclDistance(w.solver, a, w.pose[i], b, w.pose[j], d, pa, pb)) {
    // GJK claims contact where the exact test found none: the shapes are barely apart; report
    // the (conservative) lower bound.
    pa = ca;
    pb = cb;
    return std::max(bound, 0.0);
  }
  return d;
}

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
    return intersects(p.i, p.j);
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
        if (a.kind == scene::ShapeKind::Box && b.kind == scene::ShapeKind::Box && !(a.aligned_box && b.aligned_box) &&
            detail::faceAxisBound(boxRef(a, w.pose[p.i]), boxRef(b, w.pose[p.j])) >= margin) {
          continue;  // a separating face axis keeps them apart by the margin
        }
        Eigen::Vector3d pa, pb;
        if (pairDistance(p.i, p.j, 0.0, pa, pb, result.narrow_phase_checks) < margin) {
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
        w.bound.push_back(
            std::max(group_bound, lowerBound(w.pose[p.i].translation(), w.pose[p.j].translation(), g.bodies[p.i].radius,
                                             g.bodies[p.j].radius, w.aabb_half[p.i], w.aabb_half[p.j])));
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
        const Body& a = g.bodies[p.i];
        const Body& b = g.bodies[p.j];
        if (!w.refined[k] && bound < request.cap && a.kind == scene::ShapeKind::Box &&
            b.kind == scene::ShapeKind::Box && !(a.aligned_box && b.aligned_box)) {
          // Tighten the bound before measuring; re-select if another pair is now lower.
          w.refined[k] = 1;
          const double sat = detail::faceAxisBound(boxRef(a, w.pose[p.i]), boxRef(b, w.pose[p.j]));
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
        Eigen::Vector3d pa, pb;
        const double d = pairDistance(p.i, p.j, bound, pa, pb, result.narrow_phase_checks);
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

double DistanceResult::minimum() const { return std::min({robot_robot.distance, self.distance, obstacle.distance}); }

const Eigen::Isometry3d& CollisionWorld::linkPose(int robot, int link) const {
  if (robot < 0 || robot >= scene_->robotCount() || link < 0 ||
      link >= static_cast<int>(work_->link_world[robot].size())) {
    throw Error(scene_->source() + ": no collision link " + std::to_string(link) + " of robot " +
                std::to_string(robot));
  }
  updateKinematics(robot);
  const scene::Robot& r = scene_->robots()[robot];
  work_->link_world[robot][link] = r.base * work_->fk[robot].link_poses[r.links[link].chain_link];
  return work_->link_world[robot][link];
}

const Eigen::Isometry3d& CollisionWorld::tipPose(int robot) const {
  if (robot < 0 || robot >= scene_->robotCount()) {
    throw Error(scene_->source() + ": no robot " + std::to_string(robot));
  }
  updateKinematics(robot);
  work_->tip_world[robot] = scene_->robots()[robot].base * work_->fk[robot].tip_pose;
  return work_->tip_world[robot];
}

const Eigen::Isometry3d& CollisionWorld::shapePose(int robot, int link, int shape) const {
  if (robot < 0 || robot >= scene_->robotCount() || link < 0 ||
      link >= static_cast<int>(scene_->robots()[robot].links.size()) || shape < 0 ||
      shape >= static_cast<int>(scene_->robots()[robot].links[link].shapes.size())) {
    throw Error(scene_->source() + ": no collision shape " + std::to_string(shape) + " of link " +
                std::to_string(link) + " of robot " + std::to_string(robot));
  }
  return work_->pose[geometry_->link_first_body[robot][link] + shape];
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
