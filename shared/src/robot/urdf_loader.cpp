// RobotModel::FromUrdfFile / FromUrdfString.
//
// Two passes over the text: tinyxml2 checks the syntax with line numbers, then
// this file checks what jig refuses (meshes, missing limits, unknown links) with
// messages naming the element, fixes the order of links and joints and reads the
// <disable_collisions> extension; urdfdom then reads the values (origins, axes,
// limits, shapes) with its own URDF semantics and defaults.

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <jig/robot/robot_model.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

namespace jig::robot {
namespace {

using tinyxml2::XMLElement;

// Child elements named `name`, in document order.
std::vector<const XMLElement*> Children(const XMLElement& element, const char* name) {
  std::vector<const XMLElement*> children;
  for (const XMLElement* c = element.FirstChildElement(name); c != nullptr;
       c = c->NextSiblingElement(name)) {
    children.push_back(c);
  }
  return children;
}

// What is wrong with a document tinyxml2 refused, for "line N: ...".
std::string SyntaxError(const tinyxml2::XMLDocument& doc) {
  switch (doc.ErrorID()) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "no root element";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      return "the element opened here is closed by a different tag";
    case tinyxml2::XML_ERROR_PARSING:
      return "the element opened here is not closed";
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      return "a malformed tag";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      return "a malformed or repeated attribute";
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      return "malformed text (an unknown entity?)";
    case tinyxml2::XML_ERROR_PARSING_CDATA:
      return "an unterminated CDATA section";
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      return "an unterminated comment";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION:
      return "a malformed or misplaced declaration";
    case tinyxml2::XML_ERROR_PARSING_UNKNOWN:
      return "a malformed <!...> section";
    case tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested too deeply";
    default:
      return doc.ErrorName();
  }
}

// Collects urdfdom's console_bridge errors instead of letting them reach stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

// console_bridge's handler is process-global: serialise our swaps of it.
std::mutex& ConsoleMutex() {
  static std::mutex mutex;
  return mutex;
}

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, std::string* error) {
  std::lock_guard<std::mutex> lock(ConsoleMutex());
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    // Some urdfdom versions throw from their number parsing.
    handler.errors = e.what();
  }
  console_bridge::useOutputHandler(previous);
  *error = handler.errors;
  return model;
}

class Loader {
 public:
  explicit Loader(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& message) const {
    throw std::invalid_argument(source_ + ": " + message);
  }

  std::string Name(const XMLElement& e, const char* what) const {
    const char* name = e.Attribute("name");
    if (name == nullptr || *name == '\0') {
      Fail(fmt::format("<{}> on line {} has no name", what, e.GetLineNum()));
    }
    return name;
  }

 private:
  const std::string& source_;
};

core::Pose ToPose(const urdf::Pose& p) {
  core::Pose pose;
  pose.position = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  pose.orientation = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  pose.orientation.normalize();
  return pose;
}

std::string Num(double v) { return fmt::format("{:g}", v); }

}  // namespace

RobotModel RobotModel::FromUrdfFile(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw std::invalid_argument(path + ": cannot read file (" + std::strerror(errno) + ")");
  }
  std::string text;
  char buffer[65536];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  std::fclose(file);
  if (failed) {
    throw std::invalid_argument(path + ": cannot read file (" + std::strerror(error) + ")");
  }
  return FromUrdfString(text, path);
}

