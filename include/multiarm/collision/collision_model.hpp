#pragma once
/// @file
/// The immutable collision model of a scene (the "Model" of Pinocchio's Model/Data split): one
/// FCL shape for every collision shape of every robot link and every obstacle, the candidate
/// pair lists (allowed pairs removed), how each shape hangs on its robot's kinematic chain, and
/// each link's radius about its frame. Built once per scene and shared, read-only, by any number
/// of query objects (CollisionWorld, the "Data"), one per thread.

#include <memory>
#include <string>

#include "multiarm/scene/scene.hpp"

namespace multiarm::collision {

using scene::BodyRef;

namespace detail {
struct ModelData;
}  // namespace detail

/// Geometry, pairs and posing data of one scene; immutable after construction, so it may be
/// read from any number of threads at once. Hold it by std::shared_ptr<const CollisionModel>
/// (CollisionModel::build) and give it to CollisionWorld's constructor. A model built for the
/// whole scene answers queries about any subset of its robots (the requests' robot masks), so
/// one model serves every phase of a plan. The Scene must outlive the model.
class CollisionModel {
 public:
  /// Builds the FCL geometry and pair lists of the scene.
  /// @throws multiarm::Error when the scene has more than 64 robots (the request masks are 64 bits).
  explicit CollisionModel(const scene::Scene& scene);
  /// The same, shared: what CollisionWorld takes.
  static std::shared_ptr<const CollisionModel> build(const scene::Scene& scene);
  ~CollisionModel();
  CollisionModel(const CollisionModel&) = delete;  // one model per scene: share it instead
  CollisionModel& operator=(const CollisionModel&) = delete;

  const scene::Scene& scene() const { return *scene_; }

  /// Radius of the smallest sphere about the link frame's origin containing all of the link's
  /// collision shapes (Robot::links()[link]) [m]. @throws multiarm::Error on an index out of range.
  double linkOriginRadius(int robot, int link) const;
  /// "robot/link" or the obstacle name; "" for an invalid ref.
  std::string bodyName(const BodyRef& body) const;

  /// Number of candidate (non-allowed) pairs of each kind, for statistics.
  int robotRobotPairCount() const;
  int selfPairCount() const;
  int obstaclePairCount() const;

  /// Internal to the collision module (its queries read the model through it).
  const detail::ModelData& data() const { return *data_; }

 private:
  const scene::Scene* scene_ = nullptr;
  std::unique_ptr<const detail::ModelData> data_;
};

/// Collision models built so far on the calling thread (CollisionModel constructions; worlds
/// sharing a model and copies of worlds are not counted); planning reports the difference over
/// a call.
long collisionModelsBuilt();

}  // namespace multiarm::collision
