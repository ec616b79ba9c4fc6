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
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/trajectory/cartesian_to_joint.hpp"
#include "multiarm/trajectory/profiles.hpp"
#include "multiarm/trajectory/time_scaling.hpp"
#include "profile_cartesian.hpp"
#include "values.hpp"

namespace multiarm::cli {

namespace {

using nlohmann::ordered_json;
namespace tr = multiarm::trajectory;

/// Most samples printed (a one-hour profile at the default --dt; about 95 MB of JSON): a guard
/// against a --dt or durations that would print gigabytes. The fuzzer found 1e7 allowed: 1.4 GB
/// printed, 4.5 GB of memory, 86 s (issue #19).
constexpr double kMaxSamples = 4e5;

ordered_json vectorJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  ordered_json out = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

/// Default sample period of the printed profile [s].
constexpr double kDefaultSamplePeriod = 0.01;

struct ProfileArgs {
  std::string type, knots, durations, boundary, scaling = "uniform", tip_knots, urdf, q0;
  double vmax = 0.0, amax = 0.0, dt = kDefaultSamplePeriod;
  bool rest_ends = false;
  bool cartesian = false;
  CartesianProfileArgs tool;  // --cartesian
};

tr::BoundaryConditions parseBoundary(const ProfileArgs& a, const CLI::App& cmd) {
  tr::BoundaryConditions bc;
  if (cmd.count("--boundary")) {
    const Eigen::VectorXd v = parseVector(a.boundary, "--boundary");
    if (v.size() != 4) throw Error("--boundary: expected 4 values v0,a0,vf,af, got " + std::to_string(v.size()));
    bc.v0 = v[0], bc.a0 = v[1], bc.vf = v[2], bc.af = v[3];
  }
  return bc;
}

ordered_json segmentsJson(const tr::PiecewisePolynomial& p) {
  ordered_json segs = ordered_json::array();
  for (int s = 0; s < p.segmentCount(); ++s) {
    segs.push_back(
        {{"start", p.knots()[s]}, {"end", p.knots()[s + 1]}, {"coefficients", vectorJson(p.coefficients(s))}});
  }
  return segs;
}

void checkPositive(double x, const std::string& what) {
  if (!(x > 0.0) || !std::isfinite(x)) throw Error(what + ": must be positive, got " + formatValue(x));
}

int runProfile(const ProfileArgs& a, const CLI::App& cmd) {
  auto given = [&cmd](const char* name) { return cmd.count(name) > 0; };
  if (a.cartesian) {
    for (const char* joint_only :
         {"--type", "--knots", "--durations", "--boundary", "--tip-knots", "--vmax", "--scaling", "--rest-ends"}) {
      if (given(joint_only)) throw Error(std::string(joint_only) + " does not apply to --cartesian");
    }
    CartesianProfileArgs tool = a.tool;
    tool.urdf = a.urdf;
    tool.q0 = a.q0;
    tool.dt = a.dt;
    if (given("--amax")) tool.acceleration = formatValue(a.amax);
    return runCartesianProfile(tool);
  }
  for (const char* cartesian_only : {"--waypoints", "--speed", "--blend", "--angular-speed"}) {
    if (given(cartesian_only)) throw Error(std::string(cartesian_only) + " needs --cartesian");
  }
  if (!given("--type")) throw Error("--type is required (434, 353, five-cubic or spline), or --cartesian");
  if (!given("--durations")) throw Error("--durations is required (or --cartesian)");
  tr::ProfileRequest request;
  request.type = tr::parseProfileType(a.type, "--type");
  const bool tip_mode = given("--tip-knots");
  if (tip_mode && given("--knots")) throw Error("--knots and --tip-knots are exclusive");
  if (tip_mode != given("--urdf")) throw Error("--tip-knots and --urdf go together");
  if (tip_mode) {
    request.knots = parseRows(a.tip_knots, "--tip-knots");
    if (request.knots.rows() != 3) {
      throw Error("--tip-knots: expected 3 rows (x;y;z), got " + std::to_string(request.knots.rows()));
    }
  } else {
    if (!given("--knots")) throw Error("--knots (or --tip-knots with --urdf) is required");
    request.knots = parseVector(a.knots, "--knots").transpose();
  }
  request.durations = parseVector(a.durations, "--durations");
  request.boundary = {parseBoundary(a, cmd)};
  if (a.rest_ends && request.type != tr::ProfileType::CubicSpline) throw Error("--rest-ends: only for --type spline");
  request.spline_end_accelerations = a.rest_ends;
  const double dt = a.dt;
  checkPositive(dt, "--dt");

  // Bad counts, durations and boundary values are reported by the solver, naming the field
  // (knots, durations[i], boundary[0].a0) and the value.
  std::optional<tr::JointTrajectory> traj(tr::solveProfile(request));

  ordered_json out;
  out["type"] = tr::profileTypeName(request.type);
  out["status"] = "ok";
  if (given("--vmax") != given("--amax")) throw Error("--vmax and --amax go together");
  if (given("--scaling") && !given("--vmax")) throw Error("--scaling needs --vmax and --amax");
  if (given("--vmax")) {
    checkPositive(a.vmax, "--vmax");
    checkPositive(a.amax, "--amax");
    tr::TimeScalingRequest limits;
    limits.max_velocity = Eigen::VectorXd::Constant(1, a.vmax);
    limits.max_acceleration = Eigen::VectorXd::Constant(1, a.amax);
    const std::string& mode = a.scaling;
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
    // The samples are streamed one object a line, after the rest (dump(1) ends with "\n}"): a
    // JSON tree of them took about 450 bytes of memory per sample.
    std::string head = out.dump(1);
    head.erase(head.size() - 2);
    std::cout << head << ",\n \"samples\": [";
    bool first = true;
    for (double t : tr::sampleTimes(p.knots(), dt)) {
      const ordered_json sample = {
          {"t", t}, {"position", p.position(t)}, {"velocity", p.velocity(t)}, {"acceleration", p.acceleration(t)}};
      std::cout << (first ? "\n  " : ",\n  ") << sample.dump();
      first = false;
    }
    std::cout << "\n ]\n}\n";
    return out["status"] == "ok" ? 0 : 1;
  }

  // Tip mode: the knots are displacements of the tip from its pose at q0.
  const kinematics::Chain chain = kinematics::Chain::fromUrdfFile(a.urdf);
  tr::CartesianToJointRequest ik;
  ik.dt = dt;
  ik.q0 = given("--q0") ? parseVector(a.q0, "--q0") : Eigen::VectorXd::Zero(chain.dof());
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
  out["joints"] = {{"urdf", a.urdf},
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

}  // namespace

Run addProfileCommand(CLI::App& app) {
  auto a = std::make_shared<ProfileArgs>();
  CLI::App* cmd =
      app.add_subcommand("profile", "a 434/353/five-cubic/spline joint profile (optionally time-scaled) as JSON");
  cmd->footer(
      "Prints JSON: type, durations (after scaling) [s], segments (start, end, coefficients in ascending powers of "
      "the time since the segment's start) and samples (t, position, velocity, acceleration). Tip mode "
      "(--tip-knots with --urdf): the profile is planned on the tip's x, y, z displacements [m] and the output "
      "adds the resolved-rate joint motion (joints).");
  cmd->add_option("--type", a->type, "434, 353, five-cubic or spline");
  cmd->add_option("--knots", a->knots, "knot positions, comma-separated [m or rad]");
  cmd->add_option("--durations", a->durations, "segment durations, comma-separated [s]");
  cmd->add_option("--boundary", a->boundary, "v0,a0,vf,af at the ends (default: zeros) [unit/s, unit/s²]");
  cmd->add_option("--vmax", a->vmax, "velocity limit for time scaling (with --amax) [unit/s]");
  cmd->add_option("--amax", a->amax, "acceleration limit for time scaling (with --vmax) [unit/s²]");
  cmd->add_option("--scaling", a->scaling, "uniform or per-segment (with --vmax and --amax)")->capture_default_str();
  cmd->add_option("--dt", a->dt, "sample period [s]")->capture_default_str();
  cmd->add_flag("--rest-ends", a->rest_ends,
                "spline: also impose the end accelerations (a0, af of --boundary, default 0) with two free points "
                "in the first and last intervals, as the fixed paths through lift-off and set-down do");
  cmd->add_option("--tip-knots", a->tip_knots,
                  "tip knots \"x0,x1,..;y0,..;z0,..\": displacements from the start pose [m]");
  cmd->add_option("--urdf", a->urdf, "robot description for --tip-knots (URDF)");
  cmd->add_option("--q0", a->q0,
                  "start joint positions for --tip-knots (default: zeros), or the inverse-kinematics seed of "
                  "--cartesian (default: the middle of the limits) [m or rad]");
  cmd->add_flag("--cartesian", a->cartesian,
                "tool path mode (thesis sec. 3.3.1): straight lines through --waypoints with blends at --speed, "
                "followed through resolved rate with --urdf (eqs. 5.3-5.5); prints the sampled tip path and joints");
  cmd->add_option("--waypoints", a->tool.waypoints,
                  "--cartesian: tool poses \"x,y,z,roll,pitch,yaw;...\" in the URDF root frame [m, rad]");
  cmd->add_option("--speed", a->tool.speed, "--cartesian: tool speed along the lines (default 0.1) [m/s]");
  cmd->add_option("--angular-speed", a->tool.angular_speed,
                  "--cartesian: tool rotation rate along the lines (default 0.5) [rad/s]");
  cmd->add_option("--blend", a->tool.blend,
                  "--cartesian: blend length at the interior waypoints (default: a quarter of the shortest line) [m]");
  return [a, cmd] { return runProfile(*a, *cmd); };
}

}  // namespace multiarm::cli
