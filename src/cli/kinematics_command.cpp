// multiarm kinematics --urdf FILE [--root LINK] [--tip LINK] --q v1,...,vn [--qd v1,...,vn]
// Prints forward kinematics, the SOA operators and the Jacobian of one chain as JSON.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "multiarm/kinematics/soa_operators.hpp"
#include "values.hpp"

namespace multiarm::cli {

namespace {

using nlohmann::ordered_json;

ordered_json matrixJson(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  ordered_json rows = ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    ordered_json row = ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c) + 0.0);  // + 0.0: no "-0.0"
    rows.push_back(row);
  }
  return rows;
}

ordered_json vectorJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  ordered_json out = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i] + 0.0);
  return out;
}

std::string jointList(const kinematics::Chain& chain) {
  std::string s;
  for (const auto& n : chain.jointNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

Eigen::VectorXd readJointVector(const std::string& text, const std::string& option, const kinematics::Chain& chain) {
  const Eigen::VectorXd v = parseVector(text, "--" + option);
  if (v.size() != chain.dof()) {
    throw Error("--" + option + ": expected " + std::to_string(chain.dof()) + " values (" + jointList(chain) +
                "), got " + std::to_string(v.size()));
  }
  return v;
}

struct KinematicsArgs {
  std::string urdf, root, tip, q, qd;
};

int runKinematics(const KinematicsArgs& a, const CLI::App& cmd) {
  const std::string& urdf = a.urdf;
  const kinematics::Chain chain = kinematics::Chain::fromUrdfFile(urdf, a.root, a.tip);

  const Eigen::VectorXd q = readJointVector(a.q, "q", chain);
  for (int i = 0; i < chain.dof(); ++i) {
    if (q[i] < chain.lowerLimits()[i] || q[i] > chain.upperLimits()[i]) {
      throw Error("--q[" + std::to_string(i) + "] = " + formatValue(q[i]) + " is outside the limits [" +
                  formatValue(chain.lowerLimits()[i]) + ", " + formatValue(chain.upperLimits()[i]) + "] of joint '" +
                  chain.jointNames()[i] + "' in " + urdf);
    }
  }
  std::optional<Eigen::VectorXd> qd;
  if (cmd.count("--qd")) {
    qd = readJointVector(a.qd, "qd", chain);
    for (int i = 0; i < chain.dof(); ++i) {
      if (std::abs((*qd)[i]) > chain.velocityLimits()[i]) {
        throw Error("--qd[" + std::to_string(i) + "] = " + formatValue((*qd)[i]) + " exceeds the velocity limit " +
                    formatValue(chain.velocityLimits()[i]) + " of joint '" + chain.jointNames()[i] + "' in " + urdf);
      }
    }
  }

  const kinematics::ForwardKinematicsResult fk = kinematics::forwardKinematics(chain, q);
  kinematics::Jacobian j(6, chain.dof());
  kinematics::jacobian(chain, fk, j);
  const kinematics::SoaOperators ops = kinematics::soaOperators(chain, fk);

  ordered_json out;
  out["urdf"] = urdf;
  out["root_link"] = chain.rootLink();
  out["tip_link"] = chain.tipLink();
  out["joint_names"] = chain.jointNames();
  out["q"] = vectorJson(q);
  out["tip_position"] = vectorJson(fk.tip_pose.translation());
  out["tip_rotation"] = matrixJson(fk.tip_pose.linear());
  out["jacobian"] = matrixJson(j);
  out["phi"] = matrixJson(ops.phi);
  out["H"] = matrixJson(ops.H);
  out["sigma"] = matrixJson(ops.sigma);
  if (qd) {
    out["qd"] = vectorJson(*qd);
    out["tip_velocity"] = vectorJson(kinematics::tipVelocity(j, *qd));
    const Eigen::VectorXd v = kinematics::jointSpatialVelocities(ops, *qd);
    ordered_json bodies = ordered_json::array();
    for (int k = 0; k < chain.bodyCount(); ++k) bodies.push_back(vectorJson(v.segment<6>(6 * k)));
    out["joint_velocities"] = bodies;
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

Run addKinematicsCommand(CLI::App& app) {
  auto a = std::make_shared<KinematicsArgs>();
  CLI::App* cmd = app.add_subcommand("kinematics", "forward kinematics, SOA operators and Jacobian of a URDF chain");
  cmd->footer(
      "Prints JSON: joint_names, tip_position [m], tip_rotation (3x3, row-major), jacobian (6xn, rows wx wy wz vx "
      "vy vz), phi, H, sigma; with --qd also tip_velocity and joint_velocities (6 per body).");
  cmd->add_option("--urdf", a->urdf, "robot description (URDF)")->required();
  cmd->add_option("--root", a->root, "root link of the chain (default: the URDF's root)");
  cmd->add_option("--tip", a->tip, "tip link of the chain (default: the single leaf)");
  cmd->add_option("--q", a->q, "joint positions, comma-separated, root to tip [m or rad]")->required();
  cmd->add_option("--qd", a->qd, "joint velocities, comma-separated [m/s or rad/s]");
  return [a, cmd] { return runKinematics(*a, *cmd); };
}

}  // namespace multiarm::cli
