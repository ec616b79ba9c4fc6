#include "multiarm/planning/ompl/space_information.hpp"

#include <ompl/base/DiscreteMotionValidator.h>

#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"

namespace multiarm::planning::ompl {

const char* toString(MotionValidation kind) {
  switch (kind) {
    case MotionValidation::Certified:
      return "certified";
    case MotionValidation::Discrete:
      return "discrete";
  }
  return "unknown";
}

MotionValidation parseMotionValidation(const std::string& text, const std::string& what) {
  if (text == "certified") return MotionValidation::Certified;
  if (text == "discrete") return MotionValidation::Discrete;
  throw Error(what + ": unknown motion validation '" + text + "' (expected certified or discrete)");
}

::ompl::base::SpaceInformationPtr makeSpaceInformation(const collision::CollisionWorld& world,
                                                       const SpaceInformationOptions& options) {
  if (!(options.discrete_resolution > 0.0 && options.discrete_resolution <= 1.0)) {
    throw Error("space information: discrete_resolution must be in (0, 1], got " +
                formatValue(options.discrete_resolution));
  }
  auto space = CompositeSpace::fromScene(world.scene());
  auto si = std::make_shared<::ompl::base::SpaceInformation>(space);
  ValidityOptions validity;
  validity.safety_distance = options.safety_distance;
  si->setStateValidityChecker(std::make_shared<CompositeValidityChecker>(si, world, validity));
  si->setStateValidityCheckingResolution(options.discrete_resolution);
  if (options.motion_validation == MotionValidation::Certified) {
    certification::SegmentCertificationRequest request = options.certified;
    request.safety_distance = options.safety_distance;
    si->setMotionValidator(std::make_shared<CertifiedMotionValidator>(si, world, request));
  } else {
    si->setMotionValidator(std::make_shared<::ompl::base::DiscreteMotionValidator>(si));
  }
  si->setup();
  return si;
}

::ompl::base::SpaceInformationPtr makeSpaceInformation(const scene::Scene& scene,
                                                       const SpaceInformationOptions& options) {
  return makeSpaceInformation(collision::CollisionWorld(scene), options);
}

const CompositeSpace& compositeSpace(const ::ompl::base::SpaceInformation& si) {
  const auto* space = dynamic_cast<const CompositeSpace*>(si.getStateSpace().get());
  if (space == nullptr) throw Error("space information: its state space is not a multiarm CompositeSpace");
  return *space;
}

}  // namespace multiarm::planning::ompl
