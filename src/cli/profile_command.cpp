// multiarm profile --type 434|353|five-cubic|spline --knots v0,v1,... --durations d1,d2,...
//   [--boundary v0,a0,vf,af] [--vmax V --amax A [--scaling uniform|per-segment]] [--dt 0.01]
// Prints one joint profile as JSON: type, durations (after scaling), segments (start, end,
// coefficients in ascending powers of the time since the segment's start) and samples
// (every dt and at every knot).
//
// Tip mode (thesis section 5.3.1): --tip-knots "x0,x1,x2,xf;y...;z..." --urdf FILE [--q0 ...]
// plans the same profile on the tip's x, y and z displacements from its start pose and
// adds "tip" and "joints" (θ̇ = J⁻¹ V_tip, eqs. 5.3-5.5) to the output.
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_args.hpp"
#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/trajectory/cartesian_to_joint.hpp"
#include "multiarm/trajectory/profiles.hpp"
#include "multiarm/trajectory/time_scaling.hpp"

namespace multiarm::cli {

namespace {

using nlohmann::ordered_json;
namespace tr = multiarm::trajectory;

constexpr double kMaxSamples = 1e7;  // a guard against a --dt that would print gigabytes

ordered_json vectorJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  ordered_json out = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

/// "a,b,c;d,e,f;..." → rows (all the same length).
Eigen::MatrixXd parseRows(const std::string& text, const std::string& what) {
  std::vector<Eigen::VectorXd> rows;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) rows.push_back(parseVector(item, what + " row " + std::to_string(rows.size())));
  if (rows.empty()) throw Error(what + ": empty");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), rows.front().size());
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != rows.front().size()) {
      throw Error(what + ": row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) + " values, row 0 has " +
                  std::to_string(rows.front().size()));
    }
    m.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  }
  return m;
}

tr::BoundaryConditions parseBoundary(const Args& args) {
  tr::BoundaryConditions bc;
  if (auto b = args.get("boundary")) {
    const Eigen::VectorXd v = parseVector(*b, "--boundary");
    if (v.size() != 4) throw Error("--boundary: expected 4 values v0,a0,vf,af, got " + std::to_string(v.size()));
    bc.v0 = v[0], bc.a0 = v[1], bc.vf = v[2], bc.af = v[3];
  }
  return bc;
}

ordered_json segmentsJson(const tr::PiecewisePolynomial& p) {
  ordered_json segs = ordered_json::array();
  for (int s = 0; s < p.segmentCount(); ++s) {
    segs.push_back({{"start", p.knots()[s]}, {"end", p.knots()[s + 1]}, {"coefficients", vectorJson(p.coefficients(s))}});
  }
  return segs;
}

}  // namespace

