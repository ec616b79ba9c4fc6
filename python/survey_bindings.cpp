// multiarm.plan_survey() and SurveyResult: a scene's GPR survey as one certified motion.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/survey_json.hpp"
#include "multiarm/planning/survey/survey_plan.hpp"
#include "plan_handles.hpp"

namespace multiarm::python {

namespace {

struct SurveyHandle {
  planning::survey::SurveyResult result;
  std::shared_ptr<const scene::Scene> scene;
};

// The trace table (traces.csv's columns) as numpy arrays: N values, or N x 3 / N x 2 points.
py::dict traces(const planning::survey::SurveyResult& r) {
  const auto n = static_cast<py::ssize_t>(r.traces.size());
  py::array_t<int> trace(n), line(n);
  py::array_t<double> t(n), offset(n), speed(n), tx({n, py::ssize_t{3}}), rx({n, py::ssize_t{3}}),
      mid({n, py::ssize_t{2}});
  auto tr = trace.mutable_unchecked<1>(), li = line.mutable_unchecked<1>();
  auto tt = t.mutable_unchecked<1>(), of = offset.mutable_unchecked<1>(), sp = speed.mutable_unchecked<1>();
  auto txv = tx.mutable_unchecked<2>(), rxv = rx.mutable_unchecked<2>(), mv = mid.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const planning::survey::SurveyTrace& s = r.traces[static_cast<std::size_t>(i)];
    tr(i) = s.trace;
    li(i) = s.line;
    tt(i) = s.t;
    of(i) = s.offset;
    sp(i) = s.speed;
    for (int k = 0; k < 3; ++k) {
      txv(i, k) = s.transmitter[k];
      rxv(i, k) = s.receiver[k];
    }
    for (int k = 0; k < 2; ++k) mv(i, k) = s.midpoint[k];
  }
  py::dict out;
  out["trace"] = trace;
  out["line"] = line;
  out["t"] = t;
  out["transmitter"] = tx;
  out["receiver"] = rx;
  out["midpoint"] = mid;
  out["offset"] = offset;
  out["speed"] = speed;
  return out;
}

}  // namespace

std::optional<nlohmann::json> surveyDocument(const py::object& object, const scene::Scene& scene, double dt) {
  if (!py::isinstance<SurveyHandle>(object)) return std::nullopt;
  return io::surveyPlanToJson(object.cast<const SurveyHandle&>().result, scene, dt);
}

void bindSurvey(py::module_& m) {
  py::class_<SurveyHandle>(m, "SurveyResult", "The result of plan_survey(): the plan, trigger times and traces.")
      .def_property_readonly("plan",
                             [](const SurveyHandle& h) {
                               return PlanHandle{h.result.plan, h.scene};
                             })
      .def_property_readonly("solved", [](const SurveyHandle& h) { return h.result.solved(); })
      .def_property_readonly("status", [](const SurveyHandle& h) { return h.result.plan.status; })
      .def_property_readonly("reason", [](const SurveyHandle& h) { return h.result.plan.reason; })
      .def_property_readonly("survey", [](const SurveyHandle& h) { return h.result.survey; })
      .def_property_readonly(
          "trigger_times", [](const SurveyHandle& h) { return h.result.trigger_times; },
          "one per station, from the start of the plan [s]")
      .def_property_readonly(
          "traces", [](const SurveyHandle& h) { return traces(h.result); },
          "traces.csv as numpy arrays: trace, line, t, transmitter (N x 3), receiver, midpoint (N x 2), offset, speed")
      .def_property_readonly(
          "section", [](const SurveyHandle& h) { return toPython(io::surveyToJson(h.result)); },
          "the plan JSON's `survey` section (stations, accuracy, transitions) as a dict")
      .def("__repr__", [](const SurveyHandle& h) {
        return "<multiarm.SurveyResult " + h.result.survey + ": " + planning::types::toString(h.result.plan.status) +
               ">";
      });

  const planning::survey::SurveyOptions d;
  m.def(
      "plan_survey",
      [](const SceneHandle& s, const std::optional<std::string>& survey, const std::string& strategy,
         const std::string& profile, const std::string& planner, long long seed, double time_limit, int from_line) {
        planning::survey::SurveyOptions options;
        options.plan.strategy = planning::types::parseStrategy(strategy, "strategy");
        options.plan.profile = trajectory::parseProfileType(profile, "profile");
        options.plan.planner = planner;
        options.plan.seed = checkedSeed(seed);
        options.plan.time_limit_s = time_limit;
        if (from_line < 0) throw Error("from_line: must be a line number >= 0, got " + std::to_string(from_line));
        options.from_line = from_line;
        if (s.scene->surveys().empty()) throw Error(s.scene->source() + ": surveys: the scene has no survey to plan");
        const std::string name = survey ? *survey : s.scene->surveys().front().name;
        auto cancel = std::make_shared<std::atomic<bool>>(false);
        options.plan.cancel = cancel;
        SurveyHandle out{planning::survey::SurveyResult{}, s.scene};
        runInterruptible([&] { out.result = planning::survey::planSurvey(*s.scene, name, options); }, cancel);
        return out;
      },
      py::arg("scene"), py::arg("survey") = py::none(),
      py::arg("strategy") = planning::types::strategyName(d.plan.strategy),
      py::arg("profile") = trajectory::profileTypeName(d.plan.profile), py::arg("planner") = d.plan.planner,
      py::arg("seed") = d.plan.seed, py::arg("time_limit") = d.plan.time_limit_s, py::arg("from_line") = 0,
      "Plans a survey of the scene (default: its first) as `multiarm survey` does. Releases the GIL; Ctrl-C stops "
      "it. Raises ValueError on bad input.");
}

}  // namespace multiarm::python
