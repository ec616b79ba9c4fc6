// The thesis profiles through lift-off and set-down (sec. 3.2, fig. 3.1) on the shipped lift-off
// problems: where a profile is feasible it is the motion (it passes through the knots without
// stopping), and where it is not, the plan report says which robot fell back and why.
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/plan.hpp"
#include "planning/dense_check.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace {

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mt = multiarm::trajectory;

const mt::ProfileType kThesisProfiles[] = {mt::ProfileType::FourThreeFour, mt::ProfileType::ThreeFiveThree,
                                           mt::ProfileType::FiveCubic, mt::ProfileType::CubicSpline};

/// Independent of countInteriorStops(): the longest stretch [s] (1 ms samples) strictly between
/// the first and the last moving sample during which every joint is slower than @p speed.
double longestInteriorRest(const mt::JointTrajectory& t, double speed = 1e-3) {
  constexpr double dt = 1e-3;
  std::vector<bool> moving;
  for (double s = t.startTime(); s <= t.endTime() + 1e-12; s += dt)
    moving.push_back(t.evaluate(s).velocities.cwiseAbs().maxCoeff() >= speed);
  const auto first = std::find(moving.begin(), moving.end(), true);
  const auto last = std::find(moving.rbegin(), moving.rend(), true).base();
  double longest = 0.0, run = 0.0;
  for (auto it = first; it < last; ++it) {
    run = *it ? 0.0 : run + dt;
    longest = std::max(longest, run);
  }
  return longest;
}

/// Smallest distance (1 ms samples) of @p t to the joint vector @p knot, and the speed there.
std::pair<double, double> closestApproach(const mt::JointTrajectory& t, const Eigen::VectorXd& knot) {
  double best = 1e9, speed = 0.0;
  for (double s = t.startTime(); s <= t.endTime() + 1e-12; s += 1e-3) {
    const mt::JointState q = t.evaluate(s);
    const double d = (q.positions - knot).cwiseAbs().maxCoeff();
    if (d < best) best = d, speed = q.velocities.cwiseAbs().maxCoeff();
  }
  return {best, speed};
}

/// Plans @p problem with time adjustment and @p profile, and checks what every plan here must
/// satisfy: solved, certified, and clean under the independent dense check.
mp::types::PlanResult planAndCheck(const ms::Scene& scene, const std::string& problem, mt::ProfileType profile) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.profile = profile;
  const mp::types::PlanResult r = mp::plan(scene, problem, options);
  const std::string name = problem + " " + mt::profileTypeName(profile);
  EXPECT_TRUE(r.solved()) << name << ": " << r.reason;
  EXPECT_TRUE(r.report.certified) << name;
  if (r.solved()) {
    const multiarm::test::DenseCheck check = multiarm::test::denseCheck(scene, r.trajectories, 1e-3);
    EXPECT_TRUE(check.clean()) << name << ": " << check.what << " at t = " << check.first_violation;
  }
  return r;
}

/// Largest difference between two robots' trajectories over the longer one (10 ms samples).
double largestDifference(const mt::JointTrajectory& a, const mt::JointTrajectory& b) {
  double d = 0.0;
  const double end = std::max(a.endTime(), b.endTime());
  for (double s = 0.0; s <= end; s += 1e-2)
    d = std::max(d, (a.evaluate(s).positions - b.evaluate(s).positions).cwiseAbs().maxCoeff());
  return d;
}

/// @p t passes through @p task's lift-off and set-down knots, moving, and never rests on the way.
void expectPassesThroughItsKnots(const mt::JointTrajectory& t, const ms::ArmTask& task, const std::string& name) {
  for (const Eigen::VectorXd* knot : {&*task.lift_off, &*task.set_down}) {
    const auto [distance, speed] = closestApproach(t, *knot);
    EXPECT_LT(distance, 1e-3) << name;
    EXPECT_GT(speed, 0.01) << name << ": stops at a knot";
  }
  EXPECT_LT(longestInteriorRest(t), 0.01) << name;
}

/// Four different motions, not one fallback four times.
void expectAllDifferent(const std::vector<mt::JointTrajectory>& planned) {
  for (size_t a = 0; a < planned.size(); ++a)
    for (size_t b = a + 1; b < planned.size(); ++b)
      EXPECT_GT(largestDifference(planned[a], planned[b]), 1e-3) << a << " vs " << b;
}

