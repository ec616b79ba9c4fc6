#pragma once
/// @file
/// Internal to the collision module: exact box-box intersection and distance, used by
/// CollisionWorld instead of FCL's boxBox2 (which also builds contact points) and GJK (whose
/// iterations dominate the distance queries). Both are checked against FCL on random poses
/// (tests/collision/box_distance_test.cpp).

#include <Eigen/Core>

namespace multiarm::collision::detail {

/// A box: centre c, rotation r (columns: the box axes in the world), half extents h [m].
struct BoxRef {
  Eigen::Vector3d c;
  Eigen::Matrix3d r;
  Eigen::Vector3d h;
};

/// Separating-axis test on the 15 axes of two boxes, the decision FCL's boxBox2 makes (the
/// same axes in the same order, the same padding of the edge-edge axes against round-off):
/// true when no axis separates them (they touch or overlap).
bool boxesIntersect(const BoxRef& a, const BoxRef& b) noexcept;

/// Exact distance between two boxes and a nearest point on each (world frame) [m]; 0 when
/// boxesIntersect(a, b), with pa = pb a point of b near the contact (its point nearest to a's
/// centre). For separated boxes: the separating-axis gap is a lower bound and the nearest
/// vertex–box and (its) edge–edge pairs give upper bounds; when they meet (to 1e-12 m) that is
/// the distance, else every edge pair is measured (the closest points of two boxes are always a
/// vertex and a point of the other box, or a point of an edge of each).
double boxDistance(const BoxRef& a, const BoxRef& b, Eigen::Vector3d& pa, Eigen::Vector3d& pb) noexcept;

/// Separating-axis lower bound on the distance of two boxes: the largest gap between their
/// projections on the six face normals (0 when none separates). Cheap; used to prune pairs.
double faceAxisBound(const BoxRef& a, const BoxRef& b) noexcept;

/// Closest points of segments [p0, p1] and [q0, q1]; returns their distance.
double segmentSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                      const Eigen::Vector3d& q1, Eigen::Vector3d& cp, Eigen::Vector3d& cq) noexcept;

}  // namespace multiarm::collision::detail
