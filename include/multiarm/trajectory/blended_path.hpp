#pragma once
/// @file
/// A geometric joint-space path through waypoints: straight segments joined at every corner by
/// a smooth blend inside a tolerance tube. It generalises the thesis's constant-acceleration
/// blend of sec. 3.3.1 (eqs. 3.65–3.72, a parabola: the tangent turns linearly from the
/// incoming to the outgoing direction) to joint space, with one change: the tangent turns by
/// the smoothstep h(λ) = 3λ² − 2λ³ instead of linearly, so the curvature is zero at both ends
/// of the blend and the path is C2 (a parabolic blend is only C1, which makes the joint jerk
/// unbounded at every blend end). Time-free: timing is time_optimal.hpp's job.

#include <Eigen/Core>
#include <vector>

namespace multiarm::trajectory {

/// What to build a BlendedPath from.
struct BlendedPathRequest {
  /// dof × K waypoints [m or rad], K ≥ 2; column k is waypoint k. Consecutive equal columns
  /// (closer than 1e-12) are merged.
  Eigen::MatrixXd waypoints;
  /// Largest distance [joint units, Euclidean in joint space] between a blend and the
  /// unblended polyline; 0: no blends (the path stops at every corner).
  double tolerance = 0.0;
  /// Empty: every corner blended as far as `tolerance` and the segment lengths allow; else K
  /// entries in [0, 1], one per waypoint (the first and last are ignored): corner k's blend
  /// length is multiplied by blend_scale[k]. Planning shrinks a corner whose blend fails
  /// certification by lowering its entry (0: stop at that corner).
  Eigen::VectorXd blend_scale;
};

/// Path point: q(s) and its derivatives with respect to the path parameter s. Sizes: dof().
struct PathPoint {
  Eigen::VectorXd q;     ///< position [m or rad]
  Eigen::VectorXd dq;    ///< dq/ds
  Eigen::VectorXd ddq;   ///< d²q/ds²
  Eigen::VectorXd dddq;  ///< d³q/ds³ (linear in s on a blend, 0 on lines)
};

/// Straight segments between waypoints with blended corners, parameterised by s ∈ [0, length()].
///
/// Corner k (waypoint w_k, incoming unit direction u₁, outgoing u₂, turn angle θ) with blend
/// half-length ℓ_k replaces the polyline on [s_k − ℓ_k, s_k + ℓ_k] (s_k: the polyline's arc
/// length at w_k) by, with λ = (s − s_k + ℓ_k)/(2ℓ_k) ∈ [0, 1],
///   q(s)  = w_k − ℓ_k u₁ + 2ℓ_k (λ u₁ + (λ³ − λ⁴/2)(u₂ − u₁)),
///   q'(s) = u₁ + h(λ)(u₂ − u₁),  h(λ) = 3λ² − 2λ³.
/// It leaves the incoming segment at distance ℓ_k before w_k and joins the outgoing one ℓ_k
/// after it with matching q' and q'' = 0. Its largest distance from the polyline is at λ = 1/2:
/// (3/16) ℓ_k sin θ. So s is arc length on the straight parts and the polyline's arc length at
/// every blend end (start, goal and every waypoint keep their s_k); inside a blend
/// cos(θ/2) ≤ |q'| ≤ 1. ℓ_k = blend_scale_k · min(w_k, c_{k−1}, c_k) with the wish
/// w_k = tolerance / ((3/16) sin θ) and c the part of each adjacent segment (length L) corner k
/// may use: all of L when the wishes of its two corners fit in it (w_k + w_other ≤ L; the first
/// and last segments have one corner, w_other = 0), else L w_k / (w_k + w_other). So neighbouring
/// blends never overlap, a blend may reach the start or the goal, and shrinking one blend
/// (blend_scale) changes no other.
///
/// A corner with ℓ_k = 0 (tolerance 0, scale 0, or a reversal θ = π) is a break point: q' jumps
/// there and any timing must come to rest. Collinear waypoints (θ = 0) are neither blends nor
/// break points. Immutable.
class BlendedPath {
 public:
  /// @throws multiarm::Error when there are fewer than 2 waypoints, a value is not finite, the
  /// tolerance is negative or not finite, blend_scale has the wrong size or an entry outside
  /// [0, 1], or all waypoints coincide (a path of length 0).
  explicit BlendedPath(const BlendedPathRequest& request);

  int dof() const { return static_cast<int>(start_.size()); }
  double length() const { return length_; }  ///< s at the goal
  /// Number of waypoints of the request (K), merged duplicates included.
  int waypointCount() const { return static_cast<int>(waypoint_s_.size()); }
  /// s_k of waypoint k on the unblended polyline (0 for the first, length() for the last).
  double waypointS(int k) const;
  /// Blend half-length ℓ_k of waypoint k (0 at the ends, at merged duplicates and break points).
  double blendHalfLength(int k) const;
  /// Largest distance of corner k's blend from the polyline, (3/16) ℓ_k sin θ_k.
  double blendDeviation(int k) const;
  /// Turn angle θ_k ∈ [0, π] at waypoint k [rad] (0 at the ends).
  double turnAngle(int k) const;
  /// s of every break point (corners where q' jumps), ascending; the timing rests there.
  const std::vector<double>& breakPoints() const { return breaks_; }
  /// s where the path changes piece (a line begins or ends a blend), ascending, with 0 and length().
  const std::vector<double>& pieceBoundaries() const { return boundaries_; }

  /// q and its s-derivatives at s (clamped to [0, length()]). At a break point, the outgoing
  /// segment's derivatives. q(0) and q(length()) are the first and last waypoints exactly.
  PathPoint evaluate(double s) const;
  /// Same, into a preallocated point (resized when needed).
  void evaluate(double s, PathPoint& point) const;

 private:
  struct Piece {
    double s0 = 0.0, s1 = 0.0;  // parameter range
    bool blend = false;
    Eigen::VectorXd a;       // line: start point; blend: w − ℓ u₁
    Eigen::VectorXd u1, u2;  // line: u1 the direction; blend: incoming and outgoing
    double half = 0.0;       // blend: ℓ
  };
  int pieceIndex(double s) const;

  Eigen::VectorXd start_, goal_;
  double length_ = 0.0;
  std::vector<double> waypoint_s_, half_, deviation_, angle_;
  std::vector<double> breaks_, boundaries_;
  std::vector<Piece> pieces_;
};

}  // namespace multiarm::trajectory
