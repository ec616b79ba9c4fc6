// multiarm kinematics --urdf FILE [--root LINK] [--tip LINK] --q v1,...,vn [--qd v1,...,vn]
// Prints forward kinematics, the SOA operators and the Jacobian of one chain as JSON.
#include <cmath>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_args.hpp"
#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "multiarm/kinematics/soa_operators.hpp"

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

Eigen::VectorXd readJointVector(const Args& args, const std::string& option, const kinematics::Chain& chain) {
  const Eigen::VectorXd v = parseVector(args.require(option), "--" + option);
  if (v.size() != chain.dof()) {
    throw Error("--" + option + ": expected " + std::to_string(chain.dof()) + " values (" + jointList(chain) +
                "), got " + std::to_string(v.size()));
  }
  return v;
}

}  // namespace

int runKinematicsCommand(int argc, char** argv) {
  const Args args(argc, argv, 2, {"urdf", "root", "tip", "q", "qd"});
  if (!args.positional().empty()) throw Error("unexpected argument '" + args.positional().front() + "'");
  const std::string urdf = args.require("urdf");
  const kinematics::Chain chain =
      kinematics::Chain::fromUrdfFile(urdf, args.getOr("root", ""), args.getOr("tip", ""));

  const Eigen::VectorXd q = readJointVector(args, "q", chain);
  for (int i = 0; i < chain.dof(); ++i) {
    if (q[i] < chain.lowerLimits()[i] || q[i] > chain.upperLimits()[i]) {
      throw Error("--q[" + std::to_string(i) + "] = " + formatValue(q[i]) + " is outside the limits [" +
                  formatValue(chain.lowerLimits()[i]) + ", " + formatValue(chain.upperLimits()[i]) + "] of joint '" +
                  chain.jointNames()[i] + "' in " + urdf);
    }
  }
  std::optional<Eigen::VectorXd> qd;
  if (args.has("qd")) {
    qd = readJointVector(args, "qd", chain);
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

}  // namespace multiarm::cli
