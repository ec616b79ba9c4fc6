#include "multiarm/planning/survey/acquisition_line.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/inverse_kinematics.hpp"
#include "multiarm/trajectory/cartesian_path.hpp"
#include "multiarm/trajectory/cartesian_to_joint.hpp"

namespace multiarm::planning::survey {

namespace {

constexpr double kPoseTolerance = 1e-9;    // [m] and [rad]: a solved pose
constexpr int kPoseIterations = 30;        // resolved-rate steps of solveToolPose
constexpr double kLimitSlack = 1e-9;       // joint values this far outside a limit count as inside
constexpr double kLineStep = 0.05;         // resolved-rate integration step along a line [m]
constexpr double kAffineTolerance = 1e-7;  // largest departure of the followed joints from q_a + g s [m or rad]
constexpr double kProbeLength = 0.01;      // direction probe of a one-station line [m]
constexpr double kShortestRamp = 0.05;     // shortest run-in or move [s] (a line the joints barely move on)

std::string point(const Eigen::Vector3d& p) {
  return "(" + formatValue(p.x()) + ", " + formatValue(p.y()) + ", " + formatValue(p.z()) + ")";
}

Eigen::Isometry3d toolInWorld(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q) {
  return robot.base * kinematics::forwardKinematics(robot.chain, q).tip_pose;
}

/// "" when @p q is inside the robot's limits, else the first joint outside and its value.
std::string limitBreak(const scene::Robot& robot, const Eigen::VectorXd& q) {
  for (int j = 0; j < robot.dof(); ++j) {
    if (q[j] < robot.lower[j] - kLimitSlack || q[j] > robot.upper[j] + kLimitSlack) {
      return "joint '" + robot.name + "/" + robot.jointNames()[j] + "' would be at " + formatValue(q[j]) +
             ", outside its limits [" + formatValue(robot.lower[j]) + ", " + formatValue(robot.upper[j]) + "]";
    }
  }
  return "";
}

/// One antenna of the line: its robot, its stations, its pose and its joints along the line.
struct Antenna {
  int robot = -1;
  std::string role;  // "transmitter" / "receiver"
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> stations;
  Eigen::VectorXd q_a, g;  // joints at the line's start, and dq/ds along it
};

/// The time law s(t) of a line as a scalar piecewise polynomial under construction.
struct TimeLaw {
  std::vector<double> knots{0.0};
  std::vector<Eigen::VectorXd> coefficients;
  void add(double duration, Eigen::VectorXd c) {
    knots.push_back(knots.back() + duration);
    coefficients.push_back(std::move(c));
  }
  double end() const { return knots.back(); }
};

Eigen::VectorXd coefficients(std::initializer_list<double> c) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(c.size()));
  int i = 0;
  for (double x : c) v[i++] = x;
  return v;
}

class LineBuilder {
 public:
  LineBuilder(const scene::Scene& scene, const scene::Survey& survey, const SurveyLine& line,
              const Eigen::Ref<const Eigen::VectorXd>& reference)
      : scene_(scene), survey_(survey), line_(line), reference_(reference) {
    reach_key_ = survey.pattern == scene::SurveyPattern::CommonOffset ? "lines" : "offsets";
  }

