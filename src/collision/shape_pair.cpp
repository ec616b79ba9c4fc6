#include "shape_pair.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cmath>

namespace multiarm::collision::detail {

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
bool fclIntersect(FclScratch& s, const PosedBody& a, const PosedBody& b) {
  s.contacts.clear();
  return visitShape(a.body, [&](const auto& sa) {
    return visitShape(b.body,
                      [&](const auto& sb) { return s.solver.shapeIntersect(sa, a.pose, sb, b.pose, &s.contacts); });
  });
}

/// FCL's narrow-phase distance (GJK); false when the shapes intersect. Points in the world frame.
bool fclDistance(FclScratch& s, const PosedBody& a, const PosedBody& b, double& d, Eigen::Vector3d& pa,
                 Eigen::Vector3d& pb) {
  return visitShape(a.body, [&](const auto& sa) {
    return visitShape(b.body,
                      [&](const auto& sb) { return s.solver.shapeDistance(sa, a.pose, sb, b.pose, &d, &pa, &pb); });
  });
}

/// Box a (any orientation: centre c, rotation r, half extents h, world AABB half extents ah)
/// against the axis-aligned box b (centre cb, half extents hb) when a's AABB lies within b's
/// extent on at least two axes. Then the AABB test on the third axis is exact (a box's AABB is
/// tight: its extreme vertices reach it, and a convex a spanning the slab there meets b): when
/// the AABBs overlap the boxes touch (d = 0, pa = pb = b's point nearest to a's centre), else
/// the gap is the distance, from a's extreme vertex, which projects into b's face.
/// Returns false when a's AABB leaves b's extent on two or more axes (undecided).
bool slabDistance(const Eigen::Vector3d& c, const Eigen::Matrix3d& r, const Eigen::Vector3d& h,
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
bool withinOnTwoAxes(const Eigen::Vector3d& c, const Eigen::Vector3d& ah, const Eigen::Vector3d& cb,
                     const Eigen::Vector3d& hb) {
  int inside = 0;
  for (int k = 0; k < 3; ++k) inside += (c[k] - ah[k] >= cb[k] - hb[k] && c[k] + ah[k] <= cb[k] + hb[k]);
  return inside >= 2;
}

}  // namespace

bool shapesIntersect(const PosedBody& a, const PosedBody& b, FclScratch& fcl) {
  if (a.body.kind == scene::ShapeKind::Box && b.body.kind == scene::ShapeKind::Box) {
    // An aligned box and a box whose AABB (overlapping the aligned one's) lies within its extent
    // on two axes touch (see slabDistance).
    if (b.body.aligned_box && withinOnTwoAxes(a.pose.translation(), a.aabb_half, b.pose.translation(), b.aabb_half)) {
      return true;
    }
    if (a.body.aligned_box && withinOnTwoAxes(b.pose.translation(), b.aabb_half, a.pose.translation(), a.aabb_half)) {
      return true;
    }
    return boxesIntersect(boxRef(a), boxRef(b));
  }
  return fclIntersect(fcl, a, b);
}

double shapeDistance(const PosedBody& a, const PosedBody& b, double bound, Eigen::Vector3d& pa, Eigen::Vector3d& pb,
                     int& narrow_checks, FclScratch& fcl) {
  const Eigen::Vector3d& ca = a.pose.translation();
  const Eigen::Vector3d& cb = b.pose.translation();
  // An aligned box is its world AABB (half extents aabb_half: its own, permuted by its rotation).
  const Eigen::Vector3d& ha = a.aabb_half;
  const Eigen::Vector3d& hb = b.aabb_half;
  if (a.body.aligned_box && b.body.aligned_box) {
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
  const bool boxes = a.body.kind == scene::ShapeKind::Box && b.body.kind == scene::ShapeKind::Box;
  double d = 0.0;
  if (boxes && b.body.aligned_box && slabDistance(ca, a.pose.linear(), a.body.half, ha, cb, hb, d, pa, pb)) return d;
  if (boxes && a.body.aligned_box && slabDistance(cb, b.pose.linear(), b.body.half, hb, ca, ha, d, pb, pa)) return d;
  ++narrow_checks;
  if (boxes) return boxDistance(boxRef(a), boxRef(b), pa, pb);
  // FCL for cylinders and spheres. The exact intersection test first: GJK's distance is
  // unreliable for shapes in shallow contact (it may report a small positive distance).
  if (fclIntersect(fcl, a, b)) {
    pa = pb = fcl.contacts.empty() ? Eigen::Vector3d(0.5 * (ca + cb)) : fcl.contacts.front().pos;
    return 0.0;
  }
  if (!fclDistance(fcl, a, b, d, pa, pb)) {
    // GJK claims contact where the exact test found none: the shapes are barely apart; report
    // the (conservative) lower bound.
    pa = ca;
    pb = cb;
    return std::max(bound, 0.0);
  }
  return d;
}

}  // namespace multiarm::collision::detail
