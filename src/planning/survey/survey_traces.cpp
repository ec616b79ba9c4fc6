#include "multiarm/planning/survey/survey_traces.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"

namespace multiarm::planning::survey {

namespace {

struct ToolState {
  Eigen::Vector3d position, velocity;
  double tilt_deg = 0.0;
};

ToolState toolState(const scene::Robot& robot, const trajectory::JointTrajectory& trajectory, double t) {
  const trajectory::JointState s = trajectory.evaluate(t);
  const kinematics::ForwardKinematicsResult fk = kinematics::forwardKinematics(robot.chain, s.positions);
  const Eigen::Isometry3d tool = robot.base * fk.tip_pose;
  kinematics::Jacobian J(6, robot.dof());
  kinematics::jacobian(robot.chain, fk, J);
  ToolState out;
  out.position = tool.translation();
  out.velocity = robot.base.linear() * (J.bottomRows<3>() * s.velocities);
  out.tilt_deg = std::acos(std::clamp(tool.linear()(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
  return out;
}

}  // namespace

std::vector<SurveyTrace> measureTraces(const scene::Scene& scene, const scene::Survey& survey,
                                       const std::vector<SurveyStation>& stations,
                                       const std::vector<double>& trigger_times,
                                       const trajectory::RobotTrajectories& trajectories) {
  if (stations.size() != trigger_times.size() || static_cast<int>(trajectories.size()) != scene.robotCount()) {
    throw Error(survey.where + ": " + std::to_string(stations.size()) + " stations, " +
                std::to_string(trigger_times.size()) + " trigger times and " + std::to_string(trajectories.size()) +
                " trajectories for " + std::to_string(scene.robotCount()) + " robots do not match");
  }
  const scene::Robot& tx = scene.robots()[survey.transmitter];
  const scene::Robot& rx = scene.robots()[survey.receiver];
  std::vector<SurveyTrace> out;
  for (size_t k = 0; k < stations.size(); ++k) {
    const double t = trigger_times[k];
    const ToolState a = toolState(tx, trajectories[survey.transmitter], t);
    const ToolState b = toolState(rx, trajectories[survey.receiver], t);
    SurveyTrace row;
    row.trace = stations[k].trace;
    row.line = stations[k].line;
    row.t = t;
    row.transmitter = a.position;
    row.receiver = b.position;
    row.midpoint = 0.5 * (a.position + b.position).head<2>();
    row.offset = (a.position - b.position).head<2>().norm();
    row.speed = a.velocity.norm();
    row.receiver_speed = b.velocity.norm();
    row.tilt_deg = std::max(a.tilt_deg, b.tilt_deg);
    out.push_back(row);
  }
  return out;
}

TraceAccuracy traceAccuracy(const scene::Survey& survey, const std::vector<SurveyStation>& stations,
                            const std::vector<SurveyTrace>& traces) {
  TraceAccuracy acc;
  const double z = survey.surface_z + survey.height;
  const bool continuous = survey.mode == scene::SurveyMode::Continuous;
  for (size_t k = 0; k < std::min(stations.size(), traces.size()); ++k) {
    const SurveyTrace& m = traces[k];
    const double e =
        std::max((m.transmitter - stations[k].transmitter).norm(), (m.receiver - stations[k].receiver).norm());
    if (acc.worst_station < 0 || e > acc.station_error_m) {
      acc.station_error_m = e;
      acc.worst_station = m.trace;
    }
    acc.height_error_m = std::max({acc.height_error_m, std::abs(m.transmitter.z() - z), std::abs(m.receiver.z() - z)});
    const double dev =
        continuous
            ? std::max(std::abs(m.speed - survey.speed), std::abs(m.receiver_speed - survey.speed)) / survey.speed
            : std::max(m.speed, m.receiver_speed);
    acc.speed_deviation = std::max(acc.speed_deviation, dev);
    acc.tilt_deg = std::max(acc.tilt_deg, m.tilt_deg);
  }
  return acc;
}

std::string tracesToCsv(const std::vector<SurveyTrace>& traces) {
  std::ostringstream out;
  out.precision(9);
  out << kTracesCsvHeader << "\n";
  for (const SurveyTrace& r : traces) {
    out << r.trace << ',' << r.line << ',' << r.t << ',' << r.transmitter.x() << ',' << r.transmitter.y() << ','
        << r.transmitter.z() << ',' << r.receiver.x() << ',' << r.receiver.y() << ',' << r.receiver.z() << ','
        << r.midpoint.x() << ',' << r.midpoint.y() << ',' << r.offset << ',' << r.speed << "\n";
  }
  return out.str();
}

}  // namespace multiarm::planning::survey
