// multiarm.Scene, Robot, Problem, Survey: read-only views of a loaded scene.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "bindings.hpp"

namespace multiarm::python {

void bindScene(py::module_& m) {
  py::class_<scene::Robot>(m, "Robot", "A robot of a scene: its chain, base and joint limits (scene order of joints).")
      .def_readonly("name", &scene::Robot::name)
      .def_property_readonly("joint_names", &scene::Robot::jointNames)
      .def_property_readonly("dof", &scene::Robot::dof)
      .def_readonly("urdf_path", &scene::Robot::urdf_path)
      .def_readonly("lower", &scene::Robot::lower, "position lower limits [m or rad]")
      .def_readonly("upper", &scene::Robot::upper, "position upper limits [m or rad]")
      .def_readonly("velocity", &scene::Robot::velocity, "velocity limits [m/s or rad/s]")
      .def_readonly("acceleration", &scene::Robot::acceleration, "acceleration limits [m/s^2 or rad/s^2]")
      .def_readonly("jerk", &scene::Robot::jerk, "jerk limits [m/s^3 or rad/s^3]")
      .def_readonly("offset", &scene::Robot::offset, "index of its first joint in the composite vector")
      .def_readonly("chain", &scene::Robot::chain)
      .def_property_readonly(
          "base", [](const scene::Robot& r) { return Eigen::Matrix4d(r.base.matrix()); }, "base pose in the world, 4x4")
      .def("__repr__", [](const scene::Robot& r) {
        return "<multiarm.Robot '" + r.name + "' (" + std::to_string(r.dof()) + " joints)>";
      });

  py::class_<scene::Problem>(m, "Problem", "A named problem of a scene: composite start and goal (scene order).")
      .def_readonly("name", &scene::Problem::name)
      .def_readonly("description", &scene::Problem::description)
      .def_readonly("start", &scene::Problem::start, "composite start [m or rad]")
      .def_readonly("goal", &scene::Problem::goal, "composite goal [m or rad]")
      .def("__repr__", [](const scene::Problem& p) { return "<multiarm.Problem '" + p.name + "'>"; });

  py::class_<scene::Survey>(m, "Survey", "A GPR survey of a scene's surveys: block (docs/survey.md).")
      .def_readonly("name", &scene::Survey::name)
      .def_property_readonly("pattern", [](const scene::Survey& s) { return std::string(scene::toString(s.pattern)); })
      .def_property_readonly("mode", [](const scene::Survey& s) { return std::string(scene::toString(s.mode)); })
      .def_readonly("transmitter", &scene::Survey::transmitter, "robot index")
      .def_readonly("receiver", &scene::Survey::receiver, "robot index")
      .def_readonly("height", &scene::Survey::height, "antenna bottom above the surface [m]")
      .def_readonly("speed", &scene::Survey::speed, "antenna speed on the lines [m/s]")
      .def_readonly("home", &scene::Survey::home, "composite joint vector where it starts and ends")
      .def_property_readonly("line_count", &scene::Survey::lineCount)
      .def_property_readonly("stations_per_line", &scene::Survey::stationsPerLine)
      .def("__repr__", [](const scene::Survey& s) { return "<multiarm.Survey '" + s.name + "'>"; });

  py::class_<SceneHandle>(m, "Scene", "A scene (YAML): robots, obstacles, problems and surveys; immutable.")
      .def_static(
          "from_file",
          [](const std::filesystem::path& path) {
            return SceneHandle{std::make_shared<const scene::Scene>(scene::Scene::fromFile(path.string()))};
          },
          py::arg("path"), "Loads a scene file. Raises ValueError naming the file, field and value on bad input.")
      .def_property_readonly("name", [](const SceneHandle& s) { return s.scene->name(); })
      .def_property_readonly("source", [](const SceneHandle& s) { return s.scene->source(); })
      .def_property_readonly(
          "robots", [](const SceneHandle& s) -> const std::vector<scene::Robot>& { return s.scene->robots(); },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "problems", [](const SceneHandle& s) -> const std::vector<scene::Problem>& { return s.scene->problems(); },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "surveys", [](const SceneHandle& s) -> const std::vector<scene::Survey>& { return s.scene->surveys(); },
          py::return_value_policy::reference_internal)
      .def_property_readonly("safety_distance", [](const SceneHandle& s) { return s.scene->safetyDistance(); })
      .def_property_readonly("total_dof", [](const SceneHandle& s) { return s.scene->totalDof(); })
      .def(
          "problem",
          [](const SceneHandle& s, const std::string& name) -> const scene::Problem& { return s.scene->problem(name); },
          py::arg("name"), py::return_value_policy::reference_internal)
      .def("__repr__", [](const SceneHandle& s) {
        return "<multiarm.Scene '" + s.scene->name() + "' from " + s.scene->source() + ">";
      });
}

}  // namespace multiarm::python
