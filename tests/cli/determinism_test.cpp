// Issue #19, defect 19: same seed, same plan for the planners that stop at their first solution
// (docs/planning.md says why PRM and the anytime planners cannot promise it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

using multiarm::test::runCli;
using multiarm::test::sourcePath;

class SameSeedSamePlan : public ::testing::TestWithParam<const char*> {};

TEST_P(SameSeedSamePlan, OnHeadOnWithPathModification) {
  const std::string args = "plan " + sourcePath("environments/sand_pool.yaml") +
                           " --problem head_on --strategy path-modify --seed 7 --dt 0.1 --out - --planner " +
                           GetParam();
  nlohmann::json first;
  for (int run = 0; run < 3; ++run) {
    const auto r = runCli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json robots = nlohmann::json::parse(r.out)["robots"];
    if (run == 0) {
      first = robots;
      ASSERT_FALSE(first.empty());
    } else {
      EXPECT_EQ(robots, first) << GetParam() << " run " << run;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FirstSolutionPlanners, SameSeedSamePlan,
                         ::testing::Values("RRTConnect", "LazyPRM", "KPIECE1"));

}  // namespace
