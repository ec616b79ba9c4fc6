// multiarm.Chain, forward_kinematics(), jacobian(): the kinematics module (docs/kinematics.md).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "bindings.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"

namespace multiarm::python {

namespace {

void checkSize(const kinematics::Chain& chain, const Eigen::VectorXd& q) {
  if (q.size() != chain.dof()) {
    throw Error("q: expected " + std::to_string(chain.dof()) + " values for the chain of " + chain.source() + ", got " +
                std::to_string(q.size()));
  }
}

}  // namespace

void bindKinematics(py::module_& m) {
  py::class_<kinematics::Chain>(m, "Chain", "A serial chain from a URDF (root to tip), immutable.")
      .def_static(
          "from_urdf",
          [](const std::filesystem::path& path, const std::string& root, const std::string& tip) {
            return kinematics::Chain::fromUrdfFile(path.string(), root, tip);
          },
          py::arg("path"), py::arg("root_link") = "", py::arg("tip_link") = "",
          "Loads a URDF file; root/tip default to the tree's root and its single leaf. Raises ValueError.")
      .def_property_readonly("dof", &kinematics::Chain::dof)
      .def_property_readonly("joint_names", &kinematics::Chain::jointNames)
      .def_property_readonly("lower", &kinematics::Chain::lowerLimits, "[m or rad]")
      .def_property_readonly("upper", &kinematics::Chain::upperLimits, "[m or rad]")
      .def_property_readonly("velocity", &kinematics::Chain::velocityLimits, "[m/s or rad/s]")
      .def_property_readonly("root_link", &kinematics::Chain::rootLink)
      .def_property_readonly("tip_link", &kinematics::Chain::tipLink)
      .def("__repr__", [](const kinematics::Chain& c) {
        return "<multiarm.Chain " + c.rootLink() + " -> " + c.tipLink() + " (" + std::to_string(c.dof()) + " joints)>";
      });

  m.def(
      "forward_kinematics",
      [](const kinematics::Chain& chain, const Eigen::VectorXd& q) {
        checkSize(chain, q);
        return Eigen::Matrix4d(kinematics::forwardKinematics(chain, q).tip_pose.matrix());
      },
      py::arg("chain"), py::arg("q"), "The tip pose at joint vector q [m, rad] in the chain's root frame (4x4).");
  m.def(
      "jacobian",
      [](const kinematics::Chain& chain, const Eigen::VectorXd& q) {
        checkSize(chain, q);
        return Eigen::MatrixXd(kinematics::jacobian(chain, q));
      },
      py::arg("chain"), py::arg("q"),
      "The tip's geometric Jacobian at q (6 x dof, rows wx wy wz vx vy vz: (angular; linear), root frame).");
}

}  // namespace multiarm::python
