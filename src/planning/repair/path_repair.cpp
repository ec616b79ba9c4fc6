#include "multiarm/planning/repair/path_repair.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/state_conversion.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"
#include "multiarm/planning/ompl/time_limit.hpp"
#include "multiarm/planning/smoothing/composite_smoothing.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::repair {
namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

/// The goal region of a local connection: the exit state itself (planners that end near the
/// goal get the exact exit appended when the last step to it is valid).
constexpr double kGoalThreshold = 1e-9;
/// Simplification budget: passes of shortcut + vertex reduction, shortcut attempts per pass,
/// and consecutive failed attempts that end a pass.
constexpr int kSimplifyPasses = 6;
constexpr unsigned int kShortcutSteps = 40;
constexpr unsigned int kShortcutEmptySteps = 10;
/// Shortcut end points closer to a vertex than this fraction of the path length are snapped to
/// it (OMPL's default is 0.005). Fewer near-duplicate vertices: each is a rest of the smoothed
/// motion and one more segment to certify (measured: shorter makespans and half the checks).
constexpr double kShortcutSnap = 0.05;

/// Holds the joints @p hold that have the same value at @p a and @p b (a wrist the fixed paths
/// do not turn in this window) at that value on every interior vertex of @p path, when the
/// motion validator accepts every segment of the result (all vertices at once, else vertex by
/// vertex where both of its segments stay valid). A planner's random samples leave such joints
/// wandering, which lengthens the motion and makes every later certified check of it costlier.
void holdUnchangedJoints(const ob::SpaceInformation& si, const std::vector<int>& hold, const Eigen::VectorXd& a,
                         const Eigen::VectorXd& b, og::PathGeometric& path) {
  const std::size_t n = path.getStateCount();
  if (n < 3) return;
  const ompl::CompositeSpace& space = ompl::compositeSpace(si);
  og::PathGeometric candidate(path);
  bool changed = false;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    auto q = space.view(candidate.getState(i));
    for (const int j : hold) {
      if (a[j] != b[j]) continue;
      changed |= q[j] != a[j];
      q[j] = a[j];
    }
  }
  if (!changed) return;
  bool all_valid = true;
  for (std::size_t i = 0; i + 1 < n && all_valid; ++i)
    all_valid = si.checkMotion(candidate.getState(i), candidate.getState(i + 1));
  if (all_valid) {
    path = candidate;
    return;
  }
  // Not all at once: vertex by vertex, each kept where both its segments stay valid (a wrist
  // that must be held, e.g. under a tool orientation tolerance, then wanders at fewest vertices).
  for (std::size_t i = 1; i + 1 < n; ++i) {
    og::PathGeometric trial(path);
    auto q = space.view(trial.getState(i));
    for (const int j : hold) {
      if (a[j] == b[j]) q[j] = a[j];
    }
    if (si.checkMotion(trial.getState(i - 1), trial.getState(i)) &&
        si.checkMotion(trial.getState(i), trial.getState(i + 1))) {
      path = trial;
    }
  }
}

/// Plans a certified composite connection from @p a to @p b; the interior waypoints (without a
/// and b) on success. @p stop is the whole call's condition (the time limit): once it holds the
/// connection fails (the simplification is not cut short, so a result never depends on time).
bool connect(const ob::SpaceInformationPtr& si, const std::string& planner_name, const Eigen::VectorXd& a,
             const Eigen::VectorXd& b, const ob::PlannerTerminationCondition& ptc,
             const ob::PlannerTerminationCondition& stop, const PathModificationOptions& options,
             std::vector<Eigen::VectorXd>& interior) {
  ob::ScopedState<> start = ompl::makeState(si, a);
  ob::ScopedState<> goal = ompl::makeState(si, b);
  // The direct segment first: no planner needed when it is free.
  if (si->checkMotion(start.get(), goal.get())) {
    interior.clear();
    return true;
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, kGoalThreshold);
  ob::PlannerPtr planner = ompl::makePlanner(si, planner_name);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return false;
  auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
  if (!path || path->getStateCount() < 2 || stop()) return false;
  // Make both ends exact (planners may stop within the goal threshold).
  if (si->distance(path->getState(path->getStateCount() - 1), goal.get()) > 0.0) {
    if (!si->checkMotion(path->getState(path->getStateCount() - 1), goal.get())) return false;
    path->append(goal.get());
  }
  if (si->distance(path->getState(0), start.get()) > 0.0) return false;
  if (options.simplify && path->getStateCount() > 2) {
    og::PathSimplifier simplifier(si);
    // Bounded, deterministic passes (no wall-clock loop, so the result does not depend on the
    // machine's speed): vertex reduction, the held joints, then shortcuts between points
    // inside segments, which pull a planner's random vertex towards the straight connection,
    // until nothing changes.
    simplifier.reduceVertices(*path);
    if (!options.hold_joints.empty()) holdUnchangedJoints(*si, options.hold_joints, a, b, *path);
    for (int pass = 0; pass < kSimplifyPasses; ++pass) {
      const bool shortened = simplifier.shortcutPath(*path, kShortcutSteps, kShortcutEmptySteps, 1.0, kShortcutSnap);
      const bool reduced = simplifier.reduceVertices(*path, 0, 0, 1.0);
      if (stop()) return false;
      if (!shortened && !reduced) break;
    }
  }
  interior.clear();
  for (std::size_t i = 1; i + 1 < path->getStateCount(); ++i)
    interior.push_back(ompl::stateVector(*si->getStateSpace(), path->getState(i)));
  return true;
}

}  // namespace

