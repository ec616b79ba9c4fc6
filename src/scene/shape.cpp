#include "multiarm/scene/shape.hpp"

#include <cmath>

namespace multiarm::scene {

double Shape::boundingRadius() const {
  switch (kind) {
    case ShapeKind::Box:
      return 0.5 * size.norm();
    case ShapeKind::Cylinder:
      return std::sqrt(radius * radius + 0.25 * length * length);
    case ShapeKind::Sphere:
      return radius;
  }
  return 0.0;
}

Eigen::Vector3d Shape::halfExtents() const {
  switch (kind) {
    case ShapeKind::Box:
      return 0.5 * size;
    case ShapeKind::Cylinder:
      return Eigen::Vector3d(radius, radius, 0.5 * length);
    case ShapeKind::Sphere:
      return Eigen::Vector3d::Constant(radius);
  }
  return Eigen::Vector3d::Zero();
}

const char* toString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box:
      return "box";
    case ShapeKind::Cylinder:
      return "cylinder";
    case ShapeKind::Sphere:
      return "sphere";
  }
  return "?";
}

}  // namespace multiarm::scene
