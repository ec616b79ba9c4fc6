#include "multiarm/planning/survey/survey_plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/survey/acquisition_line.hpp"
#include "multiarm/planning/types/phase_clock.hpp"

namespace multiarm::planning::survey {

namespace {

constexpr double kSameConfiguration = 1e-12;  // [m or rad]: a transition that moves nothing is skipped
constexpr double kMetricsStep = 0.01;         // [s]: path-length sampling of the report
constexpr double kPadding = 1e-9;             // [s]: a robot ending this much before its piece is padded at rest

/// Joins pieces (one trajectory per robot each, from t = 0) end to end, each robot held at rest
/// until its piece's longest trajectory ends. Segment coefficients are relative to the segment's
/// start, so shifting a piece in time changes only its knots.
class Composite {
 public:
  explicit Composite(const scene::Scene& scene) {
    for (const scene::Robot& r : scene.robots()) {
      knots_.push_back({0.0});
      coefficients_.emplace_back(static_cast<size_t>(r.dof()));
    }
  }

  /// Appends @p piece; returns its duration [s].
  double append(const trajectory::RobotTrajectories& piece) {
    double duration = 0.0;
    for (const auto& t : piece) duration = std::max(duration, t.duration());
    for (size_t r = 0; r < piece.size(); ++r) {
      const trajectory::JointTrajectory& t = piece[r];
      const double t0 = t.startTime();
      for (int s = 0; s < t.segmentCount(); ++s) {
        knots_[r].push_back(now_ + t.knots()[static_cast<size_t>(s) + 1] - t0);
        for (int j = 0; j < t.dof(); ++j)
          coefficients_[r][static_cast<size_t>(j)].push_back(t.joint(j).coefficients(s));
      }
      if (t.duration() < duration - kPadding) {
        knots_[r].push_back(now_ + duration);
        const Eigen::VectorXd end = t.evaluate(t.endTime()).positions;
        for (int j = 0; j < t.dof(); ++j) {
          coefficients_[r][static_cast<size_t>(j)].push_back(Eigen::VectorXd::Constant(1, end[j]));
        }
      } else {
        knots_[r].back() = now_ + duration;  // the longest trajectories end exactly together
      }
    }
    now_ += duration;
    return duration;
  }

  double now() const { return now_; }

  trajectory::RobotTrajectories trajectories() const {
    trajectory::RobotTrajectories out;
    for (size_t r = 0; r < knots_.size(); ++r) {
      std::vector<trajectory::PiecewisePolynomial> joints;
      for (const auto& c : coefficients_[r]) joints.emplace_back(knots_[r], c);
      out.emplace_back(std::move(joints));
    }
    return out;
  }