PathModificationResult modifyPath(const ob::SpaceInformationPtr& si, const SynchronousPath& original,
                                  const std::string& planner, const ob::PlannerTerminationCondition& ptc,
                                  const PathModificationOptions& options) {
  if (!si) throw Error("path modification: the space information is null");
  const int M = static_cast<int>(original.states.size());
  if (M < 2) throw Error("path modification: the original path has " + std::to_string(M) + " samples, need >= 2");
  ompl::checkPlannerName(planner, "path modification planner");  // before any work (throws multiarm::Error)
  if (options.widen_step < 1 || options.max_widenings < 0) {
    throw Error("path modification: widen_step = " + std::to_string(options.widen_step) +
                ", max_widenings = " + std::to_string(options.max_widenings) + " (need >= 1 and >= 0)");
  }

  for (const int j : options.hold_joints) {
    if (j < 0 || j >= static_cast<int>(original.states.front().size())) {
      throw Error("path modification option hold_joints: index " + std::to_string(j) + " is not a joint of the " +
                  std::to_string(original.states.front().size()) + "-joint composite space");
    }
  }

  PathModificationResult result;
  const ConflictWindowResult found = findConflictWindows(*si, original);
  result.windows = found.windows;
  if (ptc()) {  // the windows' motion checks took the whole time limit
    result.reason = "the time limit passed while finding the conflict windows";
    return result;
  }
  if (!found.start_valid || !found.goal_valid) {
    result.reason = std::string("the ") + (!found.start_valid ? "start" : "goal") +
                    " state is in collision or closer than the safety distance";
    return result;
  }

  std::vector<Eigen::VectorXd>& out = result.waypoints;
  out.push_back(original.states.front());
  int last = 0;  // last original sample appended
  const auto& W = found.windows;
  bool local_ok = true;
  for (std::size_t i = 0; i < W.size() && local_ok;) {
    std::size_t j = i;
    bool repaired = false;
    for (int widen = 0; widen <= options.max_widenings && !repaired && !ptc(); ++widen) {
      const int a = std::max(last, W[i].entry - widen * options.widen_step);
      int b = std::min(M - 1, W[j].exit + widen * options.widen_step);
      while (j + 1 < W.size() && W[j + 1].entry < b) {
        ++j;
        b = std::max(b, W[j].exit);
      }
      std::vector<Eigen::VectorXd> interior;
      ++result.planner_calls;
      // One attempt may use attempt_time_s; the rest is kept for widenings and the fallback.
      const ob::PlannerTerminationCondition attempt =
          ob::plannerOrTerminationCondition(ptc, ompl::timeLimitCondition(options.attempt_time_s));
      if (connect(si, planner, original.states[static_cast<std::size_t>(a)],
                  original.states[static_cast<std::size_t>(b)], attempt, ptc, options, interior)) {
        for (int k = last + 1; k <= a; ++k) out.push_back(original.states[static_cast<std::size_t>(k)]);
        PathRepair repair;
        repair.entry = a;
        repair.exit = b;
        repair.widenings = widen;
        repair.first_waypoint = static_cast<int>(out.size()) - 1;
        for (auto& q : interior) out.push_back(std::move(q));
        out.push_back(original.states[static_cast<std::size_t>(b)]);
        repair.last_waypoint = static_cast<int>(out.size()) - 1;
        result.repairs.push_back(repair);
        last = b;
        repaired = true;
      }
    }
    if (!repaired) local_ok = false;
    i = j + 1;
  }
  if (local_ok) {
    for (int k = last + 1; k < M; ++k) out.push_back(original.states[static_cast<std::size_t>(k)]);
    result.solved = true;
    return result;
  }

  // Fallback: the whole motion, start to goal, in the composite space.
  result.fallback = true;
  result.repairs.clear();
  out.clear();
  std::vector<Eigen::VectorXd> interior;
  ++result.planner_calls;
  if (!ptc() && connect(si, planner, original.states.front(), original.states.back(), ptc, ptc, options, interior)) {
    out.push_back(original.states.front());
    for (auto& q : interior) out.push_back(std::move(q));
    out.push_back(original.states.back());
    result.solved = true;
    return result;
  }
  result.reason = "planner " + planner +
                  " found no certified composite path (local repairs and start-to-goal) within the time limit";
  return result;
}