TEST(LiftOffProfiles, CrossingReceiverPassesThroughItsKnotsWithEveryThesisProfile) {
  const ms::Scene& scene = multiarm::test::sandPool();
  const ms::Problem& problem = scene.problem("crossing");
  const int receiver = 1;
  ASSERT_EQ(scene.robots()[receiver].name, "receiver");
  const ms::ArmTask& task = problem.arms[receiver];
  ASSERT_TRUE(task.lift_off && task.set_down);

  std::vector<mt::JointTrajectory> planned;
  for (const mt::ProfileType profile : kThesisProfiles) {
    const std::string name = mt::profileTypeName(profile);
    const mp::types::PlanResult r = planAndCheck(scene, "crossing", profile);
    ASSERT_TRUE(r.solved()) << name;
    // Never silent: the transmitter's fallback (its knots are at its end stop) is named.
    EXPECT_EQ(r.report.profile_used, name + " (rest-at-knots for transmitter)");
    EXPECT_NE(r.report.profile_fallback_reason.find("transmitter: the " + name + " profile"), std::string::npos)
        << r.report.profile_fallback_reason;
    EXPECT_NE(r.report.profile_fallback_reason.find("z_axis reaches"), std::string::npos)
        << r.report.profile_fallback_reason;
    EXPECT_EQ(r.report.profile_fallback_reason.find("receiver"), std::string::npos) << r.report.profile_fallback_reason;

    // The receiver passes through lift-off and set-down, moving, and never rests on the way.
    const mt::JointTrajectory& t = r.trajectories[receiver];
    expectPassesThroughItsKnots(t, task, "receiver " + name);
    EXPECT_EQ(r.report.interior_stops[receiver], 0) << name;
    // The transmitter really rests at its knots (the fallback is what the report says it is).
    EXPECT_GT(longestInteriorRest(r.trajectories[0]), 0.0) << name;
    planned.push_back(t);
  }
  // The 4-3-4 and the spline (from rest to rest through two free points) are the closest pair:
  // 8.5 mm apart at most.
  expectAllDifferent(planned);
}

TEST(LiftOffProfiles, TransferUnloaderPassesThroughItsKnotsWithEveryThesisProfile) {
  const ms::Scene& scene = multiarm::test::portalCell();
  const ms::Problem& problem = scene.problem("transfer");
  const int unloader = 1;
  ASSERT_EQ(scene.robots()[unloader].name, "unloader");
  const ms::ArmTask& task = problem.arms[unloader];
  std::vector<mt::JointTrajectory> planned;
  for (const mt::ProfileType profile : kThesisProfiles) {
    const std::string name = mt::profileTypeName(profile);
    const mp::types::PlanResult r = planAndCheck(scene, "transfer", profile);
    ASSERT_TRUE(r.solved()) << name;
    // The loader's profiled path runs into the press: replanned there, and said so.
    EXPECT_EQ(r.report.profile_used, name + " (static detour for loader)");
    EXPECT_TRUE(r.report.profile_fallback_reason.empty()) << r.report.profile_fallback_reason;
    const mt::JointTrajectory& t = r.trajectories[unloader];
    expectPassesThroughItsKnots(t, task, "unloader " + name);
    planned.push_back(t);
  }
  expectAllDifferent(planned);
}

TEST(LiftOffProfiles, FallbackReasonNamesTheJointTheValueAndTheLimits) {
  // The transmitter's knots sit on its upper end stop (z = 0): any profile through them with a
  // knot velocity swings past it.
  const ms::Scene& scene = multiarm::test::sandPool();
  std::string why;
  const mt::JointTrajectory t =
      mp::fixed_paths::profiledTrajectory(scene, scene.problem("crossing"), 0, mt::ProfileType::FourThreeFour, &why);
  EXPECT_NE(why.find("the 434 profile through 4 knots: z_axis reaches -1.18"), std::string::npos) << why;
  EXPECT_NE(why.find("outside its limits [0, 1]"), std::string::npos) << why;
  // The fallback rests at the knots: within the limits everywhere.
  const multiarm::test::DenseCheck check = multiarm::test::denseCheck(scene.withRobots({0}), {t}, 1e-2);
  EXPECT_FALSE(check.limits) << check.what;
  // The receiver's knots leave room for every profile's swing: no reason.
  for (const mt::ProfileType profile : kThesisProfiles) {
    mp::fixed_paths::profiledTrajectory(scene, scene.problem("crossing"), 1, profile, &why);
    EXPECT_TRUE(why.empty()) << mt::profileTypeName(profile) << ": " << why;
  }
  // Two knots: a clamped spline from rest to rest starts with an acceleration; said so.
  mp::fixed_paths::profiledTrajectory(scene, scene.problem("head_on"), 0, mt::ProfileType::CubicSpline, &why);
  EXPECT_NE(why.find("starts with an acceleration"), std::string::npos) << why;
}

}  // namespace
