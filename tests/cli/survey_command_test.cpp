// `multiarm survey` and `multiarm check --trajectory` on a survey plan (issue #16): the summary,
// exit codes, traces.csv with its exact header, the trace table re-derived here from the JSON
// trajectory with this test's own forward kinematics of the two sand-pool gantries, the stations
// re-checked (and a tampered plan refused), determinism, and each bad option on one line, exit 2.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace {

using multiarm::test::readFile;
using multiarm::test::runCli;
using multiarm::test::sourcePath;
namespace fs = std::filesystem;

const std::string kPool = sourcePath("environments/sand_pool.yaml");

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("survey_cli_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

/// This test's own forward kinematics of the sand pool's antennas (the scene's comments): the
/// transmitter (gantry.urdf at (0.5, 0.5, 0)): tool = (0.5 + x, 0.5 + y, 3.0 - 0.9 - z - 0.45);
/// the receiver (low_gantry.urdf at (9.5, 0.5, 0), turned +90 deg): tool = (9.5 - y, 0.5 + x,
/// 1.95 - 0.35 - z - 0.45). The wrist (roll, pitch, yaw about x, y, z at one point) turns the
/// 0.45 m from the wrist centre down to the antenna bottom.
Eigen::Vector3d toolOf(bool transmitter, const std::vector<double>& q) {
  const Eigen::Matrix3d wrist =
      (Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(q[4], Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(q[5], Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const Eigen::Vector3d drop = wrist * Eigen::Vector3d(0, 0, -0.45);
  if (transmitter) return Eigen::Vector3d(0.5 + q[0], 0.5 + q[1], 3.0 - 0.9 - q[2]) + drop;
  const Eigen::Vector3d local = Eigen::Vector3d(q[0], q[1], 1.95 - 0.35 - q[2]) + drop;
  return Eigen::Vector3d(9.5 - local.y(), 0.5 + local.x(), local.z());
}

/// Joint positions of robot @p robot of a plan JSON at time t: quintic Hermite between the two
/// samples around t (positions, velocities, accelerations at both).
std::vector<double> jointsAt(const nlohmann::json& robot, const std::vector<double>& times, double t) {
  const auto& pts = robot["points"];
  size_t b = static_cast<size_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
  b = std::min(std::max<size_t>(b, 1), times.size() - 1);
  const auto& p0 = pts[b - 1];
  const auto& p1 = pts[b];
  const double h = p1["t"].get<double>() - p0["t"].get<double>();
  const double s = (t - p0["t"].get<double>()) / h;
  // Quintic Hermite basis on s in [0, 1].
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  const double h00 = 1 - 10 * s3 + 15 * s4 - 6 * s5, h01 = 10 * s3 - 15 * s4 + 6 * s5;
  const double h10 = s - 6 * s3 + 8 * s4 - 3 * s5, h11 = -4 * s3 + 7 * s4 - 3 * s5;
  const double h20 = 0.5 * (s2 - 3 * s3 + 3 * s4 - s5), h21 = 0.5 * (s3 - 2 * s4 + s5);
  std::vector<double> q;
  for (size_t j = 0; j < p0["positions"].size(); ++j) {
    q.push_back(h00 * p0["positions"][j].get<double>() + h01 * p1["positions"][j].get<double>() +
                h * (h10 * p0["velocities"][j].get<double>() + h11 * p1["velocities"][j].get<double>()) +
                h * h * (h20 * p0["accelerations"][j].get<double>() + h21 * p1["accelerations"][j].get<double>()));
  }
  return q;
}

std::vector<std::vector<double>> csvRows(const std::string& text, std::string& header) {
  std::istringstream in(text);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(SurveyCommand, GridTracesFromTheJsonTrajectory) {
  const fs::path dir = tempDir("grid");
  const std::string out = (dir / "survey.json").string(), traces = (dir / "traces.csv").string();
  const auto r =
      runCli("survey " + kPool + " --out " + out + " --csv " + (dir / "plan.csv").string() + " --traces " + traces);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* line : {"survey grid_common_offset: solved", "common_offset (continuous), 12 line(s), 732 stations",
                           "survey time:", "acquisition", "worst height error:", "worst station error:",
                           "worst speed dev.:", "min clearance:", "planning time:"}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
  std::string header;
  const auto rows = csvRows(readFile(traces), header);
  EXPECT_EQ(header, "trace,line,t,tx_x,tx_y,tx_z,rx_x,rx_y,rx_z,mid_x,mid_y,offset,speed");
  ASSERT_EQ(rows.size(), 732u);
  const nlohmann::json plan = nlohmann::json::parse(readFile(out));
  EXPECT_TRUE(plan["problem"].is_null());
  const auto& section = plan["survey"];
  EXPECT_EQ(section["name"], "grid_common_offset");
  EXPECT_EQ(section["pattern"], "common_offset");
  EXPECT_EQ(section["station_count"], 732);
  ASSERT_EQ(section["trigger_times"].size(), 732u);
  ASSERT_EQ(plan["robots"][0]["name"], "transmitter");
  ASSERT_EQ(plan["robots"][1]["name"], "receiver");
  std::vector<double> times;
  for (const auto& p : plan["robots"][0]["points"]) times.push_back(p["t"].get<double>());
  ASSERT_EQ(plan["robots"][1]["points"].size(), times.size());
  const auto at = [&](int robot, double t) { return toolOf(robot == 0, jointsAt(plan["robots"][robot], times, t)); };
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto& row = rows[k];
    EXPECT_EQ(row[0], static_cast<double>(k));
    EXPECT_EQ(row[1], static_cast<double>(k / 61));
    const double t = row[2];
    EXPECT_NEAR(t, section["trigger_times"][k].get<double>(), 1e-6);
    const Eigen::Vector3d tx = at(0, t);
    const Eigen::Vector3d rx = at(1, t);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(row[3 + i], tx[i], 1e-6) << "trace " << k;
      EXPECT_NEAR(row[6 + i], rx[i], 1e-6) << "trace " << k;
    }
    // The requested grid: lines 0.25 m apart from x = 5.5, stations 0.05 m apart, serpentine.
    const int line = static_cast<int>(k / 61), i = static_cast<int>(k % 61);
    const double mid_y = line % 2 == 0 ? 1.5 + 0.05 * i : 4.5 - 0.05 * i;
    EXPECT_NEAR(0.5 * (tx.x() + rx.x()), 5.5 + 0.25 * line, 1e-3);
    EXPECT_NEAR(0.5 * (tx.y() + rx.y()), mid_y, 1e-3);
    EXPECT_NEAR(tx.y() - rx.y(), 0.6, 1e-3);  // the transmitter on the + side
    EXPECT_NEAR(tx.z(), 0.65, 0.002);
    EXPECT_NEAR(rx.z(), 0.65, 0.002);
    EXPECT_NEAR(row[12], 0.2, 0.001);  // 0.5 % of the speed
    // The speed by a central difference of this test's positions.
    const double h = 1e-4;
    const double v = (at(0, t + h) - at(0, t - h)).norm() / (2 * h);
    EXPECT_NEAR(v, 0.2, 0.001) << "trace " << k;
  }
  // The independent re-check, stations included.
  const auto check = runCli("check " + kPool + " --trajectory " + out);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  const nlohmann::json report = nlohmann::json::parse(check.out);
  EXPECT_TRUE(report["checks"]["survey_stations"]["ok"].get<bool>());
  EXPECT_EQ(report["checks"]["survey_stations"]["stations"], 732);
  EXPECT_TRUE(report["checks"]["collision"]["ok"].get<bool>());

  // A trigger 0.1 s late is 0.02 m off its station: the check refuses the plan.
  nlohmann::json tampered = plan;
  tampered["survey"]["trigger_times"][100] = tampered["survey"]["trigger_times"][100].get<double>() + 0.1;
  const std::string bad = (dir / "tampered.json").string();
  std::ofstream(bad) << tampered.dump();
  const auto refused = runCli("check " + kPool + " --trajectory " + bad);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.out.find("from where it was asked for"), std::string::npos) << refused.out;
  fs::remove_all(dir);
}

TEST(SurveyCommand, CmpStepAtRestAndResume) {
  const auto r = runCli("survey " + kPool + " --survey cmp_center --traces - --dt 0.05");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("common_midpoint (step), 1 line(s), 25 stations"), std::string::npos) << r.err;
  std::string header;
  const auto rows = csvRows(r.out, header);
  ASSERT_EQ(rows.size(), 25u);
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NEAR(rows[k][11], 0.6 + 0.1 * k, 1e-6);  // offset
    EXPECT_NEAR(rows[k][12], 0.0, 1e-9);            // at rest
    EXPECT_NEAR(rows[k][9], 7.0, 1e-6);
    EXPECT_NEAR(rows[k][10], 3.0, 1e-6);
  }
  const auto resumed = runCli("survey " + kPool + " --from-line 11 --traces -");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto resumed_rows = csvRows(resumed.out, header);
  ASSERT_EQ(resumed_rows.size(), 61u);
  EXPECT_EQ(resumed_rows.front()[0], 11 * 61);
}

