// io::parseOmplLog, formatOmplLog and mergeOmplLogs on OMPL 1.5's benchmark log format (issue #18).
#include <gtest/gtest.h>

#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/io/ompl_log.hpp"

namespace {

namespace io = multiarm::io;

// As ompl::tools::Benchmark::saveResultsToStream writes it (setup text may hold any line).
std::string log(const std::string& planner_block, double seconds) {
  return "OMPL version 1.5.2\nExperiment pool_crossing\nRunning on host\nStarting at 2026-12-23T10:00:00\n<<<|\n"
         "Settings for the state space\n2 planners\n|>>>\n<<<|\nCPU\n|>>>\n42 is the random seed\n2 seconds per run\n"
         "4096 MB per run\n1 runs per planner\n" +
         std::to_string(seconds) +
         " seconds spent to collect the data\n1 enum type\nstatus|Unknown status|Exact solution\n" + planner_block;
}

const std::string kRrt =
    "1 planners\ngeometric_RRTConnect\n1 common properties\nrange REAL = 0.5\n2 properties for each run\n"
    "solved BOOLEAN\ntime REAL\n1 runs\n1; 0.25; \n.\n";
const std::string kRrtAgain =
    "1 planners\ngeometric_RRTConnect\n1 common properties\nrange REAL = 0.5\n3 properties for each run\n"
    "memory REAL\nsolved BOOLEAN\ntime REAL\n2 runs\n1.5; 0; 2; \n1.5; 1; 0.5; \n.\n";
const std::string kTa =
    "1 planners\nTimeAdjustment\n0 common properties\n1 properties for each run\ntime REAL\n1 runs\n0.01; \n"
    "1 progress properties for each run\nbest cost REAL\n1 runs\n0.1,;\n.\n";

TEST(OmplLog, ReadsAndWritesBackTheSameText) {
  for (const std::string& block : {kRrt, kTa}) {
    const std::string text = log(block, 3);
    EXPECT_EQ(io::formatOmplLog(io::parseOmplLog(text, "a.log")), text);
  }
}

TEST(OmplLog, MergeConcatenatesAPlannersRunsUnderTheUnionOfItsProperties) {
  const io::OmplLog merged =
      io::mergeOmplLogs({io::parseOmplLog(log(kRrt, 1.5), "a"), io::parseOmplLog(log(kRrtAgain, 2), "b"),
                         io::parseOmplLog(log(kTa, 0.5), "c")},
                        3);
  ASSERT_EQ(merged.planners.size(), 2u);
  const io::OmplLogPlanner& rrt = merged.planners[0];
  EXPECT_EQ(rrt.name, "geometric_RRTConnect");
  EXPECT_EQ(rrt.properties, (std::vector<std::string>{"memory REAL", "solved BOOLEAN", "time REAL"}));
  ASSERT_EQ(rrt.runs.size(), 3u);
  EXPECT_EQ(rrt.runs[0], (std::vector<std::string>{"", "1", "0.25"}));  // not recorded: empty, as OMPL writes it
  EXPECT_EQ(rrt.runs[2], (std::vector<std::string>{"1.5", "1", "0.5"}));
  EXPECT_EQ(merged.planners[1].progress_runs.size(), 1u);
  const std::string text = io::formatOmplLog(merged);
  EXPECT_NE(text.find("\n3 runs per planner\n"), std::string::npos);
  EXPECT_NE(text.find("\n4 seconds spent to collect the data\n"), std::string::npos);
  EXPECT_NE(text.find("\n2 planners\ngeometric_RRTConnect\n"), std::string::npos);
  EXPECT_EQ(io::formatOmplLog(io::parseOmplLog(text, "merged")), text);
}

TEST(OmplLog, AMalformedLogNamesTheFileAndLine) {
  try {
    io::parseOmplLog(log("1 planners\nRRT\nx common properties\n", 1), "bad.log");
    FAIL() << "accepted";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.log: line 21"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::parseOmplLog("no planners here\n", "empty.log"), multiarm::Error);
  EXPECT_THROW(io::mergeOmplLogs({}, 1), multiarm::Error);
}

}  // namespace
