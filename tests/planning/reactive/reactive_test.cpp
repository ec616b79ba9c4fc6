// The thesis's reactive rule (sec. 5.4) as a baseline: what it reports must match an
// independent dense check of its trajectory (solved or not, and when it first fails).
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/reactive/reactive.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mt = multiarm::trajectory;

namespace {

using multiarm::test::sandPool;

mp::PlanOptions reactiveOptions() {
  mp::PlanOptions o;
  o.strategy = mp::Strategy::Reactive;
  return o;
}

}  // namespace

TEST(Reactive, CrossingReportMatchesDenseCheck) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& problem = scene.problem("crossing");
  const mp::ReactiveResult r = mp::reactiveDeviation(scene, problem, reactiveOptions());
  // The rule fired: the undisturbed crossing breaks the safety distance.
  ASSERT_FALSE(r.deviations.empty());
  EXPECT_LT(r.min_distance_m, scene.safetyDistance());
  // Robot 1 keeps its reference; robot 2 starts and ends where the problem says.
  const auto reference = mp::profiledTrajectories(scene, problem, mt::ProfileType::FourThreeFour);
  for (double t = 0.0; t <= reference[0].endTime(); t += 0.25) {
    EXPECT_TRUE(multiarm::test::matrixNear(r.trajectories[0].evaluate(t).positions, reference[0].evaluate(t).positions, 0.0));
  }
  EXPECT_TRUE(multiarm::test::matrixNear(r.trajectories[1].evaluate(0.0).positions, problem.arms[1].start, 1e-12));
  EXPECT_TRUE(multiarm::test::matrixNear(r.trajectories[1].evaluate(1e9).positions, problem.arms[1].goal, 1e-9));
  // Before the first deviation robot 2 is on its reference exactly.
  for (double t = 0.0; t < r.deviations.front().first; t += 0.1) {
    EXPECT_TRUE(multiarm::test::matrixNear(r.trajectories[1].evaluate(t).positions, reference[1].evaluate(t).positions, 1e-12));
  }

  const multiarm::test::DenseCheck dense = multiarm::test::denseCheck(scene, r.trajectories);
  EXPECT_EQ(r.certification.certified, dense.clean()) << dense.what << " at " << dense.first_violation << "; certifier: "
                                                      << r.certification.violation;
  EXPECT_EQ(r.certification.collision_free, dense.first_geometric < 0.0)
      << dense.what << "; certifier: " << r.certification.violation;
  if (!r.certification.collision_free && r.certification.within_limits && dense.first_geometric >= 0.0) {
    // The certifier stops at (or a hair before) the first violation; the 1 ms scan finds it within a step after.
    EXPECT_LE(r.certification.first_violation_time_s, dense.first_geometric + 1e-9);
    EXPECT_LE(dense.first_geometric - r.certification.first_violation_time_s, 2e-3)
        << "certifier " << r.certification.first_violation_time_s << " s, dense " << dense.first_geometric << " s";
  }

  // The facade reports the same verdict, not hidden: Failed with the time, or Solved.
  const mp::PlanResult plan = mp::plan(scene, problem, reactiveOptions());
  EXPECT_EQ(plan.solved(), r.certification.certified);
  EXPECT_EQ(plan.report.certified, r.certification.certified);
  if (!plan.solved()) {
    EXPECT_EQ(plan.status, mp::PlanStatus::Failed);
    EXPECT_NE(plan.reason.find("t = "), std::string::npos) << plan.reason;
    EXPECT_TRUE(plan.trajectories.empty());
  }
}

TEST(Reactive, TrajectoryIsC2) {
  // The deviation is a triple integrator held per control period plus a settling quintic, so
  // the commanded trajectory has continuous positions, velocities and accelerations.
  const ms::Scene& scene = sandPool();
  const mp::ReactiveResult r = mp::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions());
  EXPECT_TRUE(r.certification.continuous) << r.certification.violation;
  const mt::JointTrajectory& t = r.trajectories[1];
  for (size_t k = 1; k + 1 < t.knots().size(); ++k) {
    const double tk = t.knots()[k];
    for (int j = 0; j < t.dof(); ++j) {
      const auto& p = t.joint(j);
      const int s = p.segmentIndex(tk) - 1;  // the segment ending at tk
      if (s < 0) continue;
      const Eigen::VectorXd& c = p.coefficients(s);
      const double h = tk - p.segmentStart(s);
      EXPECT_NEAR(mt::poly::evaluate(c, h), p.position(tk), 1e-9);
      EXPECT_NEAR(mt::poly::evaluate(mt::poly::derivative(c, 1), h), p.velocity(tk), 1e-8);
      EXPECT_NEAR(mt::poly::evaluate(mt::poly::derivative(c, 2), h), p.acceleration(tk), 1e-7);
    }
  }
}

TEST(Reactive, BadOptionsAreErrors) {
  const ms::Scene& scene = sandPool();
  mp::ReactiveOptions bad;
  bad.reacting_robot = 2;
  EXPECT_THROW(mp::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions(), bad), multiarm::Error);
  bad = {};
  bad.control_period_s = 0.0;
  EXPECT_THROW(mp::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions(), bad), multiarm::Error);
}
