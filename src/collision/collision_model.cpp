#include "multiarm/collision/collision_model.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "model_data.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"

namespace multiarm::collision {

namespace {

constexpr int kMaxRobots = 64;  // bits of CollisionRequest::robots / DistanceRequest::robots

thread_local long models_built = 0;

using detail::Body;
using detail::Group;
using detail::ModelData;
using detail::Pair;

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

Body makeBody(const scene::Shape& shape, const scene::BodyRef& ref) {
  Body b;
  b.ref = ref;
  b.geometry = makeGeometry(shape);
  b.kind = shape.kind;
  b.radius = shape.boundingRadius();
  b.half = shape.halfExtents();
  return b;
}

/// The robots' shapes, with how each hangs on its chain, posed at the middle of the limits.
void addRobotBodies(const scene::Scene& scene, ModelData& m) {
  const auto& robots = scene.robots();
  m.link_origin_radius.resize(robots.size());
  m.link_first_body.resize(robots.size());
  m.posing.resize(robots.size());
  for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
    const scene::Robot& robot = robots[r];
    detail::RobotPosing& rp = m.posing[r];
    rp.base_r = robot.base.linear();
    rp.base_t = robot.base.translation();
    rp.first_body = static_cast<int>(m.bodies.size());
    // Rest configuration: the middle of the limits. Joint frames below only prismatic joints
    // keep their rotation at any configuration (a gantry's prefix is a pure translation).
    const Eigen::VectorXd rest = m.rest_q.segment(robot.offset, robot.dof());
    const kinematics::ForwardKinematicsResult fk = kinematics::forwardKinematics(robot.chain, rest);
    const auto& dofs = robot.chain.dofJoints();
    for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
      const scene::RobotLink& link = robot.links[l];
      m.link_first_body[r].push_back(static_cast<int>(m.bodies.size()));
      double lr = 0.0;
      for (const auto& cs : link.shapes) {
        Body b = makeBody(cs.shape, scene::BodyRef{r, l, -1});
        const kinematics::ChainLink& cl = robot.chain.links()[link.chain_link];
        const Eigen::Isometry3d attach = cl.dof_offset * cs.origin;
        b.attach_dof = cl.dof;
        b.attach_r = attach.linear();
        b.attach_t = attach.translation();
        b.attach_rotates = !b.attach_r.isApprox(Eigen::Matrix3d::Identity(), 0.0);
        const Eigen::Isometry3d frame = b.attach_dof < 0 ? Eigen::Isometry3d::Identity() : fk.dof_frames[b.attach_dof];
        b.rest_pose = robot.base * frame * attach;
        b.rest_aabb_half = b.rest_pose.linear().cwiseAbs() * b.half;
        if (b.attach_dof >= 0) {
          b.fixed_rotation = std::all_of(dofs.begin(), dofs.begin() + b.attach_dof + 1,
                                         [](const kinematics::DofJoint& d) { return d.prismatic; });
          if (b.fixed_rotation) b.fixed_offset = rp.base_t + rp.base_r * frame.linear() * b.attach_t;
        }
        m.bodies.push_back(b);
        lr = std::max(lr, originRadius(cs));
      }
      m.link_origin_radius[r].push_back(lr);
    }
    rp.body_count = static_cast<int>(m.bodies.size()) - rp.first_body;
  }
  m.robot_bodies = static_cast<int>(m.bodies.size());
}

/// The groups' pairs as SIMD rows (box_batch.hpp), in the groups' order and, inside a group, in
/// its pairs' order: a robot-robot group is a row per link shape of the first robot against the
/// second robot's shapes, an obstacle group the obstacle against the robot's shapes, a self
/// group a row per shape against the robot's later shapes.
void makeRows(ModelData& m, std::vector<Group>& groups, detail::RowSet& set) {
  for (Group& gr : groups) {
    gr.row_begin = static_cast<int>(set.rows.size());
    const detail::RobotPosing& rp = m.posing[gr.robot];
    std::size_t p = 0;
    while (p < gr.pairs.size()) {
      detail::Row row;
      if (gr.other_body >= 0) {  // the obstacle against the robot's shapes
        row.fixed = gr.other_body;
        row.start = rp.first_body;
        row.count = rp.body_count;
        row.fixed_is_a = false;
      } else {
        row.fixed = gr.pairs[p].i;
        const int other = gr.other_robot >= 0 ? gr.other_robot : gr.robot;
        const detail::RobotPosing& op = m.posing[other];
        row.start = gr.other_robot >= 0 ? op.first_body : row.fixed + 1;
        row.count = op.first_body + op.body_count - row.start;
      }
      row.lanes = set.lanes;
      const int padded = (row.count + detail::kRowLanes - 1) / detail::kRowLanes * detail::kRowLanes;
      set.valid.resize(set.valid.size() + padded, 0.0);
      // The group's pairs of this row (consecutive in the group's order).
      for (; p < gr.pairs.size(); ++p) {
        const Pair& q = gr.pairs[p];
        const int fixed = row.fixed_is_a ? q.i : q.j, k = row.fixed_is_a ? q.j : q.i;
        if (fixed != row.fixed) break;
        set.valid[row.lanes + k - row.start] = 1.0;
      }
      set.lanes += padded;
      set.rows.push_back(row);
    }
    gr.row_end = static_cast<int>(set.rows.size());
  }
}

