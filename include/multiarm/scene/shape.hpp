#pragma once
/// @file
/// Primitive collision shapes of robot links and static obstacles (thesis sec. 4.3.1
/// models links by fitted ellipses; multiarm uses exact boxes, cylinders and spheres).

#include <Eigen/Core>

namespace multiarm::scene {

/// The kind of a primitive shape.
enum class ShapeKind { Box, Cylinder, Sphere };

/// A primitive shape centred on its own frame, with the URDF / FCL conventions:
/// a box is axis-aligned in its frame, a cylinder's axis is its frame's z axis.
struct Shape {
  ShapeKind kind = ShapeKind::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full edge lengths x, y, z [m]; unused otherwise
  double radius = 0.0;                             ///< cylinder, sphere: radius [m]
  double length = 0.0;                             ///< cylinder: full length along z [m]

  /// Radius of the smallest sphere about the shape's centre that contains it [m].
  double boundingRadius() const;
  /// Half extents of the smallest box about the centre, aligned with the shape frame, that contains it [m].
  Eigen::Vector3d halfExtents() const;
};

/// "box", "cylinder" or "sphere".
const char* toString(ShapeKind kind);

}  // namespace multiarm::scene
