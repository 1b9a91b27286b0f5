// URDF loading: a located pre-check with TinyXML (line and column for every problem found), then
// urdfdom for the model itself, with its console output captured into our messages.
#include "rmpkit/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

namespace rmpkit {

const char* jointTypeName(JointType type) {
  switch (type) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Floating: return "floating";
  }
  return "unknown";
}

const char* collisionShapeName(CollisionBody::Shape shape) {
  switch (shape) {
    case CollisionBody::Shape::Sphere: return "sphere";
    case CollisionBody::Shape::Box: return "box";
    case CollisionBody::Shape::Cylinder: return "cylinder";
    case CollisionBody::Shape::Mesh: return "mesh";
    case CollisionBody::Shape::Capsule: return "capsule";
  }
  return "unknown";
}

namespace {

/// Collects console_bridge output (urdfdom's error text) while a parse runs.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!captured.empty()) captured += "\n";
    captured += text;
  }
  std::string captured;
};

/// Reads a double attribute; false when absent or not a finite number.
bool readNumber(const TiXmlElement* element, const char* attribute, double* value) {
  const char* text = element->Attribute(attribute);
  if (text == nullptr) return false;
  std::istringstream stream(text);
  stream >> *value;
  return !stream.fail() && std::isfinite(*value);
}

/// "file:row:col: error: " of an element.
std::string whereIs(const std::string& source, const TiXmlElement* element) {
  return source + ":" + std::to_string(element->Row()) + ":" + std::to_string(element->Column()) + ": error: ";
}

/// Every <link> named and named once; the names in file order.
std::vector<std::string> checkLinks(const TiXmlElement* robot, const std::string& source, std::set<std::string>& names,
                                    std::vector<std::string>& errors) {
  std::vector<std::string> list;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr || *name == '\0') {
      errors.push_back(whereIs(source, link) + "a <link> has no name");
      continue;
    }
    if (!names.insert(name).second)
      errors.push_back(whereIs(source, link) + "link '" + name + "' is defined twice");
    else
      list.push_back(name);
  }
  if (list.empty()) errors.push_back(whereIs(source, robot) + "the robot has no <link>");
  return list;
}

/// The URDF's links as a joint sees them: their names, and which joint each child link hangs from so far.
struct LinkIndex {
  std::set<std::string> names;
  std::vector<std::string> list;
  std::map<std::string, std::string> parent_of_child;
  std::map<std::string, const TiXmlElement*> joint_of_child;  ///< child link → the <joint> it hangs from
};

/// A joint's <parent> and <child>: present, naming existing links, every link the child of one joint.
void checkJointLinks(const TiXmlElement* joint, const std::string& name, const std::string& source, LinkIndex& links,
                     std::vector<std::string>& errors) {
  for (const char* role : {"parent", "child"}) {
    const TiXmlElement* element = joint->FirstChildElement(role);
    const char* link = element ? element->Attribute("link") : nullptr;
    if (link == nullptr) {
      errors.push_back(whereIs(source, joint) + "joint '" + name + "' has no <" + role + " link=\"...\"/>");
      continue;
    }
    if (links.names.count(link) == 0) {
      std::string message = whereIs(source, element) + "joint '" + name + "' names " + role + " link '" + link +
                            "', which does not exist";
      errors.push_back(message + suggestionNote(link, links.list, "the links"));
    }
    if (std::string(role) == "child") {
      auto [it, inserted] = links.parent_of_child.emplace(link, name);
      if (inserted) links.joint_of_child.emplace(link, joint);
      if (!inserted)
        errors.push_back(whereIs(source, element) + "link '" + std::string(link) + "' is the child of both joint '" +
                         it->second + "' and joint '" + name + "'");
    }
  }
}

