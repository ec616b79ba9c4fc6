#pragma once
/// @file
/// Certified collision check of one straight composite joint-space segment.
///
/// Distance stepping: at a parameter s the collision world gives the minimum distances d_c
/// (robot–robot, same-robot, robot–obstacle; thesis eq. 4.3) and motion_bound.hpp gives for
/// each kind c an upper bound M_c on how much d_c can change per unit of s. Every point of
/// [s - ρ, s + ρ] with ρ = min_c (d_c - m_c) / M_c then keeps every distance at or above its
/// limit m_c (the safety distance for robot pairs, 0 otherwise): the interval is proven free,
/// not sampled. Intervals are covered until the whole segment is, so no collision between
/// samples can be missed, whatever its size. A sample whose margin d_c - m_c falls below
/// `min_margin` stops the check (the segment is reported blocked), which also bounds the
/// number of queries near grazing contacts. The proof is as exact as the distances the
/// collision world reports (FCL's GJK tolerance is ~1e-6 m, well below the default min_margin).

#include <Eigen/Core>
#include <limits>
#include <optional>

#include "multiarm/collision/collision_world.hpp"

namespace multiarm::planning::certification {

/// Options of certifySegment().
struct SegmentCertificationRequest {
  /// Distance robots of different arms must keep [m]; unset: the scene's safety_distance.
  std::optional<double> safety_distance;
  /// Extra clearance every robot point must keep because the real motion may deviate from the
  /// straight segment by up to this much at any point [m] (e.g. a sampled curve's chord error):
  /// robot pairs and same-robot pairs keep 2·padding more, robot–obstacle pairs padding more.
  double padding = 0.0;
  /// Margin d_c - m_c below which a sample counts as blocked [m], > 0. It absorbs the
  /// distance solver's round-off and keeps the step count finite near grazing contacts.
  double min_margin = 1e-5;
  /// Distance queries after which the check gives up, reporting Unresolved (treat as blocked).
  int max_distance_queries = 100000;
  /// false: check qb's validity, then cover the segment middle-first, each part of the
  /// distances on its own (see certifySegment(); fewest queries, finds blocking samples early).
  /// true: step from qa towards qb with all distances at once, so `last_free` is the furthest
  /// point reached from qa (what OMPL's checkMotion with lastValid needs).
  bool from_start = false;
};

enum class SegmentStatus {
  Free,        ///< every point of the segment is proven to keep all distances above their limits
  Blocked,     ///< some sample's margin fell below min_margin (a collision or a near-violation)
  Unresolved,  ///< max_distance_queries reached before the segment was covered
};

/// "free", "blocked", "unresolved".
const char* toString(SegmentStatus status);

/// Result of certifySegment().
struct SegmentCertificationResult {
  SegmentStatus status = SegmentStatus::Free;
  /// CollisionWorld::distance calls made. Middle-first, each asks for one part's pairs only
  /// (one robot pair, or one robot's obstacle or self pairs; see certifySegment()).
  int distance_queries = 0;
  int validity_checks = 0;  ///< CollisionWorld::collide calls made (middle-first: the end's check)
  /// from_start: the last sample s in [0, 1] with a margin >= min_margin before the check stopped
  /// (1 when Free; [0, last_free] is proven free up to that sample). Middle-first: 1 when Free, 0 otherwise.
  double last_free = 1.0;
  /// Parameter s in [0, 1] of the sample that stopped the check, -1 when Free.
  double blocked_at = -1.0;
  /// Smallest distances measured at the samples [m] (lower bounds where a query was capped).
  double min_robot_distance = std::numeric_limits<double>::infinity();
  double min_self_distance = std::numeric_limits<double>::infinity();
  double min_obstacle_distance = std::numeric_limits<double>::infinity();
  bool free() const { return status == SegmentStatus::Free; }
};

/// Checks a request's fields. @throws multiarm::Error naming the field and its value
/// (min_margin <= 0, padding < 0, a negative safety distance, max_distance_queries < 1, non-finite values).
void checkRequest(const SegmentCertificationRequest& request);

/// Certifies the straight segment q(s) = qa + s (qb - qa), s ∈ [0, 1] (composite vectors of
/// world.scene()). Its samples are not otherwise required to be within the joint limits.
///
/// Middle-first (the default), the distances split into parts, each with its own bound from
/// motionBound(): every pair of robots (robot_pair_relative), and per robot its obstacle
/// distance (robot[r]) and its self distance (self[r]). Each part covers [0, 1] with its own
/// certified intervals, asking the world only for its pairs (kind flags and robot mask) with
/// its own cap; the parts take turns, query by query. A part that moves little (the self
/// distances of a Cartesian arm, a robot standing still) is done after one or two queries
/// while the others go on. Before any distance, a validity check of qb (CollisionWorld::collide,
/// contact and, where the request's safety distance is at least the scene's, the safety
/// distance) rejects a segment ending in a violation at once (blocked_at = 1). A Blocked
/// answer is always a real violation of a limit (or a margin below min_margin) at blocked_at.
/// @throws multiarm::Error on a wrong vector size or a bad request (see checkRequest).
SegmentCertificationResult certifySegment(collision::CollisionWorld& world, const Eigen::Ref<const Eigen::VectorXd>& qa,
                                          const Eigen::Ref<const Eigen::VectorXd>& qb,
                                          const SegmentCertificationRequest& request = {});

}  // namespace multiarm::planning::certification
