#include "profile_cartesian.hpp"

#include <Eigen/Geometry>
#include <iostream>

#include <nlohmann/json.hpp>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/trajectory/tool_path.hpp"
#include "values.hpp"

namespace multiarm::cli {

namespace {

using nlohmann::ordered_json;
namespace tr = multiarm::trajectory;

ordered_json vectorJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  ordered_json out = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

/// URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z.
Eigen::Isometry3d poseOf(const Eigen::VectorXd& row) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = row.head<3>();
  t.linear() =
      (Eigen::AngleAxisd(row[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(row[4], Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(row[3], Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return t;
}

}  // namespace

int runCartesianProfile(const CartesianProfileArgs& a) {
  if (a.urdf.empty()) throw Error("--cartesian needs --urdf FILE");
  if (a.waypoints.empty()) throw Error("--cartesian needs --waypoints \"x,y,z,roll,pitch,yaw;...\"");
  const Eigen::MatrixXd rows = parseRows(a.waypoints, "--waypoints");
  if (rows.cols() != 6) {
    throw Error("--waypoints: each waypoint is x,y,z,roll,pitch,yaw (6 values), got " + std::to_string(rows.cols()));
  }
  const kinematics::Chain chain = kinematics::Chain::fromUrdfFile(a.urdf);
  tr::ToolPathRequest request;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) request.waypoints.push_back(poseOf(rows.row(i).transpose()));
  if (a.speed != 0.0) request.speed = a.speed;
  if (a.angular_speed != 0.0) request.angular_speed = a.angular_speed;
  if (a.blend >= 0.0) request.blend = a.blend;
  request.dt = a.dt;
  if (!a.q0.empty()) request.seed = parseVector(a.q0, "--q0");
  if (!a.acceleration.empty()) {
    Eigen::VectorXd acc = parseVector(a.acceleration, "--amax");
    if (acc.size() == 1) acc = Eigen::VectorXd::Constant(chain.dof(), acc[0]);
    request.acceleration_limits = acc;
  }
  // Every bad waypoint, speed, blend or limit is reported by followToolPath (waypoint index, value).
  const tr::ToolPathResult r = tr::followToolPath(chain, request);

  ordered_json out;
  out["type"] = "cartesian";
  out["status"] = "ok";
  out["speed"] = request.speed;
  out["angular_speed"] = request.angular_speed;
  out["blend"] = r.blend;
  out["ramp"] = r.ramp;
  out["duration"] = r.joints.endTime();
  ordered_json tip = ordered_json::array();
  for (size_t k = 0; k < r.samples.times.size(); ++k) {
    const tr::CartesianState& s = r.samples.tip[k];
    const Eigen::Quaterniond& q = s.orientation;
    tip.push_back({{"t", r.samples.times[k]},
                   {"position", vectorJson(s.position)},
                   {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                   {"velocity", vectorJson(s.linear_velocity)},
                   {"angular_velocity", vectorJson(s.angular_velocity)}});
  }
  out["samples"] = std::move(tip);
  ordered_json names = ordered_json::array();
  for (const auto& n : chain.jointNames()) names.push_back(n);
  ordered_json points = ordered_json::array();
  for (double t : r.samples.times) {
    const tr::JointState s = r.joints.evaluate(t);
    points.push_back({{"t", t},
                      {"positions", vectorJson(s.positions)},
                      {"velocities", vectorJson(s.velocities)},
                      {"accelerations", vectorJson(s.accelerations)}});
  }
  out["joints"] = {{"urdf", a.urdf},
                   {"joint_names", std::move(names)},
                   {"start", vectorJson(r.start)},
                   {"goal", vectorJson(r.goal)},
                   {"max_tip_position_error", r.max_tip_error},
                   {"points", std::move(points)}};
  std::cout << out.dump(1) << "\n";
  return 0;
}

}  // namespace multiarm::cli
