// The CLI11 front end: --help of every sub-command (exit 0, options with defaults and units),
// --opt=value, a repeated option (one line, exit 2), --version, `--out -` to standard output.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

using multiarm::test::lineCount;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

const std::string kScene = sourcePath("environments/sand_pool.yaml");
const std::string kGantry = sourcePath("environments/robots/gantry.urdf");

TEST(CliOptions, EverySubcommandHasHelpWithDefaultsAndUnits) {
  // Each sub-command, and an option its help must show (with its default or unit).
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"plan",
       {"--time-limit FLOAT=5", "[s]", "--profile TEXT=spline", "--strategy TEXT=auto", "--seed INT=1",
        "--dt FLOAT=0.01", "--out"}},
      {"bench", {"--runs INT=5", "--time-limit FLOAT=5", "--out", "--suite"}},
      {"kinematics", {"--urdf", "--q", "[m or rad]"}},
      {"check", {"--trajectory", "--problem"}},
      {"view", {"--port INT=8000", "--export"}},
      {"profile", {"--type", "--dt FLOAT=0.01", "--scaling TEXT=uniform", "[s]"}},
  };
  for (const auto& [command, needles] : cases) {
    SCOPED_TRACE(command);
    const auto r = runCli(command + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("Usage: multiarm " + command), std::string::npos) << r.out;
    for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << n << "\n" << r.out;
  }
  const auto top = runCli("--help");
  EXPECT_EQ(top.exit_code, 0);
  for (const char* c : {"plan", "bench", "kinematics", "check", "view", "profile"}) {
    EXPECT_NE(top.out.find(c), std::string::npos) << top.out;
  }
}

TEST(CliOptions, VersionPrintsTheProjectVersion) {
  const auto r = runCli("--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("multiarm ", 0), 0u) << r.out;
  EXPECT_EQ(lineCount(r.out), 1) << r.out;
}

TEST(CliOptions, EqualsFormMatchesTheSpacedForm) {
  const auto spaced = runCli("kinematics --urdf " + kGantry + " --q 1,2,0.5,0,0,0 --tip wrist");
  const auto equals = runCli("kinematics --urdf=" + kGantry + " --q=1,2,0.5,0,0,0 --tip=wrist");
  ASSERT_EQ(spaced.exit_code, 0) << spaced.err;
  ASSERT_EQ(equals.exit_code, 0) << equals.err;
  EXPECT_EQ(spaced.out, equals.out);
  // A negative first value needs no `=`.
  const auto negative = runCli("profile --type 434 --knots=-1,0,1,2 --durations 1,1,1 --dt=0.5");
  ASSERT_EQ(negative.exit_code, 0) << negative.err;
  EXPECT_EQ(nlohmann::json::parse(negative.out)["samples"][0]["position"].get<double>(), -1.0);
  const auto plan =
      runCli("plan " + kScene + " --problem=head_on --strategy=time-adjust --seed=3 --write-unsolved --out=-");
  EXPECT_EQ(plan.exit_code, 1) << plan.err;  // no_solution: head-on cannot be solved by timing alone
  EXPECT_EQ(nlohmann::json::parse(plan.out)["problem"], "head_on");
}

TEST(CliOptions, RepeatedOptionIsOneLineExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plan " + kScene + " --problem acute --problem obtuse", "--problem"},
      {"plan " + kScene + " --seed 1 --seed=2", "--seed"},
      {"check " + kScene + " --problem head_on --problem crossing", "--problem"},
      {"kinematics --urdf " + kGantry + " --q 0,0,0,0,0,0 --q 1,0,0,0,0,0", "--q"},
      {"profile --type 434 --type 353 --knots 0,1,2,3 --durations 1,1,1", "--type"},
      {"bench " + kScene + " --out /tmp/a --out /tmp/b", "--out"},
      {"view " + kScene + " --port 1 --port 2", "--port"},
  };
  for (const auto& [args, option] : cases) {
    SCOPED_TRACE(args);
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("once"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(CliOptions, OutDashWritesTheJsonToStandardOutputAndTheSummaryToStderr) {
  const auto r = runCli("plan " + kScene + " --out -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // stdout is the JSON alone
  EXPECT_EQ(j["problem"], "crossing");
  EXPECT_EQ(j["status"], "solved");
  EXPECT_NE(r.err.find("makespan"), std::string::npos) << r.err;
  const auto csv = runCli("plan " + kScene + " --csv -");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("t,transmitter/x_axis,", 0), 0u) << csv.out.substr(0, 80);
  const auto both = runCli("plan " + kScene + " --out - --csv -");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(lineCount(both.err), 1) << both.err;
}

TEST(CliOptions, UnknownOrMissingCommandIsOneLineExitTwo) {
  for (const std::string args : {"", "nope", "--bogus"}) {
    SCOPED_TRACE(args);
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
  }
  EXPECT_NE(runCli("nope").err.find("'nope'"), std::string::npos);
}

}  // namespace
