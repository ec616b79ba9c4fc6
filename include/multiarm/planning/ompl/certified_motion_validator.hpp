#pragma once
/// @file
/// OMPL motion validator that certifies every segment by distance stepping (certified_segment.hpp):
/// a segment it accepts is proven to keep every distance above its limit at every point, not
/// only at samples. Compare OMPL's ompl::base::DiscreteMotionValidator, which checks states
/// every `resolution × maximum extent` along the segment and misses obstacles thinner than that.

#include <ompl/base/MotionValidator.h>

#include <atomic>
#include <cstdint>
#include <mutex>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"

namespace multiarm::planning::ompl {

/// Certified motion validator of the composite space. Owns a copy of the collision world;
/// calls from several threads are serialized. The scene of the world must outlive it.
class CertifiedMotionValidator : public ::ompl::base::MotionValidator {
 public:
  /// @p si's state space must be a CompositeSpace of @p world's scene.
  /// @throws multiarm::Error when it is not, or on a bad request (see certifySegment).
  CertifiedMotionValidator(const ::ompl::base::SpaceInformationPtr& si, const collision::CollisionWorld& world,
                           const certification::SegmentCertificationRequest& request = {});

  /// True when the segment s1→s2 is certified free and s2 is within the bounds (s1 is assumed valid).
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  /// Same, stepping from s1; on failure lastValid gets the last certified sample and its
  /// parameter in [0, 1] (0: s1 itself).
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;

  /// certifySegment() on composite vectors, with this validator's request and counters.
  certification::SegmentCertificationResult certify(const Eigen::Ref<const Eigen::VectorXd>& qa,
                                                    const Eigen::Ref<const Eigen::VectorXd>& qb,
                                                    bool from_start = false) const;

  const certification::SegmentCertificationRequest& request() const { return request_; }
  /// Distance queries made by all checks so far.
  std::uint64_t distanceQueries() const { return queries_.load(std::memory_order_relaxed); }
  void resetDistanceQueries() { queries_.store(0, std::memory_order_relaxed); }

 private:
  const CompositeSpace* space_;
  certification::SegmentCertificationRequest request_;
  mutable collision::CollisionWorld world_;
  mutable std::mutex mutex_;
  mutable std::atomic<std::uint64_t> queries_{0};
};

}  // namespace multiarm::planning::ompl
