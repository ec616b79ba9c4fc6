// The hot path (forwardKinematics into a sized result + jacobian into a sized matrix) must not
// allocate. This binary interposes malloc (glibc's __libc_malloc does the work) and counts the
// calls made while the hot path runs; Eigen and the standard library both allocate through it.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <random>

#include "kinematics_test_util.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using multiarm::test::g_allocations;
using multiarm::test::g_counting;

namespace multiarm::kinematics {
namespace {

TEST(HotPath, ForwardKinematicsAndJacobianDoNotAllocate) {
  for (const char* file : {"environments/robots/gantry.urdf", "environments/robots/thesis_robot1.urdf"}) {
    const Chain chain = Chain::fromUrdfFile(multiarm::test::sourcePath(file));
    std::mt19937 rng(5);
    std::vector<Eigen::VectorXd> qs;
    for (int k = 0; k < 16; ++k) qs.push_back(test::randomConfiguration(chain, rng));
    ForwardKinematicsResult fk = makeForwardKinematicsResult(chain);
    Jacobian j(6, chain.dof());
    // The counter works: an allocating call is seen.
    g_allocations = 0;
    g_counting = true;
    const Jacobian allocated = jacobian(chain, qs[0]);
    g_counting = false;
    EXPECT_GT(g_allocations.load(), 0) << file;

    g_allocations = 0;
    g_counting = true;
    for (const auto& q : qs) {
      forwardKinematics(chain, q, fk);
      jacobian(chain, fk, j);
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << file;
    EXPECT_TRUE(multiarm::test::matrixNear(j, jacobian(chain, qs.back()), 0.0));
    EXPECT_EQ(allocated.cols(), chain.dof());
  }
}

}  // namespace
}  // namespace multiarm::kinematics
