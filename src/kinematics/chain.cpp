#include "multiarm/kinematics/chain.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/urdf_pose.hpp"
#include "urdf_model.hpp"

namespace multiarm::kinematics {

namespace {

/// Collects urdfdom's console_bridge messages while a parse runs, so the library prints
/// nothing and the messages end up in the thrown multiarm::Error instead.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && first_error_.empty()) first_error_ = text;
  }
  const std::string& firstError() const { return first_error_; }

 private:
  std::string first_error_;
};

std::mutex& parseMutex() {
  static std::mutex m;
  return m;
}

thread_local long parse_count = 0;  // URDF documents parsed by this thread (urdfParseCount)

urdf::ModelInterfaceSharedPtr parseCapturing(const std::string& xml, std::string& message) {
  std::lock_guard<std::mutex> lock(parseMutex());
  CapturingOutputHandler handler;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  ++parse_count;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::useOutputHandler(previous);
    throw;
  }
  console_bridge::useOutputHandler(previous);
  message = handler.firstError();
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return model;
}

/// Depth-first search over child_joints (kinematic order, not the alphabetical joints_ map).
bool findPath(const urdf::LinkConstSharedPtr& link, const std::string& tip,
              std::vector<urdf::JointConstSharedPtr>& path) {
  if (link->name == tip) return true;
  for (const auto& j : link->child_joints) {
    path.push_back(j);
    for (const auto& child : link->child_links) {
      if (child->name == j->child_link_name && findPath(child, tip, path)) return true;
    }
    path.pop_back();
  }
  return false;
}

void collectLeaves(const urdf::LinkConstSharedPtr& link, std::vector<std::string>& leaves) {
  if (link->child_links.empty()) leaves.push_back(link->name);
  for (const auto& c : link->child_links) collectLeaves(c, leaves);
}

constexpr double kCoincidentTolerance = 1e-9;  // [m] wrist joint origins that count as one point
constexpr double kIndependentAxesTolerance = 1e-6;  // |det| of the wrist's three axes

}  // namespace

