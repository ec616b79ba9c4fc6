#pragma once
/// @file
/// The one conversion between an OMPL state and a composite joint vector, for any real-valued
/// OMPL space (the composite space, or a space a user's planner brings): through the space's
/// value locations, so it allocates nothing but the vector it returns.

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/State.h>
#include <ompl/base/StateSpace.h>

#include <Eigen/Core>

namespace multiarm::planning::ompl {

/// The values of @p state, in the space's value order (for the composite space: the composite
/// joint vector, robots in scene order) [m or rad].
Eigen::VectorXd stateVector(const ::ompl::base::StateSpace& space, const ::ompl::base::State* state);

/// Writes @p q into @p state. @throws multiarm::Error when q's size differs from the space's
/// number of values.
void setStateVector(const ::ompl::base::StateSpace& space, ::ompl::base::State* state,
                    const Eigen::Ref<const Eigen::VectorXd>& q);

/// A new state of @p si holding @p q. @throws multiarm::Error on a wrong size.
::ompl::base::ScopedState<> makeState(const ::ompl::base::SpaceInformationPtr& si,
                                      const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace multiarm::planning::ompl
