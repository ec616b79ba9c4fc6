#pragma once
/// @file
/// The collision-type classifier of thesis sec. 4.1: two objects moving on straight lines
/// collide acutely (0° < a < 90°), obtusely (90° < a < 180°), perpendicularly (a = 90°),
/// San-Diego (a = 0°, same path and direction, the rear one faster) or head-on (a = 180°),
/// where a is the angle between their directions of motion at the collision. Types 1–3 can
/// be avoided by changing speeds alone; types 4–5 need a different path.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace multiarm::collision {

/// Sec. 4.1 collision types, numbered as in the thesis.
enum class CollisionType {
  None = 0,           ///< no collision
  Acute = 1,          ///< 0° < a < 90°
  Obtuse = 2,         ///< 90° < a < 180°
  Perpendicular = 3,  ///< a = 90° (within the tolerance)
  SanDiego = 4,       ///< a = 0°: same path, same direction, the rear one faster (or the front one standing)
  HeadOn = 5,         ///< a = 180°: same path, opposite directions
};

/// "none", "acute", "obtuse", "perpendicular", "san-diego", "head-on".
const char* toString(CollisionType type);

/// True for types 1–3 (and None): speed changes alone can avoid the collision (sec. 4.1).
bool timeAdjustable(CollisionType type);

struct CollisionTypeRequest {
  /// |a - 90°| below this is perpendicular [rad] (default 5°).
  double perpendicular_tolerance = 5.0 * 3.14159265358979323846 / 180.0;
  /// a below this is San-Diego, above 180° minus this is head-on [rad] (default 10°).
  double parallel_tolerance = 10.0 * 3.14159265358979323846 / 180.0;
  /// A robot whose tip moves less than this over its whole path is standing still [m].
  double min_travel = 1e-6;
};

struct CollisionTypeResult {
  CollisionType type = CollisionType::None;
  bool time_adjustable = true;  ///< timeAdjustable(type)
  /// Angle a between the two directions of motion at the collision [rad], in [0, π];
  /// 0 when one robot stands still (San-Diego against a standing robot).
  double angle = 0.0;
  Eigen::Vector3d direction_a = Eigen::Vector3d::Zero();  ///< unit direction of motion of a (0 if standing)
  Eigen::Vector3d direction_b = Eigen::Vector3d::Zero();  ///< unit direction of motion of b (0 if standing)
  int sample = -1;                                        ///< the collision sample index classified, -1 for None
};

/// Classifies a collision between two robots from their tip paths.
/// @param tip_a, tip_b  tip positions of robot a and b at common sample times [m], equal length >= 2
/// @param first_collision_sample  index of the first colliding sample, -1 for no collision
/// The direction of motion of each robot at the collision is the chord of its tip path
/// around that sample (widened until it is longer than min_travel; the whole path's
/// chord when the tip barely moves there), which is the path's direction for the thesis's
/// straight-line motions. @throws multiarm::Error on mismatched lengths or a bad index.
CollisionTypeResult classifyCollision(const std::vector<Eigen::Vector3d>& tip_a,
                                      const std::vector<Eigen::Vector3d>& tip_b, int first_collision_sample,
                                      const CollisionTypeRequest& request = {});

}  // namespace multiarm::collision
