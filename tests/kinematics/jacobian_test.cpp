#include <gtest/gtest.h>

#include <random>

#include "kinematics_test_util.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "multiarm/kinematics/soa_operators.hpp"
#include "support/test_support.hpp"

namespace multiarm::kinematics {
namespace {

using multiarm::test::matrixNear;
using multiarm::test::sourcePath;

class JacobianFiniteDifference : public ::testing::TestWithParam<const char*> {};

// J against central differences of FK at 200 seeded random configurations inside the limits,
// and the fast path against the explicit σ_t φ H.
TEST_P(JacobianFiniteDifference, MatchesFiniteDifferencesAndOperators) {
  const Chain chain = Chain::fromUrdfFile(sourcePath(GetParam()));
  std::mt19937 rng(20261213);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(chain, rng);
    const Jacobian j = jacobian(chain, q);
    ASSERT_TRUE(matrixNear(j, test::finiteDifferenceJacobian(chain, q), 1e-6)) << "trial " << trial;
    ASSERT_TRUE(matrixNear(j, jacobianFromOperators(soaOperators(chain, q)), 1e-12)) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, JacobianFiniteDifference,
                         ::testing::Values("environments/robots/gantry.urdf", "environments/robots/thesis_robot1.urdf",
                                           "environments/robots/thesis_robot2.urdf"));

}  // namespace
}  // namespace multiarm::kinematics