/// A revolute or prismatic joint's <limit>: present, with finite lower < upper.
void checkJointLimit(const TiXmlElement* joint, const std::string& name, const std::string& type,
                     const std::string& source, std::vector<std::string>& errors) {
  const TiXmlElement* limit = joint->FirstChildElement("limit");
  double lower = 0.0, upper = 0.0;
  if (limit == nullptr) {
    errors.push_back(whereIs(source, joint) + "joint '" + name + "' is " + type + " but has no <limit>; expected "
                     "<limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>");
  } else if (!readNumber(limit, "lower", &lower) || !readNumber(limit, "upper", &upper)) {
    errors.push_back(whereIs(source, limit) + "joint '" + name + "': <limit> needs finite 'lower' and 'upper'");
  } else if (!(lower < upper)) {
    std::ostringstream message;
    message << whereIs(source, limit) << "joint '" << name << "': limit lower " << lower << " is not below upper "
            << upper;
    errors.push_back(message.str());
  }
}

/// A moving joint's <axis>, if given: a non-zero vector of 3 finite numbers.
void checkJointAxis(const TiXmlElement* joint, const std::string& name, const std::string& source,
                    std::vector<std::string>& errors) {
  const TiXmlElement* axis = joint->FirstChildElement("axis");
  if (axis == nullptr) return;
  const char* xyz = axis->Attribute("xyz");
  std::istringstream stream(xyz ? xyz : "");
  double x = 0, y = 0, z = 0;
  stream >> x >> y >> z;
  if (stream.fail() || !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) || std::sqrt(x * x + y * y + z * z) < 1e-12)
    errors.push_back(whereIs(source, axis) + "joint '" + name + "': axis '" + (xyz ? xyz : "") +
                     "' is not a non-zero vector of 3 numbers");
}

/// One <joint>: named once, of a supported type, its links, no mimic, its limit and axis.
void checkJoint(const TiXmlElement* joint, const std::string& source, std::set<std::string>& joint_names,
                LinkIndex& links, std::vector<std::string>& errors) {
  static const std::set<std::string> kSupported = {"revolute", "continuous", "prismatic", "fixed", "floating"};
  const char* name_attr = joint->Attribute("name");
  const std::string name = name_attr ? name_attr : "";
  if (name.empty()) {
    errors.push_back(whereIs(source, joint) + "a <joint> has no name");
    return;
  }
  if (!joint_names.insert(name).second) errors.push_back(whereIs(source, joint) + "joint '" + name + "' is defined twice");
  const char* type_attr = joint->Attribute("type");
  const std::string type = type_attr ? type_attr : "";
  if (type == "planar")
    errors.push_back(whereIs(source, joint) + "joint '" + name + "': type 'planar' is not supported; expected revolute, "
                     "continuous, prismatic, fixed or floating");
  else if (kSupported.count(type) == 0)
    errors.push_back(whereIs(source, joint) + "joint '" + name + "': unknown type '" + type +
                     "'; expected revolute, continuous, prismatic, fixed or floating");
  checkJointLinks(joint, name, source, links, errors);
  if (joint->FirstChildElement("mimic") != nullptr)
    errors.push_back(whereIs(source, joint->FirstChildElement("mimic")) + "joint '" + name +
                     "': <mimic> joints are not supported");
  if (type == "revolute" || type == "prismatic") checkJointLimit(joint, name, type, source, errors);
  if (type == "revolute" || type == "continuous" || type == "prismatic") checkJointAxis(joint, name, source, errors);
}

/// Every <origin> (of joints, collisions, visuals, inertials): xyz and rpy, where given, are 3 finite numbers.
void checkOrigins(const TiXmlElement* element, const std::string& source, std::vector<std::string>& errors,
                  const std::string& owner = "") {
  const char* name = element->Attribute("name");
  const std::string described = name ? std::string(" of ") + element->Value() + " '" + name + "'" : owner;
  for (const TiXmlElement* child = element->FirstChildElement(); child; child = child->NextSiblingElement()) {
    if (std::string(child->Value()) == "origin") {
      for (const char* attribute : {"xyz", "rpy"}) {
        const char* text = child->Attribute(attribute);
        if (text == nullptr) continue;
        std::istringstream stream(text);
        double v[3];
        stream >> v[0] >> v[1] >> v[2];
        std::string rest;
        if (stream.fail() || !(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) || (stream >> rest))
          errors.push_back(whereIs(source, child) + "<origin " + attribute + "=\"" + text + "\">" +
                           (name ? "" : std::string(" in <") + element->Value() + ">") + described +
                           ": expected 3 finite numbers");
      }
    }
    checkOrigins(child, source, errors, described);
  }
}