void addPairs(const scene::Scene& scene, ModelData& m) {
  const int n = static_cast<int>(m.bodies.size());
  for (int i = 0; i < m.robot_bodies; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const scene::BodyRef& a = m.bodies[i].ref;
      const scene::BodyRef& b = m.bodies[j].ref;
      if (a.robot == b.robot && a.link == b.link) continue;  // shapes of one link
      if (scene.isAllowed(a, b)) continue;
      if (!b.isRobot()) {
        m.obstacle_pairs.push_back(Pair{i, j});
      } else if (a.robot == b.robot) {
        m.self_pairs.push_back(Pair{i, j});
      } else {
        m.robot_pairs.push_back(Pair{i, j});
      }
    }
  }
  const int robots = scene.robotCount();
  for (int ra = 0; ra < robots; ++ra) {
    for (int rb = ra + 1; rb < robots; ++rb) {
      Group gr;
      gr.robot = ra;
      gr.other_robot = rb;
      for (const Pair& p : m.robot_pairs) {
        if (m.bodies[p.i].ref.robot == ra && m.bodies[p.j].ref.robot == rb) gr.pairs.push_back(p);
      }
      if (!gr.pairs.empty()) m.robot_groups.push_back(std::move(gr));
    }
  }
  for (int j = m.robot_bodies; j < n; ++j) {
    for (int r = 0; r < robots; ++r) {
      Group gr;
      gr.robot = r;
      gr.other_body = j;
      for (const Pair& p : m.obstacle_pairs) {
        if (p.j == j && m.bodies[p.i].ref.robot == r) gr.pairs.push_back(p);
      }
      if (!gr.pairs.empty()) m.obstacle_groups.push_back(std::move(gr));
    }
  }
  for (int r = 0; r < robots; ++r) {
    Group gr;
    gr.robot = r;
    for (const Pair& p : m.self_pairs) {
      if (m.bodies[p.i].ref.robot == r) gr.pairs.push_back(p);
    }
    if (!gr.pairs.empty()) m.self_groups.push_back(std::move(gr));
  }
  makeRows(m, m.robot_groups, m.robot_rows);
  makeRows(m, m.obstacle_groups, m.obstacle_rows);
  makeRows(m, m.self_groups, m.self_rows);
  for (const detail::RowSet* set : {&m.robot_rows, &m.obstacle_rows, &m.self_rows}) {
    m.max_rows = std::max(m.max_rows, set->rows.size());
    m.max_lanes = std::max(m.max_lanes, static_cast<std::size_t>(set->lanes));
  }
  m.max_pairs = std::max({m.robot_pairs.size(), m.self_pairs.size(), m.obstacle_pairs.size()});
  m.max_groups = std::max({m.robot_groups.size(), m.self_groups.size(), m.obstacle_groups.size()});
}

}  // namespace

long collisionModelsBuilt() { return models_built; }

CollisionModel::CollisionModel(const scene::Scene& scene) : scene_(&scene) {
  if (scene.robotCount() > kMaxRobots) {
    throw Error(scene.source() + ": robots: a collision world takes at most " + std::to_string(kMaxRobots) +
                " robots (one bit each in the query's robot mask), the scene has " +
                std::to_string(scene.robotCount()));
  }
  auto m = std::make_unique<ModelData>();
  // The middle of the limits (0 for a joint without finite limits).
  m->rest_q = 0.5 * (scene.compositeLower() + scene.compositeUpper());
  for (Eigen::Index i = 0; i < m->rest_q.size(); ++i) {
    if (!std::isfinite(m->rest_q[i])) m->rest_q[i] = 0.0;
  }
  addRobotBodies(scene, *m);
  for (int o = 0; o < static_cast<int>(scene.obstacles().size()); ++o) {
    const scene::Obstacle& obs = scene.obstacles()[o];
    Body b = makeBody(obs.shape, scene::BodyRef{-1, -1, o});
    b.rest_pose = obs.pose;
    b.rest_aabb_half = obs.pose.linear().cwiseAbs() * b.half;
    m->bodies.push_back(b);
  }
  // Boxes whose orientation cannot change (only prismatic joints above them) and is
  // axis-aligned in the world.
  for (Body& b : m->bodies) {
    if (b.kind != scene::ShapeKind::Box) continue;
    const bool fixed_rotation = !b.ref.isRobot() || b.attach_dof < 0 || b.fixed_rotation;
    b.aligned_box = fixed_rotation && isAxisAligned(b.rest_pose.linear());
  }
  addPairs(scene, *m);
  data_ = std::move(m);
  ++models_built;
}

std::shared_ptr<const CollisionModel> CollisionModel::build(const scene::Scene& scene) {
  return std::make_shared<const CollisionModel>(scene);
}

CollisionModel::~CollisionModel() = default;

double CollisionModel::linkOriginRadius(int robot, int link) const {
  if (robot < 0 || robot >= scene_->robotCount() || link < 0 ||
      link >= static_cast<int>(data_->link_origin_radius[robot].size())) {
    throw Error(scene_->source() + ": no collision link " + std::to_string(link) + " of robot " +
                std::to_string(robot));
  }
  return data_->link_origin_radius[robot][link];
}

std::string CollisionModel::bodyName(const BodyRef& body) const { return scene_->bodyName(body); }

int CollisionModel::robotRobotPairCount() const { return static_cast<int>(data_->robot_pairs.size()); }
int CollisionModel::selfPairCount() const { return static_cast<int>(data_->self_pairs.size()); }
int CollisionModel::obstaclePairCount() const { return static_cast<int>(data_->obstacle_pairs.size()); }

}  // namespace multiarm::collision
