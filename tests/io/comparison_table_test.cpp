// io::summarizeRuns and the comparison tables of `multiarm bench`.
#include <gtest/gtest.h>

#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/io/comparison_table.hpp"

namespace {

namespace io = multiarm::io;

io::BenchmarkRun run(int seed, bool solved, double time_s, double makespan_s) {
  io::BenchmarkRun r;
  r.problem = "pool/crossing";
  r.strategy = "time-adjust";
  r.seed = seed;
  r.status = solved ? "solved" : "no_solution";
  r.solved = r.certified = solved;
  r.planning_time_s = time_s;
  const double nan = std::nan("");
  r.makespan_s = solved ? makespan_s : nan;
  r.tip_path_length_m = solved ? 10.0 + seed : nan;
  r.min_clearance_m = solved ? 0.01 * seed : nan;
  r.peak_acceleration_ratio = solved ? 0.5 : nan;
  r.squared_jerk = solved ? 1.0 : nan;
  r.peak_jerk_ratio = solved ? 0.25 * seed : nan;
  r.interior_stops = solved ? seed - 1 : nan;
  r.worst_tilt_deg = solved ? 0.5 * seed : nan;
  return r;
}

TEST(ComparisonTable, QuantileInterpolatesAndIsNanWhenEmpty) {
  EXPECT_DOUBLE_EQ(io::quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(io::quantile({1.0, 2.0, 3.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(io::quantile({0.0, 10.0}, 0.9), 9.0);
  EXPECT_TRUE(std::isnan(io::quantile({}, 0.5)));
}

TEST(ComparisonTable, RatesOverAllRunsFiguresOverSolvedRuns) {
  const std::vector<io::BenchmarkRun> runs = {run(1, true, 0.001, 20.0), run(2, false, 0.003, 0.0),
                                              run(3, true, 0.002, 22.0), run(4, true, 0.004, 30.0)};
  const io::ComparisonRow row = io::summarizeRuns(runs);
  EXPECT_EQ(row.problem, "pool/crossing");
  EXPECT_DOUBLE_EQ(row.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(row.certified_rate, 0.75);
  EXPECT_DOUBLE_EQ(row.median_time_s, 0.0025);    // all four runs
  EXPECT_DOUBLE_EQ(row.median_makespan_s, 22.0);  // the three solved ones
  EXPECT_DOUBLE_EQ(row.min_clearance_m, 0.01);
  EXPECT_DOUBLE_EQ(row.peak_jerk_ratio, 0.75);  // median of 0.25, 0.75, 1.0
  EXPECT_DOUBLE_EQ(row.interior_stops, 2.0);    // median of 0, 2, 3
  EXPECT_DOUBLE_EQ(row.worst_tilt_deg, 2.0);    // the worst
  EXPECT_THROW(io::summarizeRuns({}), multiarm::Error);

  const std::string csv = io::comparisonCsv({row});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "problem,strategy,success_rate,certified_rate,median_time_s,p90_time_s,median_makespan_s,"
            "tip_path_length_m,min_clearance_m,peak_acc_ratio,squared_jerk,peak_jerk_ratio,interior_stops,"
            "worst_tilt_deg");
  EXPECT_NE(csv.find("pool/crossing,time-adjust,0.75,0.75,0.0025,"), std::string::npos) << csv;
  const std::string md = io::comparisonMarkdown({row}, 4, 1.0);
  EXPECT_NE(md.find("| peak jerk / limit | interior stops | worst tilt [deg] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.75 | 2.0 | 2.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("4 run(s) per problem and strategy (seeds 1..4), time limit 1 s"), std::string::npos) << md;
  EXPECT_NE(md.find("| pool/crossing | time-adjust | 75% | 75% | 2.50 |"), std::string::npos) << md;
  // An unsolved run has an empty makespan cell.
  EXPECT_NE(io::runsCsv(runs).find("pool/crossing,time-adjust,2,no_solution,0.003,\n"), std::string::npos)
      << io::runsCsv(runs);
}

TEST(ComparisonTable, NoSolvedRunGivesDashesInMarkdown) {
  const io::ComparisonRow row = io::summarizeRuns({run(1, false, 0.001, 0.0)});
  EXPECT_TRUE(std::isnan(row.median_makespan_s));
  EXPECT_NE(io::comparisonMarkdown({row}, 1, 5.0).find("| 0% | 0% | 1.00 | 1.00 | – | – | – | – | – |"),
            std::string::npos);
}

}  // namespace