int runProfileCommand(int argc, char** argv) {
  const Args args(argc, argv, 2,
                  {"type", "knots", "durations", "boundary", "vmax", "amax", "scaling", "dt", "tip-knots", "urdf", "q0"});
  if (!args.positional().empty()) throw Error("unexpected argument '" + args.positional().front() + "'");

  tr::ProfileRequest request;
  request.type = tr::parseProfileType(args.require("type"), "--type");
  const bool tip_mode = args.has("tip-knots");
  if (tip_mode && args.has("knots")) throw Error("--knots and --tip-knots are exclusive");
  if (tip_mode != args.has("urdf")) throw Error("--tip-knots and --urdf go together");
  if (tip_mode) {
    request.knots = parseRows(*args.get("tip-knots"), "--tip-knots");
    if (request.knots.rows() != 3) {
      throw Error("--tip-knots: expected 3 rows (x;y;z), got " + std::to_string(request.knots.rows()));
    }
  } else {
    request.knots = parseVector(args.require("knots"), "--knots").transpose();
  }
  request.durations = parseVector(args.require("durations"), "--durations");
  request.boundary = {parseBoundary(args)};
  const double dt = args.getDouble("dt", 0.01);
  if (!(dt > 0.0)) throw Error("--dt: must be positive, got " + formatValue(dt));

  // Bad counts, durations and boundary values are reported by the solver, naming the field
  // (knots, durations[i], boundary[0].a0) and the value.
  std::optional<tr::JointTrajectory> traj(tr::solveProfile(request));

  ordered_json out;
  out["type"] = tr::profileTypeName(request.type);
  out["status"] = "ok";
  if (args.has("vmax") != args.has("amax")) throw Error("--vmax and --amax go together");
  if (args.has("scaling") && !args.has("vmax")) throw Error("--scaling needs --vmax and --amax");
  if (args.has("vmax")) {
    tr::TimeScalingRequest limits;
    limits.max_velocity = Eigen::VectorXd::Constant(1, parseDouble(*args.get("vmax"), "--vmax"));
    limits.max_acceleration = Eigen::VectorXd::Constant(1, parseDouble(*args.get("amax"), "--amax"));
    if (!(limits.max_velocity[0] > 0.0)) throw Error("--vmax: must be positive, got " + formatValue(limits.max_velocity[0]));
    if (!(limits.max_acceleration[0] > 0.0)) {
      throw Error("--amax: must be positive, got " + formatValue(limits.max_acceleration[0]));
    }
    const std::string mode = args.getOr("scaling", "uniform");
    if (mode != "uniform" && mode != "per-segment") {
      throw Error("--scaling: expected uniform or per-segment, got '" + mode + "'");
    }
    const tr::TimeScalingResult scaled =
        mode == "uniform" ? tr::scaleUniformly(*traj, limits) : tr::scalePerSegment(request, limits);
    if (scaled.status != tr::TimeScalingStatus::Ok) {
      out["status"] = "infeasible";
      out["reason"] = scaled.reason;
    }
    traj.emplace(scaled.trajectory);
    out["scaling"] = {{"mode", mode},
                      {"factor", scaled.factor},
                      {"vmax", limits.max_velocity[0]},
                      {"amax", limits.max_acceleration[0]},
                      {"peak_velocity", vectorJson(scaled.peak_velocity)},
                      {"peak_acceleration", vectorJson(scaled.peak_acceleration)}};
  }
  out["durations"] = vectorJson(traj->segmentDurations());
  if (traj->duration() / dt > kMaxSamples) {
    throw Error("--dt: " + formatValue(dt) + " s gives more than " + formatValue(kMaxSamples) + " samples over " +
                formatValue(traj->duration()) + " s");
  }

  if (!tip_mode) {
    const tr::PiecewisePolynomial& p = traj->joint(0);
    out["segments"] = segmentsJson(p);
    ordered_json samples = ordered_json::array();
    for (double t : tr::sampleTimes(p.knots(), dt)) {
      samples.push_back({{"t", t}, {"position", p.position(t)}, {"velocity", p.velocity(t)}, {"acceleration", p.acceleration(t)}});
    }
    out["samples"] = std::move(samples);
    std::cout << out.dump(1) << "\n";
    return out["status"] == "ok" ? 0 : 1;
  }

  // Tip mode: the knots are displacements of the tip from its pose at q0.
  const kinematics::Chain chain = kinematics::Chain::fromUrdfFile(*args.get("urdf"));
  tr::CartesianToJointRequest ik;
  ik.dt = dt;
  ik.q0 = args.has("q0") ? parseVector(*args.get("q0"), "--q0") : Eigen::VectorXd::Zero(chain.dof());
  if (ik.q0.size() != chain.dof()) {
    throw Error("--q0: expected " + std::to_string(chain.dof()) + " values, got " + std::to_string(ik.q0.size()));
  }
  const Eigen::Vector3d p0 = kinematics::forwardKinematics(chain, ik.q0).tip_pose.translation();
  std::vector<tr::PiecewisePolynomial> axes;
  for (int a = 0; a < 3; ++a) {
    const tr::PiecewisePolynomial& d = traj->joint(a);
    std::vector<Eigen::VectorXd> c;
    for (int s = 0; s < d.segmentCount(); ++s) {
      Eigen::VectorXd k = d.coefficients(s);
      k[0] += p0[a];
      c.push_back(k);
    }
    axes.emplace_back(d.knots(), c);
  }
  const tr::JointTrajectory tip(axes);
  const tr::CartesianToJointResult r = tr::cartesianToJoint(chain, tip, ik);

  ordered_json segs = ordered_json::array();
  for (int a = 0; a < 3; ++a) segs.push_back(segmentsJson(traj->joint(a)));
  out["segments"] = std::move(segs);  // per axis x, y, z (displacements)
  ordered_json tip_samples = ordered_json::array();
  for (size_t k = 0; k < r.times.size(); ++k) {
    const auto& s = r.tip[k];
    tip_samples.push_back({{"t", r.times[k]},
                           {"position", vectorJson(s.position - p0)},
                           {"velocity", vectorJson(s.linear_velocity)},
                           {"acceleration", vectorJson(s.linear_acceleration)}});
  }
  out["samples"] = std::move(tip_samples);
  ordered_json names = ordered_json::array();
  for (const auto& n : chain.jointNames()) names.push_back(n);
  ordered_json points = ordered_json::array();
  const auto& J = r.joints;
  for (size_t k = 0; k < J.positions.size(); ++k) {
    ordered_json pt = {{"t", r.times[k]}, {"positions", vectorJson(J.positions[k])}};
    if (k < J.velocities.size()) pt["velocities"] = vectorJson(J.velocities[k]);
    if (k < J.accelerations.size()) pt["accelerations"] = vectorJson(J.accelerations[k]);
    points.push_back(std::move(pt));
  }
  out["joints"] = {{"urdf", *args.get("urdf")},
                   {"joint_names", std::move(names)},
                   {"reachable", J.reachable},
                   {"damped", J.damped},
                   {"within_joint_limits", J.within_joint_limits},
                   {"within_velocity_limits", J.within_velocity_limits},
                   {"max_tip_position_error", r.max_position_error},
                   {"points", std::move(points)}};
  std::cout << out.dump(1) << "\n";
  return out["status"] == "ok" ? 0 : 1;
}

}  // namespace multiarm::cli
