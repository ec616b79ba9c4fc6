#include "box_distance.hpp"

#include "box_batch.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace multiarm::collision::detail {

namespace {

/// Distances meeting within this are the exact distance (an upper bound within this of a lower
/// bound) [m].
constexpr double kMeetTolerance = 1e-12;

inline Eigen::Vector3d clampToBox(const Eigen::Vector3d& v, const Eigen::Vector3d& h) {
  return v.cwiseMax(-h).cwiseMin(h);
}

/// Corner s (bit k set: +h_k, else -h_k) of a box with half extents h, in its own frame.
inline Eigen::Vector3d corner(int s, const Eigen::Vector3d& h) {
  return Eigen::Vector3d((s & 1) ? h.x() : -h.x(), (s & 2) ? h.y() : -h.y(), (s & 4) ? h.z() : -h.z());
}

/// Edge e (0..11) of a box with half extents h in its own frame: parallel to axis e / 4, at
/// the signs (bits of e % 4) of the two other coordinates.
inline void edge(int e, const Eigen::Vector3d& h, Eigen::Vector3d& p0, Eigen::Vector3d& p1) {
  const int axis = e / 4, k1 = (axis + 1) % 3, k2 = (axis + 2) % 3;
  p0[k1] = (e & 1) ? h[k1] : -h[k1];
  p0[k2] = (e & 2) ? h[k2] : -h[k2];
  p0[axis] = -h[axis];
  p1 = p0;
  p1[axis] = h[axis];
}

}  // namespace

bool boxesIntersect(const BoxRef& a, const BoxRef& b) noexcept {
  const Eigen::Vector3d& A = a.h;
  const Eigen::Vector3d& B = b.h;
  const Eigen::Vector3d p = b.c - a.c;
  const Eigen::Vector3d pp = a.r.transpose() * p;   // b's centre in a's frame
  const Eigen::Matrix3d R = a.r.transpose() * b.r;  // b's axes in a's frame
  Eigen::Matrix3d Q = R.cwiseAbs();
  for (int i = 0; i < 3; ++i) {  // a's face normals
    if (std::abs(pp[i]) - (Q.row(i).dot(B) + A[i]) > 0) return false;
  }
  for (int j = 0; j < 3; ++j) {  // b's face normals
    if (std::abs(b.r.col(j).dot(p)) - (Q.col(j).dot(A) + B[j]) > 0) return false;
  }
  // Cross products of near-parallel edges are near zero: pad |R| so round-off cannot make such
  // an axis separate (as FCL does: 10 eps scaled by the largest half extent, at least 1).
  Q.array() += std::max({A.maxCoeff(), B.maxCoeff(), 1.0}) * 10.0 * std::numeric_limits<double>::epsilon();
  for (int i = 0; i < 3; ++i) {  // a_i x b_j, unnormalised
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double t = pp[i2] * R(i1, j) - pp[i1] * R(i2, j);
      const double r = A[i1] * Q(i2, j) + A[i2] * Q(i1, j) + B[j1] * Q(i, j2) + B[j2] * Q(i, j1);
      if (std::abs(t) - r > 0) return false;
    }
  }
  return true;
}

double faceAxisBound(const BoxRef& a, const BoxRef& b) noexcept {
  const Eigen::Vector3d t = b.c - a.c;
  const Eigen::Matrix3d c = (a.r.transpose() * b.r).cwiseAbs();  // |a_i . b_j|
  const Eigen::Vector3d ta = a.r.transpose() * t;
  const Eigen::Vector3d tb = b.r.transpose() * t;
  const Eigen::Vector3d gap_a = ta.cwiseAbs() - a.h - c * b.h;
  const Eigen::Vector3d gap_b = tb.cwiseAbs() - b.h - c.transpose() * a.h;
  return std::max({0.0, gap_a.maxCoeff(), gap_b.maxCoeff()});
}

double segmentSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                      const Eigen::Vector3d& q1, Eigen::Vector3d& cp, Eigen::Vector3d& cq) noexcept {
  constexpr double kTiny = 1e-300;
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    // both points
  } else if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      // Minimise |r + s d1 - t d2|^2 over the unit square: the unconstrained s for the lines
      // (0 for parallel lines), then t for that s, re-clamping s when t leaves [0, 1].
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  cp = p0 + s * d1;
  cq = q0 + t * d2;
  return (cp - cq).norm();
}