/// Joints whose parent links lead back to their own child: urdfdom would drop those links without a word.
void checkNoLoop(const LinkIndex& links, const std::string& source, std::vector<std::string>& errors) {
  std::set<std::string> reported;
  for (const auto& [start, ignored] : links.joint_of_child) {
    std::vector<std::string> path{start};
    std::string link = start;
    while (true) {
      const auto joint = links.joint_of_child.find(link);
      if (joint == links.joint_of_child.end()) break;
      const char* parent = joint->second->FirstChildElement("parent")->Attribute("link");
      link = parent ? parent : "";
      if (link == start) {
        if (reported.count(start) != 0) break;
        std::string cycle = start;  // parent -> child
        for (auto it = path.rbegin(); it != path.rend(); ++it) cycle += " -> " + *it;
        std::string joints;
        for (const auto& member : path) {
          reported.insert(member);
          joints += std::string(joints.empty() ? "" : ", ") + "'" + links.parent_of_child.at(member) + "'";
        }
        errors.push_back(whereIs(source, links.joint_of_child.at(start)) + "the joints form a loop of links (parent -> child): " + cycle + " through joints " +
                         joints + " (a URDF is a tree: each link hangs from one joint, and a chain of parents ends at the root)");
        break;
      }
      if (std::find(path.begin(), path.end(), link) != path.end()) break;  // a loop above, not through start
      path.push_back(link);
    }
  }
}

/// Checks the URDF text for the problems users make most, each with its line and column.
std::vector<std::string> precheckUrdf(const std::string& xml, const std::string& source) {
  std::vector<std::string> errors;
  TiXmlDocument document;
  document.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (document.Error()) {
    errors.push_back(source + ":" + std::to_string(document.ErrorRow()) + ":" +
                     std::to_string(document.ErrorCol()) + ": error: malformed XML: " + document.ErrorDesc());
    return errors;
  }
  const TiXmlElement* robot = document.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    errors.push_back(source + ":1:1: error: the root element is " +
                     (robot ? "<" + std::string(robot->Value()) + ">" : std::string("missing")) +
                     ", expected <robot>");
    return errors;
  }
  LinkIndex links;
  links.list = checkLinks(robot, source, links.names, errors);
  std::set<std::string> joint_names;
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint"))
    checkJoint(joint, source, joint_names, links, errors);
  checkOrigins(robot, source, errors);
  checkNoLoop(links, source, errors);
  return errors;
}