TEST(SurveyCommand, SameSeedSameFile) {
  const std::string args = "survey " + kPool + " --survey cmp_center --seed 5 --dt 0.05 --out -";
  const auto a = runCli(args), b = runCli(args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  // Everything but the wall-clock figures.
  for (auto* j : {&ja, &jb}) {
    (*j)["report"].erase("planning_time_s");
    (*j)["report"].erase("phases_s");
  }
  EXPECT_TRUE(ja == jb);
}

TEST(SurveyCommand, BadInputIsOneLineExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--survey nope", "no survey named 'nope'"},
      {"--from-line 12", "from_line must be in [0, 11] (value: 12)"},
      {"--from-line -1", "--from-line"},
      {"--profile spline", "profile 'spline'"},
      {"--profile zigzag", "--profile"},
      {"--strategy reactive", "--strategy: reactive"},
      {"--dt 0", "--dt"},
      {"--out - --traces -", "only one of them"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = runCli("survey " + kPool + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(multiarm::test::lineCount(r.err), 1) << args << "\n" << r.err;
  }
  const auto none = runCli("survey " + sourcePath("environments/thesis_robots.yaml"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("the scene has no survey"), std::string::npos) << none.err;
  const auto self = runCli("survey " + kPool + " --traces " + kPool);
  EXPECT_EQ(self.exit_code, 2);
  EXPECT_NE(self.err.find("is an input of this run"), std::string::npos) << self.err;
}

}  // namespace
