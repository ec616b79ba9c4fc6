// The exact trajectory in the plan JSON (issue #19, defect 20): planToJson writes each robot's
// piecewise polynomial, readPlanJson reads it back bit for bit, and verifyExactTrajectories
// certifies it — so a plan written at a coarse --dt (0.2 s) checks as `plan` certified it, for
// every strategy and profile. Sample-only files (written before) still read and check on their
// samples; malformed polynomials are bad input naming the key path.
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "multiarm/core/error.hpp"
#include "multiarm/io/plan_file.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/planning/certification/verify_exact.hpp"
#include "multiarm/planning/plan.hpp"
#include "planning/dense_check.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace {

using nlohmann::json;
namespace io = multiarm::io;
namespace mp = multiarm::planning;
namespace tr = multiarm::trajectory;
using multiarm::test::sandPool;

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("exact_" + std::to_string(::getpid()) + "_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

// The reactive baseline solves only san_diego on this rig; the others solve crossing.
std::string problemFor(mp::types::Strategy s) { return s == mp::types::Strategy::Reactive ? "san_diego" : "crossing"; }

mp::types::PlanResult planned(mp::types::Strategy strategy, tr::ProfileType profile) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  mp::types::PlanOptions options;
  options.strategy = strategy;
  options.profile = profile;
  return mp::plan(sandPool(), problemFor(strategy), options);
}

class ExactRoundTrip : public ::testing::TestWithParam<std::tuple<mp::types::Strategy, tr::ProfileType>> {};

TEST_P(ExactRoundTrip, ACoarsePlanReadsBackBitForBitAndChecksAsPlanned) {
  const auto [strategy, profile] = GetParam();
  const mp::types::PlanResult plan = planned(strategy, profile);
  ASSERT_TRUE(plan.solved()) << plan.reason;
  const std::string file = writeTemp(mp::types::strategyName(strategy) + "_" + tr::profileTypeName(profile) + ".json",
                                     io::planToJson(plan, sandPool(), 0.2).dump());
  const io::PlanFile read = io::readPlanJson(file, sandPool());
  ASSERT_EQ(read.exact.size(), plan.trajectories.size());
  for (std::size_t r = 0; r < plan.trajectories.size(); ++r) {
    const tr::JointTrajectory& a = plan.trajectories[r];
    const tr::JointTrajectory& b = read.exact[r];
    ASSERT_EQ(a.knots(), b.knots());
    ASSERT_EQ(a.dof(), b.dof());
    for (int j = 0; j < a.dof(); ++j)
      for (int s = 0; s < a.segmentCount(); ++s)
        ASSERT_TRUE(a.joint(j).coefficients(s) == b.joint(j).coefficients(s)) << "robot " << r << " joint " << j;
  }
  mp::certification::VerificationSettings settings;
  settings.problem = read.problem;
  const mp::certification::TrajectoryVerification v = mp::certification::verifyExactTrajectories(
      sandPool(), read.exact, settings, read.profile == "time-optimal", &read.trajectories);
  EXPECT_TRUE(v.ok) << (v.collision.first ? v.collision.first->what : "") << " "
                    << (v.continuity.first ? v.continuity.first->what : "");
  EXPECT_TRUE(v.samples_checked && v.samples_match.ok());
  EXPECT_EQ(v.jerk_checked, profile == tr::ProfileType::TimeOptimal || plan.profile == "time-optimal");
  // The certificate's claim, checked independently on what was read back.
  const multiarm::test::DenseCheck d = multiarm::test::denseCheck(sandPool(), read.exact, 2e-3);
  EXPECT_TRUE(d.clean()) << d.what;
  std::filesystem::remove(file);
}