Pose toPose(const urdf::Pose& pose) {
  Pose result;
  result.t = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond quaternion(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  result.R = quaternion.normalized().toRotationMatrix();
  return result;
}

std::string resolveMeshPath(const std::string& filename, const std::string& source_file) {
  std::string path = filename;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (path.rfind("package://", 0) == 0) return "";  // needs a ROS package index, which we do not have
  std::filesystem::path resolved(path);
  if (resolved.is_relative() && !source_file.empty())
    resolved = std::filesystem::path(source_file).parent_path() / resolved;
  return resolved.lexically_normal().string();
}

/// A URDF <collision> element as a body of link link_index ("link/collision_N" if unnamed); meshes resolved
/// against the URDF file.
CollisionBody collisionBody(const urdf::Collision& collision, int link_index, const std::string& link_name, int count,
                            const std::string& source) {
  CollisionBody body;
  body.link = link_index;
  body.name = collision.name.empty() ? link_name + "/collision_" + std::to_string(count) : collision.name;
  body.origin = toPose(collision.origin);
  const auto& geometry = *collision.geometry;
  switch (geometry.type) {
    case urdf::Geometry::SPHERE:
      body.shape = CollisionBody::Shape::Sphere;
      body.radius = static_cast<const urdf::Sphere&>(geometry).radius;
      break;
    case urdf::Geometry::BOX: {
      body.shape = CollisionBody::Shape::Box;
      const auto& dim = static_cast<const urdf::Box&>(geometry).dim;
      body.box_size = Eigen::Vector3d(dim.x, dim.y, dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER:
      body.shape = CollisionBody::Shape::Cylinder;
      body.radius = static_cast<const urdf::Cylinder&>(geometry).radius;
      body.length = static_cast<const urdf::Cylinder&>(geometry).length;
      break;
    case urdf::Geometry::MESH: {
      body.shape = CollisionBody::Shape::Mesh;
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      body.mesh_filename = mesh.filename;
      body.mesh_path = resolveMeshPath(mesh.filename, source);
      body.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
  }
  return body;
}


std::string readFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw RobotModelError(path + ": error: cannot read URDF: the file does not exist");
  if (std::filesystem::is_directory(path, error))
    throw RobotModelError(path + ": error: cannot read URDF: this is a directory, expected a .urdf file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw RobotModelError(path + ": error: cannot read URDF: the file cannot be opened");
  std::ostringstream content;
  content << stream.rdbuf();
  return content.str();
}

}  // namespace

/// Turns a parsed urdfdom model into a RobotModel (friend of RobotModel).
class UrdfBuilder {
 public:
  static RobotModel build(const urdf::ModelInterface& urdf, const std::string& source,
                          const RobotLoadOptions& options) {
    RobotModel model;
    model.name_ = urdf.getName();
    model.source_file_ = source;
    model.root_pose_ = options.root_pose;
    auto root = urdf.getRoot();
    if (!root) throw RobotModelError(source + ": error: the URDF has no root link");

    if (options.floating_base) {
      std::string world = "world";
      while (urdf.getLink(world)) world = "_" + world;
      Link world_link;
      world_link.name = world;
      model.links_.push_back(world_link);
      Joint joint;
      joint.name = "floating_base";
      joint.type = JointType::Floating;
      joint.parent_link = 0;
      joint.origin = options.root_pose;
      model.root_pose_ = Pose{};
      addLink(model, *root, &joint, source);
    } else {
      addLink(model, *root, nullptr, source);
    }

    int q_index = 0, v_index = 0;
    for (auto& joint : model.joints_) {
      switch (joint.type) {
        case JointType::Fixed: joint.nq = joint.nv = 0; break;
        case JointType::Floating: joint.nq = 7; joint.nv = 6; model.has_floating_ = true; break;
        default: joint.nq = joint.nv = 1; break;
      }
      if (joint.nv > 0) {
        joint.q_index = q_index;
        joint.v_index = v_index;
      }
      q_index += joint.nq;
      v_index += joint.nv;
    }
    model.nq_ = q_index;
    model.nv_ = v_index;
    for (auto& link : model.links_) {
      for (int j = link.parent_joint; j >= 0; j = model.links_[model.joints_[j].parent_link].parent_joint)
        if (model.joints_[j].nv > 0) link.support_joints.insert(link.support_joints.begin(), j);
    }
    return model;
  }

 private:
  // Depth-first: a joint always comes after the joint of its parent link.
  static void addLink(RobotModel& model, const urdf::Link& urdf_link, Joint* parent_joint, const std::string& source) {
    const int link_index = static_cast<int>(model.links_.size());
    Link link;
    link.name = urdf_link.name;
    model.links_.push_back(link);
    if (parent_joint != nullptr) {
      parent_joint->child_link = link_index;
      model.links_[link_index].parent_joint = static_cast<int>(model.joints_.size());
      model.links_[parent_joint->parent_link].child_joints.push_back(static_cast<int>(model.joints_.size()));
      model.joints_.push_back(*parent_joint);
    }
    int collision_count = 0;
    for (const auto& collision : urdf_link.collision_array) {
      if (!collision || !collision->geometry) continue;
      model.collision_bodies_.push_back(collisionBody(*collision, link_index, link.name, collision_count++, source));
    }
    for (const auto& urdf_joint : urdf_link.child_joints) {
      Joint joint;
      joint.name = urdf_joint->name;
      joint.parent_link = link_index;
      joint.origin = toPose(urdf_joint->parent_to_joint_origin_transform);
      const auto& axis = urdf_joint->axis;
      joint.axis = Eigen::Vector3d(axis.x, axis.y, axis.z);
      switch (urdf_joint->type) {
        case urdf::Joint::REVOLUTE: joint.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: joint.type = JointType::Prismatic; break;
        case urdf::Joint::FIXED: joint.type = JointType::Fixed; break;
        case urdf::Joint::FLOATING: joint.type = JointType::Floating; break;
        default:
          throw RobotModelError(source + ": error: joint '" + joint.name + "' has an unsupported type");
      }
      if (joint.type == JointType::Revolute || joint.type == JointType::Continuous ||
          joint.type == JointType::Prismatic)
        joint.axis.normalize();
      if ((joint.type == JointType::Revolute || joint.type == JointType::Prismatic) && urdf_joint->limits) {
        joint.limits.lower = urdf_joint->limits->lower;
        joint.limits.upper = urdf_joint->limits->upper;
      }
      if (urdf_joint->limits && joint.type != JointType::Fixed && joint.type != JointType::Floating) {
        if (urdf_joint->limits->velocity > 0.0) joint.limits.velocity = urdf_joint->limits->velocity;
        if (urdf_joint->limits->effort > 0.0) joint.limits.effort = urdf_joint->limits->effort;
      }
      const urdf::Link* child_link = nullptr;
      for (const auto& candidate : urdf_link.child_links)
        if (candidate && candidate->name == urdf_joint->child_link_name) child_link = candidate.get();
      if (child_link == nullptr)
        throw RobotModelError(source + ": error: joint '" + joint.name + "' has no child link '" +
                              urdf_joint->child_link_name + "'");
      addLink(model, *child_link, &joint, source);
    }
  }
};

RobotModel RobotModel::fromUrdfFile(const std::string& path, const RobotLoadOptions& options) {
  return fromUrdfString(readFile(path), path, options);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source_name,
                                      const RobotLoadOptions& options) {
  const auto problems = precheckUrdf(xml, source_name);
  if (!problems.empty()) {
    std::string message;
    for (const auto& problem : problems) message += (message.empty() ? "" : "\n") + problem;
    throw RobotModelError(message);
  }
  // console_bridge has one global handler: serialise parses so that captures do not mix.
  static std::mutex console_mutex;
  urdf::ModelInterfaceSharedPtr parsed;
  CapturingOutputHandler handler;
  {
    std::lock_guard<std::mutex> lock(console_mutex);
    console_bridge::useOutputHandler(&handler);
    parsed = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!parsed) {
    std::string message = source_name + ": error: urdfdom rejected the URDF";
    if (!handler.captured.empty()) message += "\n  note: urdfdom says: " + handler.captured;
    throw RobotModelError(message);
  }
  return UrdfBuilder::build(*parsed, source_name, options);
}

std::optional<int> RobotModel::findLink(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> RobotModel::findJoint(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int RobotModel::linkIndex(const std::string& name) const {
  if (auto index = findLink(name)) return *index;
  std::vector<std::string> names;
  for (const auto& link : links_) names.push_back(link.name);
  throw RobotModelError(source_file_ + ": error: robot '" + name_ + "' has no frame '" + name + "'" +
                        suggestionNote(name, names, "its frames"));
}

int RobotModel::jointIndex(const std::string& name) const {
  if (auto index = findJoint(name)) return *index;
  std::vector<std::string> names;
  for (const auto& joint : joints_) names.push_back(joint.name);
  throw RobotModelError(source_file_ + ": error: robot '" + name_ + "' has no joint '" + name + "'" +
                        suggestionNote(name, names, "its joints"));
}

std::vector<std::string> RobotModel::configurationNames() const {
  std::vector<std::string> names;
  for (const auto& joint : joints_) {
    if (joint.type == JointType::Floating) {
      for (const char* suffix : {"x", "y", "z", "qw", "qx", "qy", "qz"}) names.push_back(joint.name + "/" + suffix);
    } else if (joint.nq == 1) {
      names.push_back(joint.name);
    }
  }
  return names;
}

std::vector<std::string> RobotModel::velocityNames() const {
  std::vector<std::string> names;
  for (const auto& joint : joints_) {
    if (joint.type == JointType::Floating) {
      for (const char* suffix : {"vx", "vy", "vz", "wx", "wy", "wz"}) names.push_back(joint.name + "/" + suffix);
    } else if (joint.nv == 1) {
      names.push_back(joint.name);
    }
  }
  return names;
}

Eigen::VectorXd RobotModel::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq_);
  for (const auto& joint : joints_)
    if (joint.type == JointType::Floating) q[joint.q_index + 3] = 1.0;
  return q;
}

Eigen::VectorXd RobotModel::lowerLimits() const {
  Eigen::VectorXd limits = Eigen::VectorXd::Constant(nv_, -std::numeric_limits<double>::infinity());
  for (const auto& joint : joints_)
    if (joint.nv == 1) limits[joint.v_index] = joint.limits.lower;
  return limits;
}

Eigen::VectorXd RobotModel::upperLimits() const {
  Eigen::VectorXd limits = Eigen::VectorXd::Constant(nv_, std::numeric_limits<double>::infinity());
  for (const auto& joint : joints_)
    if (joint.nv == 1) limits[joint.v_index] = joint.limits.upper;
  return limits;
}

Eigen::VectorXd RobotModel::velocityLimits() const {
  Eigen::VectorXd limits = Eigen::VectorXd::Constant(nv_, std::numeric_limits<double>::infinity());
  for (const auto& joint : joints_)
    if (joint.nv == 1) limits[joint.v_index] = joint.limits.velocity;
  return limits;
}

void RobotModel::integrate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                           double dt, Eigen::Ref<Eigen::VectorXd> q_out) const {
  for (const auto& joint : joints_) {
    if (joint.nv == 1) {
      q_out[joint.q_index] = q[joint.q_index] + v[joint.v_index] * dt;
    } else if (joint.type == JointType::Floating) {
      const int i = joint.q_index;
      Eigen::Quaterniond rotation(q[i + 3], q[i + 4], q[i + 5], q[i + 6]);
      rotation.normalize();
      const Pose step = se3Exp(v.segment<6>(joint.v_index) * dt);
      const Eigen::Vector3d t = Eigen::Vector3d(q[i], q[i + 1], q[i + 2]) + rotation * step.t;
      Eigen::Quaterniond next = rotation * Eigen::Quaterniond(step.R);
      next.normalize();
      q_out.segment<3>(i) = t;
      q_out[i + 3] = next.w();
      q_out[i + 4] = next.x();
      q_out[i + 5] = next.y();
      q_out[i + 6] = next.z();
    }
  }
}

void RobotModel::checkState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const {
  std::ostringstream message;
  if (q.size() != nq_) message << "configuration has " << q.size() << " values, expected nq = " << nq_;
  else if (v.size() != nv_) message << "velocity has " << v.size() << " values, expected nv = " << nv_;
  else if (!q.allFinite()) message << "configuration is not finite";
  else if (!v.allFinite()) message << "velocity is not finite";
  else return;
  message << " for robot '" << name_ << "' (" << source_file_ << ")";
  if (has_floating_ && q.size() != nq_) message << "; a floating joint takes 7 values x y z qw qx qy qz";
  throw RobotModelError(message.str());
}

}  // namespace rmpkit
