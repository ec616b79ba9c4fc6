// --threads on plan, survey and bench: the written plan and the benchmark's outcomes are the same
// for 1 and 2 threads; a bad count is one line naming the option, exit 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <set>
#include <sstream>

#include "support/test_support.hpp"

namespace {

using multiarm::test::lineCount;
using multiarm::test::readFile;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

TEST(ThreadsOption, PlanWritesTheSameTrajectoryForOneAndTwoThreads) {
  const std::string scene = sourcePath("environments/gantry_row_4.yaml");
  // A limit far above what the plan takes (the sanitizer build on a loaded machine ran out of the
  // default 5 s): the property is the thread count's, not the speed's.
  const auto one = runCli("plan " + scene + " --threads 1 --time-limit 300 --out -");
  const auto two = runCli("plan " + scene + " --threads 2 --time-limit 300 --out -");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
  EXPECT_EQ(a["robots"], b["robots"]);  // every sample of every robot, as written
  EXPECT_EQ(a["status"], b["status"]);
  EXPECT_EQ(a["report"]["collision_checks"], b["report"]["collision_checks"]);
  EXPECT_EQ(a["report"]["makespan_s"], b["report"]["makespan_s"]);
}

// Every strategy's runs side by side (path modification's OMPL repairs too: each plan() draws
// OMPL's random numbers only inside its own seed scope): the outcomes of 1, 2 and 4 threads are the
// same — every run's status and makespan, and every figure of the comparison but the timings (path
// length, clearance, jerk, stops, tilt: sensitive to any change of a repaired path). A time limit far
// above what the runs take: a run that reaches its limit (under the sanitizers, runs side by side)
// simplifies its repaired path less, and the outcome then depends on the clock.
TEST(ThreadsOption, BenchOutcomesDoNotDependOnTheThreadCount) {
  const std::string dir = ::testing::TempDir() + "threads_bench_";
  // Keeps every CSV cell but the columns named in @p timing.
  auto without = [](const std::string& csv, const std::set<int>& timing) {
    std::istringstream in(csv);
    std::string kept;
    for (std::string line; std::getline(in, line);) {
      std::istringstream cells(line);
      std::string cell;
      for (int c = 0; std::getline(cells, cell, ','); ++c)
        if (!timing.count(c)) kept += cell + ",";
      kept += "\n";
    }
    return kept;
  };
  auto run = [&](int threads) {
    const std::string out = dir + std::to_string(threads);
    std::filesystem::remove_all(out);
    const auto r = runCli("bench " + sourcePath("environments/sand_pool.yaml") +
                          " --problems crossing,head_on,san_diego --strategies time-adjust,path-modify,auto "
                          "--planners RRTConnect --runs 4 --time-limit 120 --threads " +
                          std::to_string(threads) + " --out " + out);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // runs.csv: problem, strategy, seed, status, planning time, makespan; comparison.csv: problem,
    // strategy, success and certified rates, median and p90 time, then the motion's figures.
    return without(readFile(out + "/runs.csv"), {4}) + without(readFile(out + "/comparison.csv"), {4, 5});
  };
  const std::string one = run(1);
  EXPECT_EQ(lineCount(one), 1 + 3 * 3 * 4 + 1 + 3 * 3) << one;  // header + 3 problems x 3 strategies x 4 runs, rows
  EXPECT_NE(one.find("path-modify,1,solved"), std::string::npos) << one;
  EXPECT_EQ(one, run(2));
  EXPECT_EQ(one, run(4));
}

TEST(ThreadsOption, BadCountIsOneLineAndExitTwo) {
  const std::string scene = sourcePath("environments/sand_pool.yaml");
  for (const std::string& args : {"plan " + scene + " --threads -1", "plan " + scene + " --threads 300",
                                  "survey " + scene + " --threads -2", "plan " + scene + " --threads two",
                                  "bench " + scene + " --threads -1 --out " + ::testing::TempDir() + "threads_bad"}) {
    SCOPED_TRACE(args);
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  }
}

}  // namespace