std::string comboName(const ::testing::TestParamInfo<std::tuple<mp::types::Strategy, tr::ProfileType>>& info) {
  std::string name =
      mp::types::strategyName(std::get<0>(info.param)) + "_" + tr::profileTypeName(std::get<1>(info.param));
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(
    StrategiesAndProfiles, ExactRoundTrip,
    ::testing::Combine(::testing::Values(mp::types::Strategy::TimeAdjustment, mp::types::Strategy::PathModification,
                                         mp::types::Strategy::Auto),
                       ::testing::Values(tr::ProfileType::FourThreeFour, tr::ProfileType::ThreeFiveThree,
                                         tr::ProfileType::FiveCubic, tr::ProfileType::CubicSpline,
                                         tr::ProfileType::TimeOptimal)),
    comboName);
// The reactive baseline's time-optimal deviation fails its own certification on every shipped
// problem (a velocity far past the limit at t = 0): there is no solved plan to round-trip.
INSTANTIATE_TEST_SUITE_P(
    ReactiveAndProfiles, ExactRoundTrip,
    ::testing::Combine(::testing::Values(mp::types::Strategy::Reactive),
                       ::testing::Values(tr::ProfileType::FourThreeFour, tr::ProfileType::ThreeFiveThree,
                                         tr::ProfileType::FiveCubic, tr::ProfileType::CubicSpline)),
    comboName);

// One plan shared by the tests below (time adjustment, spline, crossing).
const json& crossingJson() {
  static const json j =
      io::planToJson(planned(mp::types::Strategy::TimeAdjustment, tr::ProfileType::CubicSpline), sandPool(), 0.2);
  return j;
}

std::string readError(const json& j, const std::string& name) {
  try {
    io::readPlanJson(writeTemp(name, j.dump()), sandPool());
  } catch (const multiarm::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ExactTrajectory, SampleOnlyFilesStillReadAndCheckOnTheirSamples) {
  json j = crossingJson();
  for (json& r : j["robots"]) r.erase("piecewise_polynomial");
  const io::PlanFile read = io::readPlanJson(writeTemp("old.json", j.dump()), sandPool());
  EXPECT_TRUE(read.exact.empty());
  ASSERT_EQ(read.trajectories.size(), 2u);
  EXPECT_FALSE(read.trajectories[0].t.empty());
}

TEST(ExactTrajectory, AnEditedCoefficientIsCaughtBySamplesMatch) {
  json j = crossingJson();
  double& c = j["robots"][0]["piecewise_polynomial"]["coefficients"][0][1][0].get_ref<double&>();
  c += 0.01;  // the x axis 1 cm off over the second segment
  const io::PlanFile read = io::readPlanJson(writeTemp("edited.json", j.dump()), sandPool());
  const mp::certification::TrajectoryVerification v =
      mp::certification::verifyExactTrajectories(sandPool(), read.exact, {}, false, &read.trajectories);
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(v.samples_match.ok());
  EXPECT_FALSE(v.continuity.ok());  // and the polynomial now jumps at its knots
}

TEST(ExactTrajectory, MalformedPolynomialsNameTheKeyPath) {
  {
    json j = crossingJson();
    auto& knots = j["robots"][1]["piecewise_polynomial"]["knots"];
    knots[2] = knots[1];
    EXPECT_NE(readError(j, "knots.json").find("robots[1].piecewise_polynomial.knots[2]"), std::string::npos)
        << readError(j, "knots.json");
  }
  {
    json j = crossingJson();
    j["robots"][0]["piecewise_polynomial"]["knots"][1] = 1e308;
    EXPECT_NE(readError(j, "horizon.json").find("beyond the motion horizon"), std::string::npos);
  }
  {
    json j = crossingJson();
    j["robots"][0]["piecewise_polynomial"]["coefficients"][3].erase(0);
    EXPECT_NE(readError(j, "segments.json").find("robots[0].piecewise_polynomial.coefficients[3]"), std::string::npos);
  }
  {
    json j = crossingJson();
    j["robots"][0]["piecewise_polynomial"]["coefficients"][0][0] = json::array();
    EXPECT_NE(readError(j, "empty.json").find("coefficients[0][0]"), std::string::npos);
    j["robots"][0]["piecewise_polynomial"]["coefficients"][0][0] = std::vector<double>(65, 0.0);
    EXPECT_NE(readError(j, "degree.json").find("expected 1 to 64 coefficients"), std::string::npos);
  }
  {
    json j = crossingJson();
    j["robots"][0]["piecewise_polynomial"]["coefficients"][0][0][0] = "x";
    EXPECT_NE(readError(j, "string.json").find("coefficients[0][0][0]: expected a number"), std::string::npos);
  }
  {
    json j = crossingJson();
    j["robots"][1].erase("piecewise_polynomial");
    EXPECT_NE(readError(j, "partial.json").find("robot 'receiver' has no piecewise_polynomial"), std::string::npos);
  }
}

}  // namespace