RobotModel RobotModel::FromUrdfString(const std::string& xml, const std::string& source) {
  Loader loader(source);
  auto fail = [&](const std::string& message) { loader.Fail(message); };

  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    fail(fmt::format("not a valid URDF (line {}: {})", std::max(doc.ErrorLineNum(), 1),
                     SyntaxError(doc)));
  }
  if (doc.RootElement() == nullptr) {
    fail(fmt::format("not a valid URDF (line {}: no root element)",
                     std::max(1, static_cast<int>(std::count(xml.begin(), xml.end(), '\n')) + 1)));
  }
  const XMLElement& root = *doc.RootElement();
  if (root.NextSiblingElement() != nullptr) {
    fail(fmt::format("not a valid URDF (line {}: content after the root element <{}>)",
                     root.NextSiblingElement()->GetLineNum(), root.Name()));
  }
  if (std::strcmp(root.Name(), "robot") != 0) {
    fail(fmt::format("not a valid URDF (line {}: the root element is <{}>, expected <robot>)",
                     root.GetLineNum(), root.Name()));
  }

  // Links, in document order for now.
  std::vector<std::string> link_names;
  std::map<std::string, int> link_by_name;
  for (const XMLElement* link : Children(root, "link")) {
    const std::string name = loader.Name(*link, "link");
    if (!link_by_name.emplace(name, static_cast<int>(link_names.size())).second) {
      fail("duplicate link '" + name + "'");
    }
    link_names.push_back(name);
    for (const XMLElement* collision : Children(*link, "collision")) {
      const XMLElement* geometry = collision->FirstChildElement("geometry");
      if (geometry == nullptr) {
        fail(fmt::format("link '{}' has a <collision> without <geometry> (line {})", name,
                         collision->GetLineNum()));
      }
      if (geometry->FirstChildElement() == nullptr) {
        fail(fmt::format("link '{}' has an empty collision <geometry> (line {})", name,
                         geometry->GetLineNum()));
      }
      for (const XMLElement* shape = geometry->FirstChildElement(); shape != nullptr;
           shape = shape->NextSiblingElement()) {
        const std::string type = shape->Name();
        if (type != "box" && type != "cylinder" && type != "sphere") {
          fail("link '" + name + "' has a " + type +
               " collision geometry; only box, cylinder and sphere are supported");
        }
      }
    }
  }
  if (link_names.empty()) fail("robot has no links");

  // Joints.
  struct RawJoint {
    std::string name, type;
    int parent = -1, child = -1;
  };
  std::vector<RawJoint> raw;
  std::set<std::string> joint_names;
  std::vector<int> parent_joint_of(link_names.size(), -1);
  for (const XMLElement* joint : Children(root, "joint")) {
    RawJoint j;
    j.name = loader.Name(*joint, "joint");
    if (!joint_names.insert(j.name).second) fail("duplicate joint '" + j.name + "'");
    const char* type = joint->Attribute("type");
    j.type = type == nullptr ? "" : type;
    if (j.type != "revolute" && j.type != "continuous" && j.type != "prismatic" &&
        j.type != "fixed") {
      fail("joint '" + j.name + "' has type '" + j.type +
           "'; only revolute, continuous, prismatic and fixed are supported");
    }
    for (const char* end : {"parent", "child"}) {
      const XMLElement* e = joint->FirstChildElement(end);
      const char* link = e == nullptr ? nullptr : e->Attribute("link");
      if (link == nullptr) fail("joint '" + j.name + "' has no <" + end + " link=\"...\"/>");
      const auto found = link_by_name.find(link);
      if (found == link_by_name.end()) {
        fail("joint '" + j.name + "' refers to unknown link '" + link + "'");
      }
      (std::strcmp(end, "parent") == 0 ? j.parent : j.child) = found->second;
    }
    if ((j.type == "revolute" || j.type == "prismatic") &&
        joint->FirstChildElement("limit") == nullptr) {
      fail(j.type + " joint '" + j.name + "' has no <limit>");
    }
    if (j.parent == j.child)
      fail("joint '" + j.name + "' joins link '" + link_names[j.parent] + "' to itself");
    if (parent_joint_of[j.child] >= 0) {
      fail("link '" + link_names[j.child] + "' is the child of two joints ('" +
           raw[parent_joint_of[j.child]].name + "' and '" + j.name + "')");
    }
    parent_joint_of[j.child] = static_cast<int>(raw.size());
    raw.push_back(j);
  }

  // One root, and every link reachable from it (no cycles).
  std::vector<int> roots;
  for (size_t i = 0; i < link_names.size(); ++i) {
    if (parent_joint_of[i] < 0) roots.push_back(static_cast<int>(i));
  }
  if (roots.size() != 1) {
    if (roots.empty()) fail("no root link (the joints form a cycle)");
    fail("more than one root link ('" + link_names[roots[0]] + "' and '" + link_names[roots[1]] +
         "'); a URDF is one tree");
  }
  std::vector<std::vector<int>> child_joints(link_names.size());
  for (size_t j = 0; j < raw.size(); ++j)
    child_joints[raw[j].parent].push_back(static_cast<int>(j));

  // Depth-first order from the root, children in document order: a chain's
  // variables come out contiguous and root-first.
  std::vector<int> link_order;   // new index -> document index
  std::vector<int> joint_order;  // new index -> document index
  std::vector<int> stack{roots[0]};
  while (!stack.empty()) {
    const int link = stack.back();
    stack.pop_back();
    link_order.push_back(link);
    const auto& children = child_joints[link];
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(raw[*it].child);
  }
  if (link_order.size() != link_names.size()) {
    for (size_t i = 0; i < link_names.size(); ++i) {
      if (std::find(link_order.begin(), link_order.end(), static_cast<int>(i)) ==
          link_order.end()) {
        fail("link '" + link_names[i] + "' is not connected to the root link '" +
             link_names[roots[0]] + "' (the joints form a cycle)");
      }
    }
  }
  std::vector<int> new_link_index(link_names.size());
  for (size_t i = 0; i < link_order.size(); ++i)
    new_link_index[link_order[i]] = static_cast<int>(i);
  for (size_t i = 1; i < link_order.size(); ++i)
    joint_order.push_back(parent_joint_of[link_order[i]]);

  // Values, read by urdfdom.
  std::string urdfdom_error;
  const urdf::ModelInterfaceSharedPtr model = ParseWithUrdfdom(xml, &urdfdom_error);
  if (!model) {
    fail("not a valid URDF (" +
         (urdfdom_error.empty() ? std::string("rejected by urdfdom") : urdfdom_error) + ")");
  }

  RobotModel robot;
  robot.name_ = model->getName();
  for (int doc : link_order) {
    Link link;
    link.name = link_names[doc];
    const urdf::LinkConstSharedPtr source_link = model->getLink(link.name);
    if (!source_link) fail("urdfdom did not read link '" + link.name + "'");
    for (const urdf::CollisionSharedPtr& collision : source_link->collision_array) {
      if (!collision || !collision->geometry) continue;
      CollisionShape shape;
      shape.origin = ToPose(collision->origin);
      const urdf::Geometry& g = *collision->geometry;
      switch (g.type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(g);
          shape.type = CollisionShape::Type::kBox;
          shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
          if (!(shape.box_size.minCoeff() > 0)) {
            fail("link '" + link.name + "' has a box of size " + Num(box.dim.x) + " " +
                 Num(box.dim.y) + " " + Num(box.dim.z) + "; sizes must be > 0");
          }
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cylinder = static_cast<const urdf::Cylinder&>(g);
          shape.type = CollisionShape::Type::kCylinder;
          shape.radius = cylinder.radius;
          shape.length = cylinder.length;
          if (!(shape.radius > 0 && shape.length > 0)) {
            fail("link '" + link.name + "' has a cylinder of radius " + Num(shape.radius) +
                 " and length " + Num(shape.length) + "; both must be > 0");
          }
          break;
        }
        case urdf::Geometry::SPHERE: {
          shape.type = CollisionShape::Type::kSphere;
          shape.radius = static_cast<const urdf::Sphere&>(g).radius;
          if (!(shape.radius > 0)) {
            fail("link '" + link.name + "' has a sphere of radius " + Num(shape.radius) +
                 "; it must be > 0");
          }
          break;
        }
        default:
          fail("link '" + link.name +
               "' has a mesh collision geometry; only box, cylinder and sphere are supported");
      }
      link.collision.push_back(shape);
    }
    robot.links_.push_back(std::move(link));
  }

  for (int doc : joint_order) {
    const RawJoint& r = raw[doc];
    const urdf::JointConstSharedPtr source_joint = model->getJoint(r.name);
    if (!source_joint) fail("urdfdom did not read joint '" + r.name + "'");
    Joint joint;
    joint.name = r.name;
    joint.parent_link = new_link_index[r.parent];
    joint.child_link = new_link_index[r.child];
    joint.origin = ToPose(source_joint->parent_to_joint_origin_transform);
    if (r.type == "revolute") joint.type = Joint::Type::kRevolute;
    if (r.type == "continuous") joint.type = Joint::Type::kContinuous;
    if (r.type == "prismatic") joint.type = Joint::Type::kPrismatic;
    if (r.type == "fixed") joint.type = Joint::Type::kFixed;
    if (joint.type != Joint::Type::kFixed) {
      const urdf::Vector3& a = source_joint->axis;
      joint.axis = Eigen::Vector3d(a.x, a.y, a.z);
      if (!(joint.axis.norm() > 1e-9)) fail("joint '" + r.name + "' has a zero axis");
      joint.axis.normalize();
      if (source_joint->limits) {
        joint.lower = source_joint->limits->lower;
        joint.upper = source_joint->limits->upper;
        joint.velocity = source_joint->limits->velocity;
        joint.effort = source_joint->limits->effort;
      }
      if (joint.type == Joint::Type::kContinuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      } else if (!(joint.lower <= joint.upper)) {
        fail("joint '" + r.name + "' has lower limit " + Num(joint.lower) + " > upper limit " +
             Num(joint.upper));
      }
      joint.variable = static_cast<int>(robot.variable_joints_.size());
      robot.variable_joints_.push_back(static_cast<int>(robot.joints_.size()));
    }
    robot.links_[joint.child_link].parent_joint = static_cast<int>(robot.joints_.size());
    robot.joints_.push_back(joint);
  }

  // Allowed pairs: links in one rigid group (joined by fixed joints), and links of
  // two groups joined by one moving joint; then the URDF's disable_collisions.
  const int num_links = static_cast<int>(robot.links_.size());
  std::vector<int> group(num_links);
  for (int i = 0; i < num_links; ++i) group[i] = i;
  for (const Joint& joint : robot.joints_) {  // parents come first in this order
    if (joint.type == Joint::Type::kFixed) group[joint.child_link] = group[joint.parent_link];
  }
  std::set<std::pair<int, int>> allowed;
  auto allow = [&](int a, int b) {
    if (a != b) allowed.emplace(std::min(a, b), std::max(a, b));
  };
  for (int a = 0; a < num_links; ++a) {
    for (int b = a + 1; b < num_links; ++b) {
      if (group[a] == group[b]) allow(a, b);
    }
  }
  for (const Joint& joint : robot.joints_) {
    if (joint.type == Joint::Type::kFixed) continue;
    for (int a = 0; a < num_links; ++a) {
      if (group[a] != group[joint.parent_link]) continue;
      for (int b = 0; b < num_links; ++b) {
        if (group[b] == group[joint.child_link]) allow(a, b);
      }
    }
  }
  for (const XMLElement* pair : Children(root, "disable_collisions")) {
    int index[2];
    for (int k = 0; k < 2; ++k) {
      const char* key = k == 0 ? "link1" : "link2";
      const char* name = pair->Attribute(key);
      if (name == nullptr) {
        fail(fmt::format("<disable_collisions> on line {} has no {}", pair->GetLineNum(), key));
      }
      const auto found = link_by_name.find(name);
      if (found == link_by_name.end()) {
        fail("disable_collisions refers to unknown link '" + std::string(name) + "'");
      }
      index[k] = new_link_index[found->second];
    }
    allow(index[0], index[1]);
  }
  robot.allowed_.assign(allowed.begin(), allowed.end());
  return robot;
}

}  // namespace jig::robot
