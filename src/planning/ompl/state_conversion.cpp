#include "multiarm/planning/ompl/state_conversion.hpp"

#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::ompl {

Eigen::VectorXd stateVector(const ::ompl::base::StateSpace& space, const ::ompl::base::State* state) {
  const unsigned int n = space.getValueLocations().size();
  Eigen::VectorXd q(n);
  for (unsigned int i = 0; i < n; ++i) q[i] = *space.getValueAddressAtIndex(state, i);
  return q;
}

void setStateVector(const ::ompl::base::StateSpace& space, ::ompl::base::State* state,
                    const Eigen::Ref<const Eigen::VectorXd>& q) {
  const auto n = static_cast<Eigen::Index>(space.getValueLocations().size());
  if (q.size() != n)
    throw Error("OMPL state: a joint vector of " + std::to_string(q.size()) + " values for a space of " +
                std::to_string(n));
  for (Eigen::Index i = 0; i < n; ++i) *space.getValueAddressAtIndex(state, static_cast<unsigned int>(i)) = q[i];
}

::ompl::base::ScopedState<> makeState(const ::ompl::base::SpaceInformationPtr& si,
                                      const Eigen::Ref<const Eigen::VectorXd>& q) {
  ::ompl::base::ScopedState<> s(si);
  setStateVector(*si->getStateSpace(), s.get(), q);
  return s;
}

}  // namespace multiarm::planning::ompl