int flowThroughRests(const ob::SpaceInformation& si, std::vector<Eigen::VectorXd>& waypoints) {
  const ompl::CompositeSpace& space = ompl::compositeSpace(si);
  const int K = static_cast<int>(waypoints.size());
  int changed = 0;
  for (int arm = 0; arm < space.armCount(); ++arm) {
    const int offset = space.arm(arm).offset, dof = space.arm(arm).dof();
    const auto part = [&](int k) { return waypoints[static_cast<std::size_t>(k)].segment(offset, dof); };
    for (int a = 1; a + 1 < K; ++a) {
      // Moves into waypoint a, stays there up to b > a, moves out of b.
      if (part(a) == part(a - 1) || part(a + 1) != part(a)) continue;
      int b = a + 1;
      while (b + 1 < K && part(b + 1) == part(a)) ++b;
      if (b + 1 >= K) break;  // rests until the end: not an interior rest
      std::vector<double> along{0.0};
      for (int k = a; k <= b + 1; ++k) {
        along.push_back(along.back() +
                        (waypoints[static_cast<std::size_t>(k)] - waypoints[static_cast<std::size_t>(k - 1)]).norm());
      }
      std::vector<Eigen::VectorXd> trial(waypoints.begin() + (a - 1), waypoints.begin() + (b + 2));
      const Eigen::VectorXd from = part(a - 1), to = part(b + 1);
      for (int k = a; k <= b; ++k) {
        const double lambda = along[static_cast<std::size_t>(k - a + 1)] / along.back();
        trial[static_cast<std::size_t>(k - a + 1)].segment(offset, dof) = from + lambda * (to - from);
      }
      bool valid = true;
      ob::ScopedState<> s0(si.getStateSpace()), s1(si.getStateSpace());
      space.view(s0.get()) = trial.front();
      for (std::size_t k = 1; k < trial.size() && valid; ++k) {
        space.view(s1.get()) = trial[k];
        valid = si.checkMotion(s0.get(), s1.get());
        std::swap(s0, s1);
      }
      if (valid) {
        std::copy(trial.begin() + 1, trial.end() - 1, waypoints.begin() + a);
        ++changed;
      }
      a = b;
    }
  }
  return changed;
}

