#include "multiarm/kinematics/chain.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <system_error>

#include "multiarm/core/error.hpp"
#include "multiarm/core/read_file.hpp"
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

/// Breaks the shared_ptr cycles a malformed URDF leaves in urdfdom's tree (a link listed among
/// its own descendants' child_links), so the model is freed whatever the checks below find.
struct ModelReleaser {
  urdf::ModelInterfaceSharedPtr model;
  ~ModelReleaser() {
    if (!model) return;
    for (auto& entry : model->links_) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
  }
};

/// One joint as an edge of the link graph.
struct JointEdge {
  std::string name, parent, child;
};

/// urdfdom accepts a joint whose parent is its own child and a link that is the child of two
/// joints (the later one silently wins), i.e. kinematic cycles such as a fixed joint from the tool
/// back to the bridge. Every walk below assumes a tree, so both are rejected here, naming the joint.
void checkTree(const std::vector<JointEdge>& joints, const std::string& where) {
  std::map<std::string, const JointEdge*> parent_joint;  // child link -> the joint that carries it
  for (const JointEdge& joint : joints) {
    if (joint.parent == joint.child) {
      throw Error(where + ": joint '" + joint.name + "': link '" + joint.child +
                  "' is both its parent and its child (a kinematic cycle)");
    }
    const auto [it, inserted] = parent_joint.emplace(joint.child, &joint);
    if (!inserted) {
      const auto [first, second] = std::minmax(it->second->name, joint.name);
      throw Error(where + ": link '" + joint.child + "' is the child of two joints, '" + first + "' and '" + second +
                  "' (a kinematic cycle or a second parent; a URDF must be a tree)");
    }
  }
  // One parent each: a cycle is a loop of parent links. Walk up from every link, marking the
  // links of the current walk (1) and those known to reach a root (2); linear in the links.
  std::map<std::string, int> state;
  for (const auto& start : parent_joint) {
    std::vector<std::string> walk;
    std::string link = start.first;
    while (true) {
      int& s = state[link];
      if (s == 2) break;
      if (s == 1) {
        throw Error(where + ": joint '" + parent_joint.at(link)->name + "' closes a kinematic cycle through link '" +
                    link + "' (a URDF must be a tree)");
      }
      s = 1;
      walk.push_back(link);
      const auto up = parent_joint.find(link);
      if (up == parent_joint.end()) break;
      link = up->second->parent;
    }
    for (const auto& l : walk) state[l] = 2;
  }
}

std::vector<JointEdge> jointEdges(const urdf::ModelInterface& model) {
  std::vector<JointEdge> edges;
  for (const auto& [name, joint] : model.joints_)
    edges.push_back({name, joint->parent_link_name, joint->child_link_name});
  return edges;
}

/// urdfdom passes some attribute values into its log messages as the printf format (found by the
/// urdf fuzzer, issue #19: `<box size="0.12%n...">` made liburdfdom_model's console_bridge::log
/// print with `%n`: a crash, "%n in writable segment detected", or a write through a bad pointer).
/// No URDF value needs '%', so a '%' in any attribute or text is refused before urdfdom sees it.
void checkNoPercent(const TiXmlDocument& doc, const std::string& source) {
  std::vector<const TiXmlNode*> stack{&doc};
  while (!stack.empty()) {
    const TiXmlNode* node = stack.back();
    stack.pop_back();
    if (const TiXmlElement* e = node->ToElement()) {
      for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
        if (std::string(a->Value()).find('%') != std::string::npos) {
          throw Error(source + ": line " + std::to_string(a->Row()) + ": attribute '" + a->Name() + "' of <" +
                      e->Value() + "> contains '%' (not accepted: urdfdom would use it as a printf format)");
        }
      }
    } else if (const TiXmlText* t = node->ToText()) {
      if (std::string(t->Value()).find('%') != std::string::npos) {
        throw Error(source + ": line " + std::to_string(t->Row()) +
                    ": text contains '%' (not accepted: urdfdom would use it as a printf format)");
      }
    }
    for (const TiXmlNode* c = node->FirstChild(); c; c = c->NextSibling()) stack.push_back(c);
  }
}

/// A document with fewer elements than this cannot nest deep enough to overflow TinyXML's
/// recursion (measured: 20 000 levels pass, 50 000 overflow an 8 MB stack).
constexpr std::size_t kUncheckedElementCount = 5000;

