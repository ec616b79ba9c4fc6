// multiarm.plan(), PlanResult, check(): the planning facade and the independent re-check.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include <optional>
#include <vector>

#include "bindings.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/io/trajectory_check.hpp"
#include "multiarm/planning/plan.hpp"
#include "plan_handles.hpp"

namespace multiarm::python {

namespace {

/// The CLI's sample period of written trajectories [s] (`multiarm plan --dt`).
constexpr double kDefaultSamplePeriod = 0.01;

std::vector<double> column(const nlohmann::json& points, const char* key, std::size_t k) {
  std::vector<double> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(p[key][k].get<double>());
  return out;
}

// {robot: {'t', 'positions', 'velocities', 'accelerations'}}: the points of the trajectory
// JSON (io::planToJson, what `multiarm plan --out` writes), as numpy arrays (samples x joints).
py::dict sample(const PlanHandle& h, double dt) {
  if (!h.result.solved()) {
    throw Error("sample: the plan is " + std::string(planning::types::toString(h.result.status)) +
                ", it has no trajectory (reason: " + h.result.reason + ")");
  }
  const nlohmann::json doc = io::planToJson(h.result, io::sceneJointNames(*h.scene), dt);
  py::dict out;
  for (const auto& robot : doc["robots"]) {
    const nlohmann::json& points = robot["points"];
    const std::size_t n = points.size(), dof = robot["joint_names"].size();
    py::array_t<double> t(static_cast<py::ssize_t>(n));
    auto tv = t.mutable_unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) tv(static_cast<py::ssize_t>(i)) = points[i]["t"].get<double>();
    py::dict r;
    r["t"] = t;
    for (const char* key : {"positions", "velocities", "accelerations"}) {
      py::array_t<double> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(dof)});
      auto av = a.mutable_unchecked<2>();
      for (std::size_t k = 0; k < dof; ++k) {
        const std::vector<double> c = column(points, key, k);
        for (std::size_t i = 0; i < n; ++i) av(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) = c[i];
      }
      r[key] = a;
    }
    out[py::str(robot["name"].get<std::string>())] = r;
  }
  return out;
}

planning::types::PlanOptions planOptions(const std::string& strategy, const std::string& profile,
                                         const std::string& planner, long long seed, double time_limit,
                                         const std::string& schedule, double blend_tolerance, double velocity_scaling,
                                         double acceleration_scaling, double jerk_scaling,
                                         const std::string& path_timing) {
  planning::types::PlanOptions o;
  o.strategy = planning::types::parseStrategy(strategy, "strategy");
  o.profile = trajectory::parseProfileType(profile, "profile");
  o.planner = planner;
  o.seed = checkedSeed(seed);
  o.time_limit_s = time_limit;
  o.time_adjustment.schedule = planning::types::parseScheduleMethod(schedule, "schedule");
  o.blend_tolerance = blend_tolerance;
  // The CLI's --path-timing words (plan_command.cpp).
  if (path_timing != "smooth" && path_timing != "time-optimal")
    throw Error("path_timing: must be smooth or time-optimal, got '" + path_timing + "'");
  o.smooth_path_timing = path_timing == "smooth";
  o.path_modification_scaling = {velocity_scaling, acceleration_scaling, jerk_scaling};
  planning::types::validateLimitScaling(o.path_modification_scaling, "scaling");
  return o;
}

}  // namespace

std::uint32_t checkedSeed(long long seed) {
  if (seed < 0 || seed > 0xffffffffLL) throw Error("seed: must be in [0, 4294967295], got " + std::to_string(seed));
  return static_cast<std::uint32_t>(seed);
}

void bindPlanResult(py::module_& m) {
  py::enum_<planning::types::PlanStatus>(m, "PlanStatus", "Outcome of a planning call (the JSON's `status` words).")
      .value("solved", planning::types::PlanStatus::Solved)
      .value("no_solution", planning::types::PlanStatus::NoSolution)
      .value("failed", planning::types::PlanStatus::Failed);

  py::class_<PlanHandle>(m, "PlanResult", "The result of plan(): status, reason, trajectories and report.")
      .def_property_readonly("status", [](const PlanHandle& h) { return h.result.status; })
      .def_property_readonly("solved", [](const PlanHandle& h) { return h.result.solved(); })
      .def_property_readonly("reason", [](const PlanHandle& h) { return h.result.reason; })
      .def_property_readonly(
          "collision_type",
          [](const PlanHandle& h) { return std::string(collision::toString(h.result.collision_type)); })
      .def_property_readonly("scene", [](const PlanHandle& h) { return h.result.scene; })
      .def_property_readonly("problem", [](const PlanHandle& h) { return h.result.problem; })
      .def_property_readonly("profile", [](const PlanHandle& h) { return h.result.profile; })
      .def_property_readonly("robot_names", [](const PlanHandle& h) { return h.result.robot_names; })
      .def_property_readonly(
          "report",
          [](const PlanHandle& h) {
            return toPython(io::planToJson(h.result, *h.scene, kDefaultSamplePeriod)["report"]);
          },
          "the trajectory JSON's report (planning_time_s, makespan_s, min_clearance_m, certified, joint_limits, ...) "
          "as a dict, with the keys `multiarm plan --out` writes")
      .def(
          "positions_at", [](const PlanHandle& h, double t) { return h.result.positionsAt(t); }, py::arg("t"),
          "composite joint vector (all robots, scene order) at time t [s]")
      .def("sample", &sample, py::arg("dt") = kDefaultSamplePeriod,
           "{robot: {'t', 'positions', 'velocities', 'accelerations'}} every dt seconds and at the end: the "
           "samples `multiarm plan --out` writes")
      .def(
          "to_json", [](const PlanHandle& h, double dt) { return toPython(io::planToJson(h.result, *h.scene, dt)); },
          py::arg("dt") = kDefaultSamplePeriod, "the trajectory JSON document (docs/io.md) as a dict")
      .def(
          "save",
          [](const PlanHandle& h, const std::filesystem::path& path, double dt) {
            io::writeFileAtomically(path.string(), io::planToJson(h.result, *h.scene, dt).dump(1) + "\n");
          },
          py::arg("path"), py::arg("dt") = kDefaultSamplePeriod,
          "writes the trajectory JSON as `multiarm plan --out` does (whole: temporary file, then rename)")
      .def("__repr__", [](const PlanHandle& h) {
        return "<multiarm.PlanResult " + h.result.problem + ": " + planning::types::toString(h.result.status) + ">";
      });
}

