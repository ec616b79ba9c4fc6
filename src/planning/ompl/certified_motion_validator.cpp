#include "multiarm/planning/ompl/certified_motion_validator.hpp"

#include <ompl/base/SpaceInformation.h>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::ompl {

CertifiedMotionValidator::CertifiedMotionValidator(const ::ompl::base::SpaceInformationPtr& si,
                                                   const collision::CollisionWorld& world,
                                                   const certification::SegmentCertificationRequest& request)
    : ::ompl::base::MotionValidator(si), request_(request), world_(world) {
  space_ = si ? dynamic_cast<const CompositeSpace*>(si->getStateSpace().get()) : nullptr;
  if (space_ == nullptr) throw Error("CertifiedMotionValidator: the state space is not a multiarm CompositeSpace");
  if (space_->dof() != world.scene().totalDof()) {
    throw Error("CertifiedMotionValidator: the composite space has " + std::to_string(space_->dof()) +
                " joints, scene '" + world.scene().name() + "' has " + std::to_string(world.scene().totalDof()));
  }
  certification::checkRequest(request_);  // once here rather than on the first motion
}

certification::SegmentCertificationResult CertifiedMotionValidator::certify(const Eigen::Ref<const Eigen::VectorXd>& qa,
                                                                            const Eigen::Ref<const Eigen::VectorXd>& qb,
                                                                            bool from_start) const {
  certification::SegmentCertificationRequest request = request_;
  request.from_start = from_start;
  std::lock_guard<std::mutex> lock(mutex_);
  certification::SegmentCertificationResult r = certification::certifySegment(world_, qa, qb, request);
  queries_.fetch_add(static_cast<std::uint64_t>(r.distance_queries), std::memory_order_relaxed);
  return r;
}

bool CertifiedMotionValidator::checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const {
  const bool ok = si_->satisfiesBounds(s2) && certify(space_->view(s1), space_->view(s2)).free();
  if (ok) {
    ++valid_;
  } else {
    ++invalid_;
  }
  return ok;
}

bool CertifiedMotionValidator::checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                                           std::pair<::ompl::base::State*, double>& lastValid) const {
  const certification::SegmentCertificationResult r = certify(space_->view(s1), space_->view(s2), true);
  // The segment of two in-bound states stays in bounds (the bounds are a box); an
  // out-of-bounds s2 is invalid, the certified part before it is still reported.
  const bool ok = r.free() && si_->satisfiesBounds(s2);
  if (ok) {
    ++valid_;
    return true;
  }
  ++invalid_;
  const double last = r.free() ? 0.0 : r.last_free;
  if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, last, lastValid.first);
  lastValid.second = last;
  return false;
}

}  // namespace multiarm::planning::ompl