int shortcutWaypoints(const ob::SpaceInformation& si, std::vector<Eigen::VectorXd>& waypoints,
                      const types::Deadline& deadline) {
  const int K = static_cast<int>(waypoints.size());
  if (K < 3 || deadline.passed()) return 0;
  ob::ScopedState<> from(si.getStateSpace()), to(si.getStateSpace());
  const ompl::CompositeSpace& space = ompl::compositeSpace(si);
  std::vector<Eigen::VectorXd> kept{waypoints.front()};
  auto valid = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    space.view(from.get()) = a;
    space.view(to.get()) = b;
    return si.checkMotion(from.get(), to.get());
  };
  const auto at = [&](int k) -> const Eigen::VectorXd& { return waypoints[static_cast<std::size_t>(k)]; };
  int i = 0;
  while (i + 1 < K) {
    if (deadline.passed()) {
      // Out of time: the rest of the path as it was (its segments were accepted already).
      kept.insert(kept.end(), waypoints.begin() + i + 1, waypoints.end());
      break;
    }
    // Reach as far along the path from waypoint i as one certified straight segment does: the
    // reach doubles while its segment is accepted (the last waypoint is tried once the doubling
    // passes it), then a bisection between the last accepted and the first rejected one. A
    // certified check costs about its length, so this costs a few path lengths, where trying
    // every later waypoint in turn cost one per waypoint kept (head_on seed 1: 14 M instructions).
    int reach = i + 1, rejected = K;
    for (int step = 2; reach + 1 < K; step *= 2) {
      const int j = std::min(i + step, K - 1);
      if (!valid(at(i), at(j))) {
        rejected = j;
        break;
      }
      reach = j;
    }
    while (rejected - reach > 1) {
      const int mid = (reach + rejected) / 2;
      if (valid(at(i), at(mid))) {
        reach = mid;
      } else {
        rejected = mid;
      }
    }
    kept.push_back(at(reach));
    i = reach;
  }
  // Two corners joined by one segment become one corner where the validator accepts it: the
  // segment's two ends are replaced by the point nearest to both neighbouring lines (where they
  // would meet), else by the segment's midpoint (cutting both corners). A short segment between
  // two corners caps both blends at a share of it; one corner gets the longer blend of the two.
  for (bool merged = true; merged && kept.size() > 3 && !deadline.passed();) {
    merged = false;
    for (std::size_t k = 1; k + 2 < kept.size(); ++k) {
      const Eigen::VectorXd &p0 = kept[k - 1], &a = kept[k], &b = kept[k + 1], &p3 = kept[k + 2];
      std::vector<Eigen::VectorXd> candidates;
      // Lines a + t u (u along p0 → a) and b + r v (v along b → p3): the mid point of their
      // common perpendicular, when it lies ahead of a and behind b.
      const Eigen::VectorXd u = (a - p0).normalized(), v = (p3 - b).normalized(), w = a - b;
      const double uv = u.dot(v), den = 1.0 - uv * uv;
      if (den > 1e-6) {
        const double t = (uv * v.dot(w) - u.dot(w)) / den, r = (v.dot(w) - uv * u.dot(w)) / den;
        if (t > 0.0 && r < 0.0) candidates.push_back(0.5 * ((a + t * u) + (b + r * v)));
      }
      candidates.push_back(0.5 * (a + b));
      for (const Eigen::VectorXd& m : candidates) {
        if (valid(p0, m) && valid(m, p3)) {
          kept[k] = m;
          kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(k) + 1);
          merged = true;
          break;
        }
      }
    }
  }
  // A short first or last segment (a set-down after the transfer) caps the blend at its corner
  // by its length: the corner slides back along the longer segment before it (and the first
  // corner forward along the one after it), halfway or a quarter of the way, where the
  // lengthened end segment is accepted (the shortened one is part of an accepted one).
  const std::size_t n = kept.size();
  for (const bool last : {false, true}) {
    if (n < 3 || deadline.passed()) break;
    const std::size_t end = last ? n - 1 : 0, corner = last ? n - 2 : 1, far = last ? n - 3 : 2;
    if ((kept[end] - kept[corner]).norm() >= (kept[far] - kept[corner]).norm()) continue;
    for (const double lambda : {0.5, 0.25}) {
      const Eigen::VectorXd m = kept[corner] + lambda * (kept[far] - kept[corner]);
      if (valid(kept[end], m)) {
        kept[corner] = m;
        break;
      }
    }
  }
  const int removed = K - static_cast<int>(kept.size());
  waypoints = std::move(kept);
  return removed;
}

std::vector<char> restAtPlannerCorners(const PathModificationResult& result) {
  std::vector<char> stops(result.waypoints.size(), result.fallback ? 1 : 0);
  for (const PathRepair& repair : result.repairs) {
    for (int w = repair.first_waypoint; w <= repair.last_waypoint; ++w) stops[static_cast<std::size_t>(w)] = 1;
  }
  return stops;
}

std::vector<int> revoluteJointIndices(const scene::Scene& scene) {
  std::vector<int> out;
  for (const scene::Robot& robot : scene.robots()) {
    const auto& joints = robot.chain.dofJoints();
    for (int j = 0; j < robot.dof(); ++j) {
      if (!joints[static_cast<std::size_t>(j)].prismatic) out.push_back(robot.offset + j);
    }
  }
  return out;
}

}  // namespace multiarm::planning::repair
