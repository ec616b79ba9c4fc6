#pragma once
/// @file
/// Internal to the collision module: the exact test and the exact distance of one posed pair of
/// shapes, the scalar end of the narrow phase (after box_batch.hpp's SIMD bounds). Box-box pairs
/// use box_distance.hpp (and, against an axis-aligned box, the AABBs where they decide); pairs
/// with a cylinder or a sphere go to FCL.

#include <fcl/narrowphase/contact_point.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>

#include <Eigen/Geometry>
#include <vector>

#include "box_distance.hpp"
#include "model_data.hpp"

namespace multiarm::collision::detail {

/// A body with its current world pose and world-axis AABB half extents.
struct PosedBody {
  const Body& body;
  const Eigen::Isometry3d& pose;
  const Eigen::Vector3d& aabb_half;
};

/// FCL's solver and contact buffer (per query object: FCL writes into them).
struct FclScratch {
  fcl::detail::GJKSolver_indep<double> solver;
  std::vector<fcl::ContactPointd> contacts;  // capacity kept between queries
};

inline BoxRef boxRef(const PosedBody& b) { return BoxRef{b.pose.translation(), b.pose.linear(), b.body.half}; }

/// Whether the two shapes touch or overlap (exact; box-box: FCL's boxBox2 decision).
bool shapesIntersect(const PosedBody& a, const PosedBody& b, FclScratch& fcl);

/// Exact distance of the pair and a nearest point on each (world frame) [m]; 0 in contact.
/// `lower_bound` is a known lower bound (what is reported when FCL's GJK claims a contact its
/// exact test did not find). Counts the exact shape tests it makes in narrow_checks.
double shapeDistance(const PosedBody& a, const PosedBody& b, double lower_bound, Eigen::Vector3d& pa,
                     Eigen::Vector3d& pb, int& narrow_checks, FclScratch& fcl);

}  // namespace multiarm::collision::detail
