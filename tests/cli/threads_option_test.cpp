// --threads on plan, survey and bench: the written plan and the benchmark's outcomes are the same
// for 1 and 2 threads; a bad count is one line naming the option, exit 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>

#include "support/test_support.hpp"

namespace {

using multiarm::test::lineCount;
using multiarm::test::readFile;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

TEST(ThreadsOption, PlanWritesTheSameTrajectoryForOneAndTwoThreads) {
  const std::string scene = sourcePath("environments/gantry_row_4.yaml");
  const auto one = runCli("plan " + scene + " --threads 1 --out -");
  const auto two = runCli("plan " + scene + " --threads 2 --out -");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
  EXPECT_EQ(a["robots"], b["robots"]);  // every sample of every robot, as written
  EXPECT_EQ(a["status"], b["status"]);
  EXPECT_EQ(a["report"]["collision_checks"], b["report"]["collision_checks"]);
  EXPECT_EQ(a["report"]["makespan_s"], b["report"]["makespan_s"]);
}

// A time limit far above what the runs take: a run that reaches its limit (under the sanitizers, two
// runs side by side) simplifies its repaired path less, and the outcome then depends on the clock.
TEST(ThreadsOption, BenchOutcomesDoNotDependOnTheThreadCount) {
  const std::string dir = ::testing::TempDir() + "threads_bench_";
  auto run = [&](int threads) {
    const std::string out = dir + std::to_string(threads);
    std::filesystem::remove_all(out);
    const auto r = runCli("bench " + sourcePath("environments/sand_pool.yaml") +
                          " --problems crossing --strategies time-adjust,path-modify --planners RRTConnect --runs 4 "
                          "--time-limit 120 --threads " +
                          std::to_string(threads) + " --out " + out);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // runs.csv: problem, strategy, seed, status, planning time, makespan — all but the time.
    std::istringstream in(readFile(out + "/runs.csv"));
    std::string kept;
    for (std::string line; std::getline(in, line);) {
      std::istringstream cells(line);
      std::string cell;
      for (int c = 0; std::getline(cells, cell, ','); ++c)
        if (c != 4) kept += cell + ",";
      kept += "\n";
    }
    return kept;
  };
  const std::string one = run(1), two = run(2);
  EXPECT_EQ(lineCount(one), 9) << one;  // header + 2 strategies x 4 runs
  EXPECT_EQ(one, two);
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
