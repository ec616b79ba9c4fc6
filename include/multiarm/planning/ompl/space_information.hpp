#pragma once
/// @file
/// An ompl::base::SpaceInformation for a scene, ready for any OMPL geometric planner: the
/// CompositeSpace of all arms, the CompositeValidityChecker and a motion validator of your
/// choice (certified, or OMPL's discrete one at a chosen resolution), set up.
///
///     auto si = multiarm::planning::makeSpaceInformation(scene);
///     ompl::geometric::SimpleSetup ss(si);   // or any planner: ompl::geometric::RRTConnect(si)
///     const auto& space = multiarm::planning::compositeSpace(*si);  // per-arm views

#include <ompl/base/SpaceInformation.h>

#include <optional>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"

namespace multiarm::planning::ompl {

enum class MotionValidation {
  Certified,  ///< CertifiedMotionValidator: every accepted segment is proven free
  Discrete,   ///< ompl::base::DiscreteMotionValidator at `discrete_resolution`
};

/// "certified", "discrete".
const char* toString(MotionValidation kind);
/// Inverse of toString(). @throws multiarm::Error naming @p what and the value.
MotionValidation parseMotionValidation(const std::string& text, const std::string& what = "motion_validation");

struct SpaceInformationOptions {
  MotionValidation motion_validation = MotionValidation::Certified;
  /// Discrete validator: state spacing as a fraction of the space's maximum extent
  /// (ompl::base::SpaceInformation::setStateValidityCheckingResolution), in (0, 1]. OMPL's default is 0.01.
  double discrete_resolution = 0.01;
  /// Distance links of different robots must keep [m]; unset: the scene's safety_distance.
  /// Used by the validity checker and by the certified validator alike.
  std::optional<double> safety_distance;
  /// The certified validator's settings (its safety_distance is replaced by the one above).
  certification::SegmentCertificationRequest certified;
};

/// Builds and sets up the space information of @p scene (which must outlive it).
/// @throws multiarm::Error on bad options (resolution outside (0, 1], negative safety distance)
///         or a robot without finite joint limits.
::ompl::base::SpaceInformationPtr makeSpaceInformation(const scene::Scene& scene,
                                                       const SpaceInformationOptions& options = {});

/// Same with an existing collision world of the scene (copied; saves building the FCL geometry).
::ompl::base::SpaceInformationPtr makeSpaceInformation(const collision::CollisionWorld& world,
                                                       const SpaceInformationOptions& options = {});

/// The CompositeSpace of a space information. @throws multiarm::Error when its space is not one.
const CompositeSpace& compositeSpace(const ::ompl::base::SpaceInformation& si);

}  // namespace multiarm::planning::ompl