void bindPlan(py::module_& m) {
  bindPlanResult(m);
  const planning::types::PlanOptions d;
  m.def(
      "plan",
      [](const SceneHandle& s, const py::object& problem, const std::string& strategy, const std::string& profile,
         const std::string& planner, long long seed, double time_limit, const std::string& schedule,
         double blend_tolerance, double velocity_scaling, double acceleration_scaling, double jerk_scaling,
         double distance_series_dt, const std::string& path_timing) {
        planning::types::PlanOptions options =
            planOptions(strategy, profile, planner, seed, time_limit, schedule, blend_tolerance, velocity_scaling,
                        acceleration_scaling, jerk_scaling, path_timing);
        options.distance_series_dt_s = distance_series_dt;
        if (!py::isinstance<py::str>(problem) && !py::isinstance<scene::Problem>(problem))
          throw py::type_error("problem: expected a problem name (str) or a multiarm.Problem");
        const scene::Problem p = py::isinstance<py::str>(problem) ? s.scene->problem(problem.cast<std::string>())
                                                                  : problem.cast<scene::Problem>();
        auto cancel = std::make_shared<std::atomic<bool>>(false);
        options.cancel = cancel;
        PlanHandle out{planning::types::PlanResult{}, s.scene};
        runInterruptible([&] { out.result = planning::plan(*s.scene, p, options); }, cancel);
        return out;
      },
      py::arg("scene"), py::arg("problem"), py::arg("strategy") = planning::types::strategyName(d.strategy),
      py::arg("profile") = trajectory::profileTypeName(d.profile), py::arg("planner") = d.planner,
      py::arg("seed") = d.seed, py::arg("time_limit") = d.time_limit_s,
      py::arg("schedule") = planning::types::scheduleMethodName(d.time_adjustment.schedule),
      py::arg("blend_tolerance") = d.blend_tolerance, py::arg("velocity_scaling") = 1.0,
      py::arg("acceleration_scaling") = 1.0, py::arg("jerk_scaling") = 1.0, py::arg("distance_series_dt") = 0.0,
      py::arg("path_timing") = d.smooth_path_timing ? "smooth" : "time-optimal",
      "Plans a problem (its name or a Problem) of the scene, as `multiarm plan` does with the same options "
      "(same seed, same plan). distance_series_dt > 0 records the robot-robot distance every that many seconds "
      "(the report's min_distance_series, as --out does with --dt). path_timing ('smooth' or 'time-optimal') "
      "times path modification's blended path as --path-timing does. Releases the GIL; Ctrl-C (KeyboardInterrupt) stops it at its next check. "
      "Raises ValueError on bad input.");

  m.def(
      "check",
      [](const SceneHandle& s, const py::object& plan, double dt) {
        nlohmann::json root;
        std::string name;
        if (py::isinstance<PlanHandle>(plan)) {
          const PlanHandle& h = plan.cast<const PlanHandle&>();
          root = io::planToJson(h.result, *s.scene, dt);
          name = "<PlanResult " + h.result.problem + ">";
        } else if (auto doc = surveyDocument(plan, *s.scene, dt)) {
          root = std::move(*doc);
          name = "<SurveyResult>";
        } else {
          name = py::str(py::module_::import("os").attr("fspath")(plan)).cast<std::string>();
          root = io::readAndParseJson(name);
        }
        nlohmann::ordered_json verdict;
        {
          py::gil_scoped_release release;
          verdict = io::trajectoryCheckJson(*s.scene, root, name);
        }
        return toPython(verdict);
      },
      py::arg("scene"), py::arg("plan"), py::arg("dt") = kDefaultSamplePeriod,
      "The verdict of `multiarm check SCENE --trajectory FILE` as a dict, for a plan file's path, a "
      "PlanResult or a SurveyResult (written with dt first, as --out would). `ok` says whether all holds.");
}

}  // namespace multiarm::python