  AcquisitionLine build() {
    if (line_.stations.empty()) fail(reach_key_, "line " + std::to_string(line_.index) + " has no station", "");
    antennas_[0] = antenna(survey_.transmitter, "transmitter", line_.transmitter_direction);
    antennas_[1] = antenna(survey_.receiver, "receiver", line_.receiver_direction);
    checkStations();
    const bool continuous = survey_.mode == scene::SurveyMode::Continuous;
    if (continuous || survey_.speed > 0.0) checkSpeed(survey_.speed);
    AcquisitionLine out;
    TimeLaw law;
    if (continuous) {
      continuousLaw(law, out);
    } else {
      stepLaw(law, out);
    }
    for (Antenna& a : antennas_) followLine(a, out.run_in);
    out.duration = law.end();
    for (int r = 0; r < scene_.robotCount(); ++r) out.trajectories.push_back(robotTrajectory(r, law));
    out.start = Eigen::VectorXd(scene_.totalDof());
    out.end = out.start;
    for (int r = 0; r < scene_.robotCount(); ++r) {
      const auto& robot = scene_.robots()[r];
      out.start.segment(robot.offset, robot.dof()) = out.trajectories[r].evaluate(0.0).positions;
      out.end.segment(robot.offset, robot.dof()) = out.trajectories[r].evaluate(out.duration).positions;
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& value) const {
    throw Error(survey_.where + "." + key + ": " + what + (value.empty() ? "" : " (value: " + value + ")"));
  }

  const scene::Robot& robotOf(const Antenna& a) const { return scene_.robots()[a.robot]; }
  Eigen::VectorXd home(int r) const { return scene_.slice(reference_, r); }

  Antenna antenna(int robot, const char* role, const Eigen::Vector3d& direction) const {
    Antenna a;
    a.robot = robot;
    a.role = role;
    a.direction = direction;
    a.orientation = surveyToolOrientation(scene_.robots()[robot], home(robot));
    for (const SurveyStation& s : line_.stations) a.stations.push_back(role[0] == 't' ? s.transmitter : s.receiver);
    return a;
  }

  /// Every station over the surface and within reach of both antennas (named at the first that is not).
  void checkStations() {
    const scene::Obstacle& surface = scene_.obstacles()[survey_.surface];
    const Eigen::Vector3d half = 0.5 * surface.shape.size;
    for (Antenna& a : antennas_) {
      const scene::Robot& robot = robotOf(a);
      Eigen::VectorXd seed = home(a.robot), q;
      for (size_t k = 0; k < a.stations.size(); ++k) {
        const SurveyStation& s = line_.stations[k];
        const std::string where = "station " + std::to_string(s.trace) + " (line " + std::to_string(s.line) +
                                  ") puts the " + a.role + " antenna at " + point(a.stations[k]);
        const Eigen::Vector3d local = surface.pose.inverse() * a.stations[k];
        if (std::abs(local.x()) > half.x() || std::abs(local.y()) > half.y()) {
          fail(reach_key_, where + ", not over the surface '" + surface.name + "'", midpoint(s));
        }
        if (!solveToolPose(robot, a.stations[k], a.orientation, seed, q)) {
          const std::string why = limitBreak(robot, q);
          fail(reach_key_,
               where + ", outside what robot '" + robot.name + "' can reach level" + (why.empty() ? "" : ": " + why),
               midpoint(s));
        }
        if (k == 0) a.q_a = q;
        seed = q;
      }
      // dq/ds from the line's ends (a one-station line: a short probe along its direction).
      const double span = std::max(line_.along.back(), kProbeLength);
      Eigen::VectorXd q_end;
      if (!solveToolPose(robot, a.stations.front() + span * a.direction, a.orientation, a.q_a, q_end)) {
        q_end = q;  // only a one-station line can get here; its direction then does not matter
      }
      a.g = line_.along.back() > 0.0 ? (q - a.q_a) / span : (q_end - a.q_a) / span;
    }
  }

  std::string midpoint(const SurveyStation& s) const {
    return "(" + formatValue(s.midpoint.x()) + ", " + formatValue(s.midpoint.y()) + ")";
  }

  void checkSpeed(double v) const {
    for (const Antenna& a : antennas_) {
      const scene::Robot& robot = robotOf(a);
      for (int j = 0; j < robot.dof(); ++j) {
        const double need = std::abs(a.g[j]) * v;
        if (need > robot.velocity[j]) {
          fail("speed",
               "the " + a.role + " antenna at this speed needs joint '" + robot.name + "/" + robot.jointNames()[j] +
                   "' at " + formatValue(need) + ", above its velocity limit " + formatValue(robot.velocity[j]),
               formatValue(v));
        }
      }
    }
  }

  /// max over both antennas' joints of f(|g_j|, limits of j).
  template <typename F>
  double worst(F f) const {
    double out = 0.0;
    for (const Antenna& a : antennas_) {
      const scene::Robot& robot = robotOf(a);
      for (int j = 0; j < robot.dof(); ++j) {
        const double g = std::abs(a.g[j]);
        if (g > 0.0) out = std::max(out, f(g, robot.velocity[j], robot.acceleration[j], robot.jerk[j]));
      }
    }
    return out;
  }

  // Run-in: s̈ = 6v τ(T−τ)/T³ from rest to v (peak s̈ 1.5 v/T, peak jerk 6 v/T², d = vT/2);
  // constant v over the stations; the run-out mirrors the run-in.
  void continuousLaw(TimeLaw& law, AcquisitionLine& out) const {
    const double v = survey_.speed;
    const double T_limits = worst([&](double g, double, double a, double j) {
      return std::max(1.5 * g * v / (kSurveyLimitShare * a), std::sqrt(6.0 * g * v / (kSurveyLimitShare * j)));
    });
    const double T = std::max(kShortestRamp, T_limits);
    const double d = 0.5 * v * T;
    const double cruise = line_.along.back() / v;
    law.add(T, coefficients({0.0, 0.0, 0.0, v / (T * T), -v / (2.0 * T * T * T)}));
    if (cruise > 0.0) law.add(cruise, coefficients({d, v}));
    law.add(T, coefficients({d + line_.along.back(), v, 0.0, -v / (T * T), v / (2.0 * T * T * T)}));
    for (double along : line_.along) out.trigger_times.push_back(T + along / v);
    out.run_in = d;
  }

  // Dwell at each station (trigger in its middle), quintic rest-to-rest moves between them:
  // s = d(10x³ − 15x⁴ + 6x⁵), peak ṡ 15d/8T, s̈ 10d/(√3 T²), jerk 60 d/T³.
  void stepLaw(TimeLaw& law, AcquisitionLine& out) const {
    const double dwell = survey_.dwell;
    for (size_t k = 0; k < line_.along.size(); ++k) {
      const double s0 = line_.along[k];
      if (k > 0) {
        const double d = s0 - line_.along[k - 1];
        double T = kShortestRamp;
        T = std::max(T, worst([&](double g, double vmax, double a, double j) {
                       return std::max({15.0 / 8.0 * g * d / (kSurveyLimitShare * vmax),
                                        std::sqrt(10.0 / std::sqrt(3.0) * g * d / (kSurveyLimitShare * a)),
                                        std::cbrt(60.0 * g * d / (kSurveyLimitShare * j))});
                     }));
        if (survey_.speed > 0.0) T = std::max(T, 15.0 / 8.0 * d / survey_.speed);
        const double s_prev = line_.along[k - 1];
        law.add(T, coefficients({s_prev, 0.0, 0.0, 10.0 * d / std::pow(T, 3), -15.0 * d / std::pow(T, 4),
                                 6.0 * d / std::pow(T, 5)}));
      }
      out.trigger_times.push_back(law.end() + 0.5 * dwell);
      law.add(dwell, coefficients({s0}));
    }
    out.run_in = 0.0;
  }

  /// Follows the antenna's straight tool line (run-in start to run-out end) by resolved rate
  /// (cartesianToJoint) and checks that the joints are q_a + g s along it, inside their limits.
  void followLine(Antenna& a, double run_in) const {
    const scene::Robot& robot = robotOf(a);
    const Eigen::Vector3d p_a = a.stations.front() - run_in * a.direction;
    const double length = line_.along.back() + 2.0 * run_in;
    const Eigen::Vector3d p_b = p_a + length * a.direction;
    const std::string line = "line " + std::to_string(line_.index);
    Eigen::VectorXd q_a;
    if (!solveToolPose(robot, p_a, a.orientation, a.q_a, q_a)) {
      const std::string why = limitBreak(robot, q_a);
      fail(reach_key_,
           "the run-in of " + line + " starts the " + a.role + " antenna at " + point(p_a) + ", outside what robot '" +
               robot.name + "' can reach level" + (why.empty() ? "" : ": " + why),
           point(p_a));
    }
    a.q_a = q_a;
    if (length <= 0.0) {
      a.g = Eigen::VectorXd::Zero(robot.dof());
      return;
    }
    Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
    from.linear() = to.linear() = a.orientation;
    from.translation() = p_a;
    to.translation() = p_b;
    const int steps = std::max(2, static_cast<int>(std::ceil(length / kLineStep)));
    // A nominal 1 m/s along the line: the path is followed in s; the time law comes after.
    const trajectory::CartesianPath path({robot.base.inverse() * from, robot.base.inverse() * to}, {length});
    trajectory::CartesianToJointRequest request;
    request.q0 = q_a;
    request.dt = length / steps;
    request.start_tolerance = 1e-6;
    const trajectory::CartesianToJointResult followed = trajectory::cartesianToJoint(robot.chain, path, request);
    const auto& qs = followed.joints.positions;
    a.g = (qs.back() - q_a) / length;
    for (size_t k = 0; k < qs.size(); ++k) {
      const double s = std::min(length, followed.times[k]);
      const std::string why = limitBreak(robot, qs[k]);
      if (!why.empty() || !followed.joints.reachable) {
        fail(reach_key_,
             line + " takes the " + a.role + " antenna to " + point(p_a + s * a.direction) + ", outside what robot '" +
                 robot.name + "' can reach level" + (why.empty() ? "" : ": " + why),
             point(p_a + s * a.direction));
      }
      const double departure = (qs[k] - (q_a + a.g * s)).cwiseAbs().maxCoeff();
      if (departure > kAffineTolerance) {
        fail(a.role,
             "robot '" + robot.name + "' is not a gantry: its joints along a straight level tool line depart by " +
                 formatValue(departure) + " from a straight joint line (surveys need prismatic axes and a held wrist)",
             robot.name);
      }
    }
  }

  trajectory::JointTrajectory robotTrajectory(int r, const TimeLaw& law) const {
    const scene::Robot& robot = scene_.robots()[r];
    const Antenna* a = nullptr;
    for (const Antenna& x : antennas_) a = x.robot == r ? &x : a;
    std::vector<trajectory::PiecewisePolynomial> joints;
    for (int j = 0; j < robot.dof(); ++j) {
      std::vector<Eigen::VectorXd> c;
      for (const Eigen::VectorXd& s : law.coefficients) {
        if (a == nullptr) {
          c.push_back(coefficients({reference_[robot.offset + j]}));
        } else {
          Eigen::VectorXd q = a->g[j] * s;
          q[0] += a->q_a[j];
          c.push_back(std::move(q));
        }
      }
      joints.emplace_back(law.knots, std::move(c));
    }
    return trajectory::JointTrajectory(std::move(joints));
  }

  const scene::Scene& scene_;
  const scene::Survey& survey_;
  const SurveyLine& line_;
  Eigen::VectorXd reference_;
  std::string reach_key_;
  Antenna antennas_[2];
};

}  // namespace

