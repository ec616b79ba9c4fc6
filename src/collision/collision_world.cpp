#include "multiarm/collision/collision_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"

namespace multiarm::collision {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One FCL shape: a collision element of a robot link, or an obstacle.
struct Body {
  BodyRef ref;
  int chain_link = -1;                                       // robot bodies: index into link_poses
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // shape in link frame (robot) / in world (obstacle)
  bool origin_identity = true;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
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
  std::vector<Group> robot_groups, obstacle_groups;           // the same pairs grouped (collision queries)
  std::vector<std::vector<double>> link_origin_radius;  // [robot][link]
  std::vector<int> first_body;                          // per robot: first index into bodies
  std::vector<int> body_count;                          // per robot
  size_t max_pairs = 0;
};

struct CollisionWorld::Workspace {
  std::vector<kinematics::ForwardKinematicsResult> fk;     // per robot
  std::vector<std::vector<Eigen::Isometry3d>> link_world;  // [robot][link]
  std::vector<Eigen::Isometry3d> tip_world;                // per robot
  std::vector<Eigen::Isometry3d> pose;                     // per body, world
  std::vector<Eigen::Vector3d> aabb_half;                  // per body, world-axis half extents
  std::vector<Eigen::Vector3d> robot_min, robot_max;       // per robot, AABB of all its bodies
  std::vector<std::pair<double, int>> order;               // distance branch and bound buffer
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;
  fcl::DistanceRequestd distance_request;
  fcl::DistanceResultd distance_result;
};

CollisionWorld::CollisionWorld(const scene::Scene& scene) : scene_(&scene) {
  auto g = std::make_shared<Geometry>();
  const auto& robots = scene.robots();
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
  g->max_pairs = std::max({g->robot_pairs.size(), g->self_pairs.size(), g->obstacle_pairs.size()});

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
  w.order.reserve(g->max_pairs);
  w.collision_request.num_max_contacts = 1;
  w.collision_request.enable_contact = false;
  w.distance_request.enable_nearest_points = true;
  w.distance_request.enable_signed_distance = false;
  w.distance_request.gjk_solver_type = fcl::GST_INDEP;
  geometry_ = g;
  // Pose at the middle of the limits so linkPose/tipPose are defined before any query.
  pose((scene.compositeLower() + scene.compositeUpper()) * 0.5);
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
  work_->order.reserve(geometry_->max_pairs);
}

CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) {
    scene_ = other.scene_;
    geometry_ = other.geometry_;
    work_ = std::make_unique<Workspace>(*other.work_);
    work_->order.reserve(geometry_->max_pairs);
  }
  return *this;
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
  pose(q);
}