/// Builds a Chain from a parsed URDF (friend of Chain).
class ChainBuilder {
 public:
  static Chain build(const urdf::ModelInterface& model, const std::string& source, std::string root_name,
                     std::string tip_name) {
    Chain chain;
    chain.source_ = source;
    const std::string where = source + ": robot '" + model.getName() + "'";
    if (root_name.empty()) {
      if (!model.getRoot()) throw Error(where + ": URDF has no root link");
      root_name = model.getRoot()->name;
    }
    urdf::LinkConstSharedPtr root = model.getLink(root_name);
    if (!root) throw Error(where + ": root link '" + root_name + "' is not a link of the URDF");
    if (tip_name.empty()) {
      std::vector<std::string> leaves;
      collectLeaves(root, leaves);
      if (leaves.size() != 1) {
        std::string list;
        for (const auto& l : leaves) list += (list.empty() ? "" : ", ") + l;
        throw Error(where + ": link '" + root_name + "' has several leaves (" + list + "); name the tip link");
      }
      tip_name = leaves.front();
    }
    if (!model.getLink(tip_name)) throw Error(where + ": tip link '" + tip_name + "' is not a link of the URDF");
    std::vector<urdf::JointConstSharedPtr> path;
    if (!findPath(root, tip_name, path)) {
      throw Error(where + ": tip link '" + tip_name + "' is not below root link '" + root_name + "'");
    }
    chain.root_link_ = root_name;
    chain.tip_link_ = tip_name;

    // Pass 1: actuated joints with offsets from the previous actuated joint's child frame;
    // links with their attachment. `pending` accumulates fixed joints.
    Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
    std::vector<double> lower, upper, velocity;
    std::vector<bool> revolute;
    chain.links_.push_back(ChainLink{root_name, -1, Eigen::Isometry3d::Identity(), -1, Eigen::Isometry3d::Identity()});
    for (const auto& j : path) {
      const Eigen::Isometry3d origin = toIsometry(j->parent_to_joint_origin_transform);
      switch (j->type) {
        case urdf::Joint::FIXED:
          pending = pending * origin;
          break;
        case urdf::Joint::PRISMATIC:
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: {
          Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
          if (!(axis.norm() > 1e-12) || !axis.allFinite()) {
            throw Error(where + ": joint '" + j->name + "': axis must be a non-zero vector");
          }
          DofJoint d;
          d.name = j->name;
          d.prismatic = j->type == urdf::Joint::PRISMATIC;
          d.parent_offset = pending * origin;
          d.local_axis = axis.normalized();
          chain.dof_joints_.push_back(d);
          revolute.push_back(!d.prismatic);
          pending = Eigen::Isometry3d::Identity();
          const double inf = std::numeric_limits<double>::infinity();
          double lo = -inf, hi = inf, vel = inf;
          if (j->limits) {
            if (j->type != urdf::Joint::CONTINUOUS) {
              lo = j->limits->lower;
              hi = j->limits->upper;
              if (!(lo <= hi)) {
                throw Error(where + ": joint '" + j->name + "': limit lower=" + formatValue(lo) +
                            " is above upper=" + formatValue(hi));
              }
            }
            if (j->limits->velocity > 0.0) vel = j->limits->velocity;
          }
          lower.push_back(lo);
          upper.push_back(hi);
          velocity.push_back(vel);
          break;
        }
        default:
          throw Error(where + ": joint '" + j->name + "' is floating or planar; only fixed, prismatic, " +
                      "revolute and continuous joints are supported");
      }
      ChainLink link;
      link.name = j->child_link_name;
      link.dof = static_cast<int>(chain.dof_joints_.size()) - 1;
      link.dof_offset = pending;
      chain.links_.push_back(link);
    }
    const int n = static_cast<int>(chain.dof_joints_.size());
    if (n == 0) throw Error(where + ": chain '" + root_name + "' -> '" + tip_name + "' has no movable joint");

    // World frames at q = 0 of every actuated joint's child frame.
    std::vector<Eigen::Isometry3d> frame0(n);
    for (int i = 0; i < n; ++i) {
      frame0[i] = (i == 0 ? Eigen::Isometry3d::Identity() : frame0[i - 1]) * chain.dof_joints_[i].parent_offset;
    }

    // Pass 2: group into SOA bodies; three consecutive revolutes with coincident origins
    // and independent axes are one spherical body.
    for (int i = 0; i < n;) {
      Joint body;
      body.first_dof = i;
      body.origin = frame0[i].translation();
      body.name = chain.dof_joints_[i].name;
      bool spherical = false;
      if (i + 2 < n && revolute[i] && revolute[i + 1] && revolute[i + 2] &&
          chain.dof_joints_[i + 1].parent_offset.translation().norm() < kCoincidentTolerance &&
          chain.dof_joints_[i + 2].parent_offset.translation().norm() < kCoincidentTolerance) {
        Eigen::Matrix3d axes;
        for (int c = 0; c < 3; ++c) axes.col(c) = frame0[i + c].linear() * chain.dof_joints_[i + c].local_axis;
        if (std::abs(axes.determinant()) > kIndependentAxesTolerance) {
          spherical = true;
          body.type = JointType::Spherical;
          body.dof_count = 3;
          body.spherical_axes = axes;
        }
      }
      if (!spherical) {
        body.type = revolute[i] ? JointType::Revolute : JointType::Prismatic;
        body.dof_count = 1;
        body.axis = frame0[i].linear() * chain.dof_joints_[i].local_axis;
      }
      const int body_index = static_cast<int>(chain.joints_.size());
      for (int c = 0; c < body.dof_count; ++c) chain.dof_joints_[i + c].body = body_index;
      chain.joints_.push_back(body);
      i += body.dof_count;
    }
    const int bodies = static_cast<int>(chain.joints_.size());
    const Eigen::Isometry3d& last_frame = frame0[n - 1];
    chain.tip_offset_ = chain.links_.back().dof_offset;  // the tip is the last link on the path
    const Eigen::Vector3d tip0 = (last_frame * chain.tip_offset_).translation();
    for (int k = 0; k < bodies; ++k) {
      chain.joints_[k].link_to_next = (k + 1 < bodies ? chain.joints_[k + 1].origin : tip0) - chain.joints_[k].origin;
    }
    // Links: body and offset relative to the body frame (the child frame of its last coordinate).
    for (auto& link : chain.links_) {
      if (link.dof < 0) {
        link.body = -1;
        link.offset = link.dof_offset;
        continue;
      }
      link.body = chain.dof_joints_[link.dof].body;
      const Joint& b = chain.joints_[link.body];
      const Eigen::Isometry3d& body_frame = frame0[b.first_dof + b.dof_count - 1];
      link.offset = body_frame.inverse() * frame0[link.dof] * link.dof_offset;
    }
    for (auto& d : chain.dof_joints_) {
      chain.joint_names_.push_back(d.name);
      d.offset_rotates = !d.parent_offset.linear().isIdentity(0.0);
      for (int a = 0; a < 3; ++a) {
        if (std::abs(std::abs(d.local_axis[a]) - 1.0) < 1e-15) {
          d.axis_index = a;
          d.axis_sign = d.local_axis[a] > 0 ? 1.0 : -1.0;
          d.local_axis = Eigen::Vector3d::Unit(a) * d.axis_sign;  // exact, so both paths agree bitwise
        }
      }
    }
    for (auto& link : chain.links_) link.dof_offset_rotates = !link.dof_offset.linear().isIdentity(0.0);
    chain.lower_ = Eigen::Map<Eigen::VectorXd>(lower.data(), n);
    chain.upper_ = Eigen::Map<Eigen::VectorXd>(upper.data(), n);
    chain.velocity_ = Eigen::Map<Eigen::VectorXd>(velocity.data(), n);
    return chain;
  }
};

Chain Chain::fromUrdfFile(const std::string& path, const std::string& root_link, const std::string& tip_link) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return fromUrdfString(text.str(), path, root_link, tip_link);
}

Chain Chain::fromUrdfString(const std::string& xml, const std::string& source_name, const std::string& root_link,
                            const std::string& tip_link) {
  return ChainBuilder::build(*detail::parseUrdf(xml, source_name), source_name, root_link, tip_link);
}

long urdfParseCount() { return parse_count; }

namespace detail {

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& xml, const std::string& source_name) {
  std::string message;
  urdf::ModelInterfaceSharedPtr model = parseCapturing(xml, message);
  if (!model) {
    throw Error(source_name + ": malformed URDF" + (message.empty() ? std::string() : ": " + message));
  }
  return model;
}

Chain chainFromModel(const urdf::ModelInterface& model, const std::string& source_name, const std::string& root_link,
                     const std::string& tip_link) {
  return ChainBuilder::build(model, source_name, root_link, tip_link);
}

}  // namespace detail

int Chain::linkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace multiarm::kinematics