Eigen::Matrix3d surveyToolOrientation(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& home) {
  const Eigen::Matrix3d R = toolInWorld(robot, home).linear();
  return Eigen::Quaterniond::FromTwoVectors(R.col(2), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
}

bool solveToolPose(const scene::Robot& robot, const Eigen::Vector3d& position, const Eigen::Matrix3d& orientation,
                   const Eigen::Ref<const Eigen::VectorXd>& seed, Eigen::VectorXd& q) {
  q = seed;
  const Eigen::Matrix3d to_root = robot.base.linear().transpose();
  for (int it = 0; it < kPoseIterations; ++it) {
    const Eigen::Isometry3d tool = toolInWorld(robot, q);
    const Eigen::Vector3d dp = position - tool.translation();
    const Eigen::AngleAxisd turn(orientation * tool.linear().transpose());
    const Eigen::Vector3d dr = turn.angle() * turn.axis();
    if (dp.norm() < kPoseTolerance && dr.norm() < kPoseTolerance) return limitBreak(robot, q).empty();
    kinematics::SpatialVector twist;
    twist << to_root * dr, to_root * dp;
    q += kinematics::resolvedRate(robot.chain, q, twist).joint_velocity;
  }
  return false;
}

AcquisitionLine acquisitionLine(const scene::Scene& scene, const scene::Survey& survey, const SurveyLine& line,
                                const Eigen::Ref<const Eigen::VectorXd>& reference) {
  return LineBuilder(scene, survey, line, reference).build();
}

}  // namespace multiarm::planning::survey