/// Checks the XML before urdfdom sees it. urdfdom's TinyXML recurses once per nested element, so
/// a deep document overflows the stack: tinyxml2 (which caps nesting) measures the depth first,
/// and a document it cannot read is refused when it is big enough to be deep. urdfdom also links a
/// kinematic cycle's shared_ptrs before it may fail on something else (it then returns null and
/// leaks them), so the joint graph is checked first, read with TinyXML as urdfdom reads it.
void checkXml(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument depth_check;
  const tinyxml2::XMLError status = depth_check.Parse(xml.data(), xml.size());
  if (status == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED) {
    throw Error(source + ": malformed URDF: XML elements nested deeper than " +
                std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) + " levels (line " +
                std::to_string(depth_check.ErrorLineNum()) + ")");
  }
  if (status != tinyxml2::XML_SUCCESS &&
      static_cast<std::size_t>(std::count(xml.begin(), xml.end(), '<')) > kUncheckedElementCount) {
    throw Error(source + ": malformed URDF: XML error at line " + std::to_string(depth_check.ErrorLineNum()) + " (" +
                tinyxml2::XMLDocument::ErrorIDToName(status) + ")");
  }
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return;  // urdfdom reports it, with the messages users know
  checkNoPercent(doc, source);
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  std::vector<JointEdge> edges;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (name && parent_link && child_link) edges.push_back({name, parent_link, child_link});
  }
  const char* robot_name = robot->Attribute("name");
  checkTree(edges, source + ": robot '" + (robot_name ? robot_name : "") + "'");
}

/// The joints from root down to tip, in kinematic order (walked up from the tip: the tree has
/// one parent per link, and no recursion, so a chain of any length fits the stack).
bool findPath(const urdf::ModelInterface& model, const std::string& root, const std::string& tip,
              std::vector<urdf::JointConstSharedPtr>& path) {
  urdf::LinkConstSharedPtr link = model.getLink(tip);
  while (link && link->name != root) {
    if (!link->parent_joint) return false;
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());
  return link != nullptr;
}

std::vector<std::string> collectLeaves(const urdf::LinkConstSharedPtr& root) {
  std::vector<std::string> leaves;
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    if (link->child_links.empty()) leaves.push_back(link->name);
    for (auto c = link->child_links.rbegin(); c != link->child_links.rend(); ++c) stack.push_back(*c);
  }
  return leaves;
}

constexpr double kCoincidentTolerance = 1e-9;       // [m] wrist joint origins that count as one point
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
    checkTree(jointEdges(model), where);  // checkXml saw the XML; this is what the walks below use
    if (root_name.empty()) {
      if (!model.getRoot()) throw Error(where + ": URDF has no root link");
      root_name = model.getRoot()->name;
    }
    urdf::LinkConstSharedPtr root = model.getLink(root_name);
    if (!root) throw Error(where + ": root link '" + root_name + "' is not a link of the URDF");
    if (tip_name.empty()) {
      const std::vector<std::string> leaves = collectLeaves(root);
      if (leaves.size() != 1) {
        std::string list;
        for (const auto& l : leaves) list += (list.empty() ? "" : ", ") + l;
        throw Error(where + ": link '" + root_name + "' has several leaves (" + list + "); name the tip link");
      }
      tip_name = leaves.front();
    }
    if (!model.getLink(tip_name)) throw Error(where + ": tip link '" + tip_name + "' is not a link of the URDF");
    std::vector<urdf::JointConstSharedPtr> path;
    if (!findPath(model, root_name, tip_name, path)) {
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
          if (j->mimic) {
            throw Error(where + ": joint '" + j->name + "' mimics joint '" + j->mimic->joint_name +
                        "': <mimic> joints are not supported (the planner would move it on its own)");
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
            if (!(j->limits->velocity >= 0.0)) {
              throw Error(where + ": joint '" + j->name + "': limit velocity=" + formatValue(j->limits->velocity) +
                          " must be positive (0 or no velocity: no URDF limit, the scene gives one)");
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
  return fromUrdfString(readFileCapped(path, kMaxUrdfBytes, "URDF"), path, root_link, tip_link);
}

Chain Chain::fromUrdfString(const std::string& xml, const std::string& source_name, const std::string& root_link,
                            const std::string& tip_link) {
  return ChainBuilder::build(*detail::parseUrdf(xml, source_name), source_name, root_link, tip_link);
}

long urdfParseCount() { return parse_count; }

namespace detail {

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& xml, const std::string& source_name) {
  if (xml.size() > kMaxUrdfBytes) {
    throw Error(source_name + ": URDF is larger than the limit of " + formatByteLimit(kMaxUrdfBytes));
  }
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    // Callers that read the file themselves get "" from a directory (or from `urdf: ""`).
    std::error_code ec;
    if (source_name.empty()) throw Error("the URDF file path is empty");
    if (std::filesystem::is_directory(source_name, ec)) {
      throw Error(source_name + ": is a directory, not a URDF file");
    }
    throw Error(source_name + ": the URDF file is empty");
  }
  checkXml(xml, source_name);
  std::string message;
  auto parsed = std::make_shared<ModelReleaser>();  // filled in place: a copy's destructor would release
  parsed->model = parseCapturing(xml, message);
  if (!parsed->model) {
    throw Error(source_name + ": malformed URDF" + (message.empty() ? std::string() : ": " + message));
  }
  // The model shared with the caller (a scene caches it per file) keeps the releaser alive, so the
  // tree's shared_ptr cycles are broken whenever the last user lets go.
  return urdf::ModelInterfaceSharedPtr(parsed, parsed->model.get());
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