void CollisionWorld::pose(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Workspace& w = *work_;
  const Geometry& g = *geometry_;
  const auto& robots = scene_->robots();
  for (size_t r = 0; r < robots.size(); ++r) {
    const scene::Robot& robot = robots[r];
    kinematics::forwardKinematics(robot.chain, q.segment(robot.offset, robot.dof()), w.fk[r]);
    for (size_t l = 0; l < robot.links.size(); ++l) {
      w.link_world[r][l] = robot.base * w.fk[r].link_poses[robot.links[l].chain_link];
    }
    w.tip_world[r] = robot.base * w.fk[r].tip_pose;
    const int first = g.first_body[r];
    for (int k = first; k < first + g.body_count[r]; ++k) {
      const Body& b = g.bodies[k];
      const Eigen::Isometry3d& link = w.link_world[r][b.ref.link];
      if (b.origin_identity) {
        w.pose[k] = link;
      } else {
        w.pose[k] = link * b.origin;
      }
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

CollisionResult CollisionWorld::collide(const Eigen::Ref<const Eigen::VectorXd>& q, const CollisionRequest& request) {
  checkSize(q);
  pose(q);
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
    w.collision_result.clear();
    fcl::collide(a.geometry.get(), w.pose[p.i], b.geometry.get(), w.pose[p.j], w.collision_request, w.collision_result);
    return w.collision_result.isCollision();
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
      const Eigen::Vector3d& c = w.pose[gr.other_body].translation();
      const Eigen::Vector3d& h = w.aabb_half[gr.other_body];
      if (separatedAabb(w.robot_min[gr.robot], w.robot_max[gr.robot], c - h, c + h, 0.0)) continue;
      if (scan(gr.pairs)) return true;
    }
    return false;
  };
  if ((request.robot_robot && scanRobots()) || (request.obstacles && scanObstacles()) ||
      (request.self_collision && scan(g.self_pairs))) {
    if (request.enforce_safety_distance && result.first_a.isRobot() && result.first_b.isRobot() &&
        result.first_a.robot != result.first_b.robot) {
      result.safety_violation = true;  // contact between robots violates any safety distance
    }
    return result;
  }
  const double margin = scene_->safetyDistance();
  if (request.enforce_safety_distance && request.robot_robot && margin > 0.0) {
    for (const Group& gr : g.robot_groups) {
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
          w.distance_result.clear();
          d = fcl::distance(a.geometry.get(), w.pose[p.i], b.geometry.get(), w.pose[p.j], w.distance_request,
                            w.distance_result);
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
  pose(q);
  Workspace& w = *work_;
  const Geometry& g = *geometry_;
  DistanceResult result;
  auto minimum = [&](const std::vector<Pair>& pairs, PairDistance& out) {
    if (pairs.empty()) return;
    w.order.clear();
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
      const Pair& p = pairs[k];
      w.order.emplace_back(lowerBound(w.pose[p.i].translation(), w.pose[p.j].translation(), g.bodies[p.i].radius,
                                      g.bodies[p.j].radius, w.aabb_half[p.i], w.aabb_half[p.j]),
                           k);
    }
    std::sort(w.order.begin(), w.order.end());
    double best = kInf;
    for (const auto& [bound, k] : w.order) {
      if (bound >= best) break;
      const Pair& p = pairs[k];
      if (bound >= request.cap) {
        if (best == kInf) {  // nothing below the cap: report the smallest lower bound
          out.distance = std::max(bound, 0.0);
          out.exact = false;
          out.a = g.bodies[p.i].ref;
          out.b = g.bodies[p.j].ref;
          out.point_a = w.pose[p.i].translation();
          out.point_b = w.pose[p.j].translation();
        }
        break;
      }
      const Body& a = g.bodies[p.i];
      const Body& b = g.bodies[p.j];
      double d = 0.0;
      Eigen::Vector3d pa, pb;
      if (a.aligned_box && b.aligned_box) {
        d = alignedBoxDistance(w.pose[p.i].translation(), w.aabb_half[p.i], w.pose[p.j].translation(),
                               w.aabb_half[p.j], pa, pb);
      } else {
        ++result.narrow_phase_checks;
        w.distance_result.clear();
        d = fcl::distance(a.geometry.get(), w.pose[p.i], b.geometry.get(), w.pose[p.j], w.distance_request,
                          w.distance_result);
        pa = w.distance_result.nearest_points[0];
        pb = w.distance_result.nearest_points[1];
        if (d <= 0.0) {
          // FCL reports -1 for intersecting shapes (unsigned query): contact, distance 0, and a
          // contact point as both nearest points.
          d = 0.0;
          w.collision_result.clear();
          const fcl::CollisionRequestd contact_request(1, true);
          fcl::collide(a.geometry.get(), w.pose[p.i], b.geometry.get(), w.pose[p.j], contact_request,
                       w.collision_result);
          if (w.collision_result.numContacts() > 0) {
            pa = pb = w.collision_result.getContact(0).pos;
          } else {
            pa = w.pose[p.i].translation();
            pb = w.pose[p.j].translation();
          }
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
      if (best <= 0.0) break;
    }
  };
  if (request.robot_robot) minimum(g.robot_pairs, result.robot_robot);
  if (request.self) minimum(g.self_pairs, result.self);
  if (request.obstacles) minimum(g.obstacle_pairs, result.obstacle);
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
  return work_->link_world[robot][link];
}

const Eigen::Isometry3d& CollisionWorld::tipPose(int robot) const {
  if (robot < 0 || robot >= scene_->robotCount()) {
    throw Error(scene_->source() + ": no robot " + std::to_string(robot));
  }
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