double boxDistance(const BoxRef& a, const BoxRef& b, Eigen::Vector3d& pa, Eigen::Vector3d& pb) noexcept {
  const Eigen::Vector3d& A = a.h;
  const Eigen::Vector3d& B = b.h;
  // Everything in a's frame: b's centre t and axes R.
  const Eigen::Vector3d t = a.r.transpose() * (b.c - a.c);
  const Eigen::Matrix3d R = a.r.transpose() * b.r;
  const Eigen::Matrix3d Q = R.cwiseAbs();
  const Eigen::Vector3d tb = R.transpose() * t;  // t in b's frame

  // Lower bound: the largest gap over the 15 separating axes; the face axes first.
  double lower = 0.0;
  for (int i = 0; i < 3; ++i) lower = std::max(lower, std::abs(t[i]) - (A[i] + Q.row(i).dot(B)));
  for (int j = 0; j < 3; ++j) lower = std::max(lower, std::abs(tb[j]) - (B[j] + Q.col(j).dot(A)));
  // A face axis clearly separating them settles the contact question; else the exact test.
  if (lower <= kMeetTolerance && boxesIntersect(a, b)) {
    pb = b.c + b.r * clampToBox(b.r.transpose() * (a.c - b.c), b.h);
    pa = pb;
    return 0.0;
  }
  int best_i = -1, best_j = -1;  // the edge-edge axis a_i x b_j attaining it, if one does
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const double l2 = R(i1, j) * R(i1, j) + R(i2, j) * R(i2, j);
      if (l2 < 1e-18) continue;  // parallel edges: the face axes cover them
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double proj = std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      const double r = A[i1] * Q(i2, j) + A[i2] * Q(i1, j) + B[j1] * Q(i, j2) + B[j2] * Q(i, j1);
      const double num = proj - r;
      if (num <= 0.0 || num * num <= lower * lower * l2) continue;  // gap = num / sqrt(l2) <= lower
      lower = num / std::sqrt(l2);
      best_i = i;
      best_j = j;
    }
  }

  // Upper bound: the nearest vertex of either box to the other box (exact point-box distances).
  // A vertex is its box's centre plus or minus each half axis: the half axes in the other box's
  // frame once, then sums (no matrix product per vertex), and each vertex's distance in the
  // frame of the box it is measured against.
  Eigen::Vector3d xa, xb;                                                                  // nearest points, a's frame
  const Eigen::Vector3d b0 = R.col(0) * B[0], b1 = R.col(1) * B[1], b2 = R.col(2) * B[2];  // in a's frame
  const Eigen::Vector3d a0 = R.row(0).transpose() * A[0], a1 = R.row(1).transpose() * A[1],
                        a2 = R.row(2).transpose() * A[2];  // a's half axes in b's frame
  const Eigen::Vector3d minus_tb = -tb;                    // a's centre in b's frame
  double best2, da;
  const int nb = nearestVertex(t.data(), b0.data(), b1.data(), b2.data(), A.data(), best2);
  const int na = nearestVertex(minus_tb.data(), a0.data(), a1.data(), a2.data(), B.data(), da);
  auto vertex = [](int s, const Eigen::Vector3d& c, const Eigen::Vector3d& e0, const Eigen::Vector3d& e1,
                   const Eigen::Vector3d& e2) {
    return Eigen::Vector3d(c + ((s & 1) ? e0 : -e0) + ((s & 2) ? e1 : -e1) + ((s & 4) ? e2 : -e2));
  };
  if (da < best2) {  // a's vertex na, and b's point nearest to it
    best2 = da;
    xa = corner(na, A);
    xb = t + R * clampToBox(vertex(na, minus_tb, a0, a1, a2), B);
  } else {  // b's vertex nb, and a's point nearest to it
    xb = vertex(nb, t, b0, b1, b2);
    xa = clampToBox(xb, A);
  }
  double best = std::sqrt(best2);
  auto finish = [&](double d) {
    pa = a.c + a.r * xa;
    pb = a.c + a.r * xb;
    return d;
  };
  // The candidate's own direction n = xb - xa is a separating axis too: the gap between the
  // boxes' projections on it is a lower bound, equal to |n| when the pair is the nearest one
  // (then the slab between the two points separates the boxes). This certifies the
  // vertex-vertex and vertex-edge cases, whose direction is none of the 15 axes.
  auto gapAlong = [&](const Eigen::Vector3d& n) {
    const double len = n.norm();
    if (len <= 0.0) return 0.0;
    const double max_a = A.dot(n.cwiseAbs());                               // a centred at the origin
    const double min_b = n.dot(t) - B.dot((R.transpose() * n).cwiseAbs());  // b about t
    return (min_b - max_a) / len;
  };
  lower = std::max(lower, gapAlong(xb - xa));
  if (best <= lower + kMeetTolerance) return finish(best);

  // The edge pair of the best edge-edge axis: a's edge along a_i and b's edge along b_j that
  // are extreme towards each other along n = a_i x b_j.
  if (best_i >= 0) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[(best_i + 1) % 3] = -R((best_i + 2) % 3, best_j);
    n[(best_i + 2) % 3] = R((best_i + 1) % 3, best_j);
    if (t.dot(n) < 0) n = -n;  // from a towards b
    Eigen::Vector3d p0, p1;
    for (int k = 0; k < 3; ++k) p0[k] = n[k] >= 0 ? A[k] : -A[k];
    p1 = p0;
    p0[best_i] = -A[best_i];
    p1[best_i] = A[best_i];
    const Eigen::Vector3d m = R.transpose() * n;  // n in b's frame
    Eigen::Vector3d q0, q1;
    for (int k = 0; k < 3; ++k) q0[k] = m[k] <= 0 ? B[k] : -B[k];
    q1 = q0;
    q0[best_j] = -B[best_j];
    q1[best_j] = B[best_j];
    Eigen::Vector3d cp, cq;
    const double e = segmentSegment(p0, p1, t + R * q0, t + R * q1, cp, cq);
    if (e < best) {
      best = e;
      xa = cp;
      xb = cq;
      lower = std::max(lower, gapAlong(xb - xa));
    }
    if (best <= lower + kMeetTolerance) return finish(best);
  }

  // The bounds do not meet (rare): measure every edge pair.
  Eigen::Vector3d ea0[12], ea1[12], eb0[12], eb1[12];
  for (int e = 0; e < 12; ++e) {
    edge(e, A, ea0[e], ea1[e]);
    Eigen::Vector3d q0, q1;
    edge(e, B, q0, q1);
    eb0[e] = t + R * q0;
    eb1[e] = t + R * q1;
  }
  for (int ea = 0; ea < 12; ++ea) {
    for (int eb = 0; eb < 12; ++eb) {
      Eigen::Vector3d cp, cq;
      const double e = segmentSegment(ea0[ea], ea1[ea], eb0[eb], eb1[eb], cp, cq);
      if (e < best) {
        best = e;
        xa = cp;
        xb = cq;
      }
    }
  }
  return finish(best);
}

}  // namespace multiarm::collision::detail