 private:
  double now_ = 0.0;
  std::vector<std::vector<double>> knots_;                               // per robot
  std::vector<std::vector<std::vector<Eigen::VectorXd>>> coefficients_;  // per robot, joint, segment
};

std::string lineName(int line) { return "line " + std::to_string(line); }

/// `home` free of collisions and of safety-distance violations, else bad input.
void checkHome(collision::CollisionWorld& world, const scene::Survey& survey) {
  const collision::CollisionResult c = world.collide(survey.home);
  if (!c.valid()) {
    throw Error(survey.where + ".home: in collision: " + world.bodyName(c.first_a) + " and " +
                world.bodyName(c.first_b) + (c.in_collision ? " touch" : " are closer than the safety distance") +
                " (value: the home joint vectors)");
  }
}

/// The rig holds both antennas at every station of @p line: a robot–robot contact or safety
/// violation there is an offset it cannot hold; contact with an obstacle or itself a station it
/// cannot reach.
void checkStationsFree(collision::CollisionWorld& world, const scene::Scene& scene, const scene::Survey& survey,
                       const SurveyLine& line, const AcquisitionLine& motion) {
  const bool co = survey.pattern == scene::SurveyPattern::CommonOffset;
  Eigen::VectorXd q(scene.totalDof());
  for (size_t k = 0; k < line.stations.size(); ++k) {
    for (int r = 0; r < scene.robotCount(); ++r) {
      const scene::Robot& robot = scene.robots()[r];
      q.segment(robot.offset, robot.dof()) = motion.trajectories[r].evaluate(motion.trigger_times[k]).positions;
    }
    const collision::CollisionResult c = world.collide(q);
    if (c.valid()) continue;
    const SurveyStation& s = line.stations[k];
    const std::string at = "at station " + std::to_string(s.trace) + " (line " + std::to_string(s.line) + ", offset " +
                           formatValue(s.offset) + " m) " + world.bodyName(c.first_a) + " and " +
                           world.bodyName(c.first_b);
    const bool robots = c.first_a.isRobot() && c.first_b.isRobot() && c.first_a.robot != c.first_b.robot;
    if (robots) {
      const double d = world.distance(q).robot_robot.distance;
      throw Error(survey.where + (co ? ".offset" : ".offsets.from") +
                  ": the rig cannot hold this offset without touching: " + at + " are " + formatValue(d) +
                  " m apart, the safety distance is " + formatValue(scene.safetyDistance()) +
                  " m (value: " + formatValue(s.offset) + ")");
    }
    throw Error(survey.where + (co ? ".lines" : ".offsets") + ": " + at + " touch (value: (" +
                formatValue(s.midpoint.x()) + ", " + formatValue(s.midpoint.y()) + "))");
  }
}

/// A problem of the scene's robots from @p start to @p goal (composite vectors).
scene::Problem transitionProblem(const scene::Scene& scene, const std::string& name, const Eigen::VectorXd& start,
                                 const Eigen::VectorXd& goal) {
  scene::Problem p;
  p.name = name;
  for (int r = 0; r < scene.robotCount(); ++r) {
    scene::ArmTask task;
    task.start = scene.slice(start, r);
    task.goal = scene.slice(goal, r);
    p.arms.push_back(std::move(task));
  }
  p.start = start;
  p.goal = goal;
  return p;
}

}  // namespace

types::PlanOptions defaultSurveyPlanOptions() {
  types::PlanOptions options;
  options.profile = kDefaultSurveyProfile;
  return options;
}

SurveyResult planSurvey(const scene::Scene& scene, const std::string& name, const SurveyOptions& options) {
  types::PhaseClock clock;
  const scene::Survey& survey = scene.survey(name);
  types::validatePlanOptions(options.plan, scene.robotCount());
  if (options.plan.profile == trajectory::ProfileType::CubicSpline) {
    throw Error(survey.where +
                ": profile 'spline' cannot time survey transitions: its end accelerations are not "
                "zero, so transitions and acquisition lines would not join C2 (use 434, 353, five-cubic or "
                "time-optimal) (value: spline)");
  }
  const std::vector<SurveyLine> lines = surveyLines(survey);
  if (options.from_line < 0 || options.from_line >= static_cast<int>(lines.size())) {
    throw Error(survey.where + ": from_line must be in [0, " + std::to_string(lines.size() - 1) +
                "] (value: " + std::to_string(options.from_line) + ")");
  }

  SurveyResult out;
  out.survey = survey.name;
  out.pattern = survey.pattern;
  out.mode = survey.mode;
  out.from_line = options.from_line;
  types::PlanResult& result = out.plan;
  result.scene = scene.name();
  result.problem = survey.name;
  result.profile = trajectory::profileTypeName(options.plan.profile);
  for (const auto& r : scene.robots()) result.robot_names.push_back(r.name);
  result.report.strategy = types::strategyName(options.plan.strategy);

  collision::CollisionWorld world(scene);
  checkHome(world, survey);
  std::vector<AcquisitionLine> motions;
  for (size_t i = static_cast<size_t>(options.from_line); i < lines.size(); ++i) {
    motions.push_back(acquisitionLine(scene, survey, lines[i], survey.home));
    checkStationsFree(world, scene, survey, lines[i], motions.back());
    for (const SurveyStation& s : lines[i].stations) out.stations.push_back(s);
  }
  clock.lap(result.report, "acquisition_lines");

  // Transitions: home → first line, line → line, last line → home, each a problem for plan().
  Composite composite(scene);
  long transition_queries = 0;
  int time_adjusted = 0, path_modified = 0;
  auto transition = [&](const std::string& what, const Eigen::VectorXd& from, const Eigen::VectorXd& to) -> bool {
    SurveyTransition t;
    t.name = what;
    t.strategy = "none";
    if ((from - to).cwiseAbs().maxCoeff() > kSameConfiguration) {
      const types::PlanResult r =
          plan(scene, transitionProblem(scene, survey.name + ": " + what, from, to), options.plan);
      transition_queries += r.report.collision_checks;
      if (!r.solved()) {
        result.status = r.status;
        result.reason = "transition " + what + ": " + r.reason;
        return false;
      }
      t.strategy = r.report.strategy;
      (r.report.strategy == types::strategyName(types::Strategy::PathModification) ? path_modified : time_adjusted) +=
          1;
      t.duration_s = composite.append(r.trajectories);
    }
    out.transitions.push_back(t);
    return true;
  };
  Eigen::VectorXd at = survey.home;
  bool all_transitions = true;
  for (size_t m = 0; m < motions.size() && all_transitions; ++m) {
    const int line = options.from_line + static_cast<int>(m);
    const std::string from = m == 0 ? "home" : lineName(line - 1);
    all_transitions = transition(from + " -> " + lineName(line), at, motions[m].start);
    if (!all_transitions) break;
    const double t0 = composite.now();
    composite.append(motions[m].trajectories);
    for (double t : motions[m].trigger_times) out.trigger_times.push_back(t0 + t);
    out.figures.acquisition_time_s += motions[m].duration;
    at = motions[m].end;
  }
  all_transitions =
      all_transitions && transition(lineName(static_cast<int>(lines.size()) - 1) + " -> home", at, survey.home);
  result.report.method = std::to_string(time_adjusted) + " transition(s) by time adjustment, " +
                         std::to_string(path_modified) + " by path modification";
  clock.lap(result.report, "transitions");
  out.figures.lines = static_cast<int>(motions.size());
  out.figures.stations = static_cast<int>(out.stations.size());
  result.report.collision_checks = transition_queries;
  if (!all_transitions) {
    result.report.planning_time_s = clock.elapsed();
    return out;
  }

  // One composite trajectory, certified as a whole.
  trajectory::RobotTrajectories trajectories = composite.trajectories();
  const certification::CertificationResult cert =
      certification::certifyTrajectories(world, trajectories, types::certificationFor(options.plan));
  clock.lap(result.report, "certification");
  result.report.collision_checks += cert.distance_queries;
  result.report.certified = cert.certified;
  result.report.min_clearance_m = cert.min_clearance_m;
  out.figures.survey_time_s = composite.now();
  if (!cert.certified) {
    result.status = types::PlanStatus::Failed;
    result.reason = "the composite survey trajectory is not certified: " + cert.violation;
    result.report.planning_time_s = clock.elapsed();
    return out;
  }
  // Path lengths sampled every 10 ms (the default 1 ms costs 0.2 s on a 4-minute survey; peaks stay exact).
  types::fillTrajectoryMetrics(scene, trajectories, result.report, kMetricsStep);
  out.traces = measureTraces(scene, survey, out.stations, out.trigger_times, trajectories);
  out.figures.accuracy = traceAccuracy(survey, out.stations, out.traces);
  result.trajectories = std::move(trajectories);
  result.status = types::PlanStatus::Solved;
  clock.lap(result.report, "traces");
  result.report.planning_time_s = clock.elapsed();
  return out;
}

}  // namespace multiarm::planning::survey
