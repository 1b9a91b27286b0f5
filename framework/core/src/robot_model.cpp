// URDF loading: a located pre-check with TinyXML (line and column for every problem found), then
// urdfdom for the model itself, with its console output captured into our messages.
#include "rmpkit/robot_model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "package_resolver.hpp"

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

/// "file:row:col" of each <collision> of a link (of its <geometry>'s first child where there is one), in file order.
std::vector<std::string> collisionLocations(const TiXmlElement* link, const std::string& source) {
  std::vector<std::string> locations;
  for (const TiXmlElement* collision = link->FirstChildElement("collision"); collision;
       collision = collision->NextSiblingElement("collision")) {
    const TiXmlElement* geometry = collision->FirstChildElement("geometry");
    const TiXmlElement* shape = geometry && geometry->FirstChildElement() ? geometry->FirstChildElement() : collision;
    locations.push_back(source + ":" + std::to_string(shape->Row()) + ":" + std::to_string(shape->Column()));
  }
  return locations;
}

/// Every <link> named and named once; the names in file order; each link's collision locations.
std::vector<std::string> checkLinks(const TiXmlElement* robot, const std::string& source, std::set<std::string>& names,
                                    std::map<std::string, std::vector<std::string>>& collision_locations,
                                    std::vector<std::string>& errors) {
  std::vector<std::string> list;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr || *name == '\0') {
      errors.push_back(whereIs(source, link) + "a <link> has no name");
      continue;
    }
    collision_locations[name] = collisionLocations(link, source);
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

/// How a <limit> bound's text reads.
enum class BoundText { Missing, Finite, Infinite, NotANumber };

/// A <limit> bound: a finite number, or -inf / inf / ±infinity (any case) for no bound on that side.
BoundText readBound(const TiXmlElement* limit, const char* attribute, double* value) {
  const char* text = limit->Attribute(attribute);
  if (text == nullptr) return BoundText::Missing;
  std::string word;
  for (const char* c = text; *c; ++c)
    if (!std::isspace(static_cast<unsigned char>(*c))) word += static_cast<char>(std::tolower(static_cast<unsigned char>(*c)));
  const bool negative = !word.empty() && word[0] == '-';
  const std::string magnitude = (!word.empty() && (word[0] == '-' || word[0] == '+')) ? word.substr(1) : word;
  if (magnitude == "inf" || magnitude == "infinity") {
    *value = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return BoundText::Infinite;
  }
  return readNumber(limit, attribute, value) ? BoundText::Finite : BoundText::NotANumber;
}

/// "file:row:col: warning: " of an element.
std::string warningAt(const std::string& source, const TiXmlElement* element) {
  return source + ":" + std::to_string(element->Row()) + ":" + std::to_string(element->Column()) + ": warning: ";
}

/// What precheckUrdf finds: errors, warnings, and the position limits of revolute and prismatic joints as rmpkit
/// reads them (a missing bound 0 as urdfdom reads it, ±inf where written), by joint name.
struct UrdfCheck {
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  std::map<std::string, std::pair<double, double>> position_limits;
  std::map<std::string, std::vector<std::string>> collision_locations;  ///< per link, "file:line:col" per <collision>
  bool rewritten = false;  ///< infinite bounds were replaced by 0 for urdfdom, which refuses them
};

/// The warning for bounds left out: urdfdom (so MoveIt and Pinocchio) reads them as 0.
std::string missingBoundsWarning(const std::string& name, bool lower_missing, bool upper_missing, double lower,
                                 double upper) {
  std::ostringstream text;
  text << "joint '" << name << "': <limit> has no "
       << (lower_missing && upper_missing ? "'lower' and no 'upper'" : lower_missing ? "'lower'" : "'upper'")
       << "; read as 0, as urdfdom reads it for MoveIt and Pinocchio: the range is [" << lower << ", " << upper << "]";
  if (lower == upper)
    text << ", so the joint cannot move (MoveIt holds it there; rmp/joint_limits leaves it out); give 'lower' and "
            "'upper', or type=\"continuous\" for a joint that turns freely";
  return text.str();
}

/// Whether an attribute's text is exactly `count` finite numbers (into v), nothing after them.
bool finiteNumbers(const char* text, int count, double* v) {
  if (text == nullptr) return false;
  std::istringstream stream(text);
  for (int k = 0; k < count; ++k)
    if (!(stream >> v[k]) || !std::isfinite(v[k])) return false;
  std::string rest;
  return !(stream >> rest);
}

/// A <limit>'s velocity and effort, where given: finite numbers >= 0 (urdfdom takes a negative velocity as none).
bool limitRatesValid(const TiXmlElement* limit, const std::string& name, const std::string& source,
                     std::vector<std::string>& errors) {
  bool valid = true;
  for (const char* attribute : {"velocity", "effort"}) {
    const char* text = limit->Attribute(attribute);
    double value = 0.0;
    if (text != nullptr && (!finiteNumbers(text, 1, &value) || value < 0.0)) {
      errors.push_back(whereIs(source, limit) + "joint '" + name + "': <limit " + attribute + "=\"" + text +
                       "\">; expected a finite number >= 0 (" + (attribute[0] == 'v' ? "rad/s or m/s" : "N m or N") +
                       ")");
      valid = false;
    }
  }
  return valid;
}

/// A revolute or prismatic joint's <limit>: present, each bound a number or ±inf (urdfdom's 0 when missing, with a
/// warning), lower <= upper. Infinite bounds are replaced by 0 in the document for urdfdom, which refuses them.
void checkJointLimit(TiXmlElement* joint, const std::string& name, const std::string& type, const std::string& source,
                     UrdfCheck& check) {
  TiXmlElement* limit = joint->FirstChildElement("limit");
  if (limit == nullptr) {
    check.errors.push_back(whereIs(source, joint) + "joint '" + name + "' is " + type + " but has no <limit>; expected "
                           "<limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>");
    return;
  }
  double bounds[2] = {0.0, 0.0};
  BoundText kinds[2] = {BoundText::Missing, BoundText::Missing};
  const char* attributes[2] = {"lower", "upper"};
  bool valid = true;
  for (int side = 0; side < 2; ++side) {
    kinds[side] = readBound(limit, attributes[side], &bounds[side]);
    if (kinds[side] == BoundText::NotANumber) {
      check.errors.push_back(whereIs(source, limit) + "joint '" + name + "': <limit " + attributes[side] + "=\"" +
                             limit->Attribute(attributes[side]) + "\"> is not a number; expected a finite number, or "
                             "-inf / inf for no bound on that side");
      valid = false;
    }
  }
  if (!limitRatesValid(limit, name, source, check.errors)) valid = false;
  if (!valid) return;
  if (!(bounds[0] <= bounds[1])) {
    std::ostringstream message;
    message << whereIs(source, limit) << "joint '" << name << "': limit lower " << bounds[0]
            << " is not below upper " << bounds[1];
    check.errors.push_back(message.str());
    return;
  }
  const bool lower_missing = kinds[0] == BoundText::Missing, upper_missing = kinds[1] == BoundText::Missing;
  if (lower_missing || upper_missing)
    check.warnings.push_back(warningAt(source, limit) +
                             missingBoundsWarning(name, lower_missing, upper_missing, bounds[0], bounds[1]));
  else if (bounds[0] == bounds[1])
    check.warnings.push_back(warningAt(source, limit) + "joint '" + name + "': lower and upper are equal, so the "
                             "joint cannot move (MoveIt holds it there; rmp/joint_limits leaves it out)");
  for (int side = 0; side < 2; ++side) {
    if (kinds[side] != BoundText::Infinite) continue;
    check.warnings.push_back(warningAt(source, limit) + "joint '" + name + "': " + attributes[side] + " " +
                             (bounds[side] < 0 ? "-inf" : "inf") + ": no bound on that side (ROS 1's urdfdom reads "
                             "it so for MoveIt and Pinocchio; Debian's urdfdom refuses it, so rmpkit reads it itself); "
                             "rmp/joint_limits leaves the joint out");
    limit->SetAttribute(attributes[side], "0");
    check.rewritten = true;
  }
  check.position_limits[name] = {bounds[0], bounds[1]};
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

/// One <joint>: named once, of a supported type, its links, its limit and axis.
void checkJoint(TiXmlElement* joint, const std::string& source, std::set<std::string>& joint_names, LinkIndex& links,
                UrdfCheck& check) {
  std::vector<std::string>& errors = check.errors;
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
  if (type == "revolute" || type == "prismatic") checkJointLimit(joint, name, type, source, check);
  if (const TiXmlElement* limit = joint->FirstChildElement("limit"); limit && type == "continuous")
    limitRatesValid(limit, name, source, errors);
  if (type == "revolute" || type == "continuous" || type == "prismatic") checkJointAxis(joint, name, source, errors);
}

/// One <geometry>'s shape: sphere radius, box size, cylinder radius and length finite and > 0, a mesh's scale (if
/// given) 3 finite non-zero numbers. urdfdom drops a <collision> whose geometry it cannot read without a word.
void checkGeometry(const TiXmlElement* geometry, const std::string& owner, const std::string& source,
                   std::vector<std::string>& errors) {
  const TiXmlElement* shape = geometry->FirstChildElement();
  if (shape == nullptr) {
    errors.push_back(whereIs(source, geometry) + "<geometry>" + owner + " is empty; expected <box>, <sphere>, "
                     "<cylinder> or <mesh>");
    return;
  }
  const std::string kind = shape->Value();
  const auto require = [&](const char* attribute, int count, bool positive, const char* expected) {
    double v[3] = {1.0, 1.0, 1.0};
    const char* text = shape->Attribute(attribute);
    bool ok = finiteNumbers(text, count, v);
    for (int k = 0; k < count && ok; ++k) ok = positive ? v[k] > 0.0 : v[k] != 0.0;
    if (!ok)
      errors.push_back(whereIs(source, shape) + "<" + kind + (text ? " " + std::string(attribute) + "=\"" + text + "\">"
                                                                   : "> has no '" + std::string(attribute) + "'") +
                       owner + ": expected " + expected);
  };
  if (kind == "sphere") {
    require("radius", 1, true, "a finite radius > 0 (m)");
  } else if (kind == "box") {
    require("size", 3, true, "3 finite sides > 0 (m)");
  } else if (kind == "cylinder") {
    require("radius", 1, true, "a finite radius > 0 (m)");
    require("length", 1, true, "a finite length > 0 (m)");
  } else if (kind == "mesh") {
    if (shape->Attribute("scale")) require("scale", 3, false, "3 finite non-zero scale factors");
  } else {
    errors.push_back(whereIs(source, shape) + "<" + kind + ">" + owner + ": unknown geometry; expected <box>, "
                     "<sphere>, <cylinder> or <mesh>");
  }
}

/// Every link's <collision> and <visual> geometry (checkGeometry) and <inertial> mass (finite, >= 0).
void checkLinkContents(const TiXmlElement* robot, const std::string& source, std::vector<std::string>& errors) {
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    const std::string owner = std::string(" of link '") + (name ? name : "") + "'";
    for (const char* part : {"collision", "visual"})
      for (const TiXmlElement* element = link->FirstChildElement(part); element;
           element = element->NextSiblingElement(part))
        if (const TiXmlElement* geometry = element->FirstChildElement("geometry"))
          checkGeometry(geometry, " in <" + std::string(part) + ">" + owner, source, errors);
    for (const TiXmlElement* inertial = link->FirstChildElement("inertial"); inertial;
         inertial = inertial->NextSiblingElement("inertial"))
      if (const TiXmlElement* mass = inertial->FirstChildElement("mass")) {
        double value = 0.0;
        const char* text = mass->Attribute("value");
        if (!finiteNumbers(text, 1, &value) || value < 0.0)
          errors.push_back(whereIs(source, mass) + "<mass value=\"" + (text ? text : "") + "\">" + owner +
                           ": expected a finite mass >= 0 (kg)");
      }
  }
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
      const TiXmlElement* parent_element = joint->second->FirstChildElement("parent");  // absent: reported already
      const char* parent = parent_element ? parent_element->Attribute("link") : nullptr;
      if (parent == nullptr) break;
      link = parent;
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

bool isMovingType(const std::string& type) { return type == "revolute" || type == "continuous" || type == "prismatic"; }

/// One <mimic> of joint name: it follows an existing moving joint that has its own coordinate, multiplier non-zero
/// and offset finite. types: every joint's type by name; mimics: the joints that have a <mimic>.
void checkMimic(const TiXmlElement* joint, const TiXmlElement* mimic, const std::map<std::string, std::string>& types,
                const std::set<std::string>& mimics, const std::string& source, std::vector<std::string>& errors) {
  const std::string name = joint->Attribute("name");
  const std::string type = types.at(name);
  const std::string at = whereIs(source, mimic) + "joint '" + name + "': <mimic";
  if (!isMovingType(type))
    errors.push_back(at + "> on a " + type + " joint; expected a revolute, continuous or prismatic joint");
  const char* master = mimic->Attribute("joint");
  if (master == nullptr || *master == '\0') {
    errors.push_back(at + "> has no joint=\"...\"; expected the name of the joint it follows");
  } else if (types.count(master) == 0) {
    std::vector<std::string> names;
    for (const auto& [other, kind] : types) names.push_back(other);
    errors.push_back(at + " joint=\"" + master + "\">: there is no joint '" + master + "'" +
                     suggestionNote(master, names, "the joints"));
  } else if (master == name) {
    errors.push_back(at + " joint=\"" + master + "\">: a joint cannot follow itself");
  } else if (mimics.count(master) != 0) {
    errors.push_back(at + " joint=\"" + master + "\">: '" + master + "' is itself a mimic joint; expected a joint "
                     "with its own coordinate (chains of mimic joints are not supported: let both follow the first)");
  } else if (!isMovingType(types.at(master))) {
    errors.push_back(at + " joint=\"" + master + "\">: '" + master + "' is " + types.at(master) +
                     "; expected a revolute, continuous or prismatic joint to follow");
  }
  double value = 0.0;
  if (mimic->Attribute("multiplier") != nullptr && (!readNumber(mimic, "multiplier", &value) || value == 0.0))
    errors.push_back(at + " multiplier=\"" + mimic->Attribute("multiplier") + "\">: expected a finite non-zero number "
                     "(a joint that does not move is a fixed joint)");
  if (mimic->Attribute("offset") != nullptr && !readNumber(mimic, "offset", &value))
    errors.push_back(at + " offset=\"" + mimic->Attribute("offset") + "\">: expected a finite number");
}

/// Every <mimic> of the robot, once all joints are known (a mimic may name a joint further down the file).
void checkMimics(const TiXmlElement* robot, const std::string& source, std::vector<std::string>& errors) {
  std::map<std::string, std::string> types;
  std::set<std::string> mimics;
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const char* type = joint->Attribute("type");
    if (name == nullptr || *name == '\0') continue;
    types.emplace(name, type ? type : "");
    if (joint->FirstChildElement("mimic") != nullptr) mimics.insert(name);
  }
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint"))
    if (const TiXmlElement* mimic = joint->FirstChildElement("mimic"); mimic && joint->Attribute("name") &&
                                                                       *joint->Attribute("name") != '\0')
      checkMimic(joint, mimic, types, mimics, source, errors);
}

/// The first element below element (depth first) in the xacro namespace ("xacro:..."), or null.
const TiXmlElement* firstXacroElement(const TiXmlElement* element) {
  for (const TiXmlElement* child = element->FirstChildElement(); child; child = child->NextSiblingElement()) {
    if (std::string(child->Value()).rfind("xacro:", 0) == 0) return child;
    if (const TiXmlElement* found = firstXacroElement(child)) return found;
  }
  return nullptr;
}

/// What to do with a xacro file: expand it with ROS's xacro, which Debian does not package.
std::string xacroAdvice(const std::string& source) {
  return "rmpkit reads URDF, not xacro macros; expand it first: xacro " + source +
         " > model.urdf (xacro comes with ROS, e.g. ros-humble-xacro; Debian has no package of it), then load model.urdf";
}

/// A xacro document (xmlns:xacro on <robot>, or an element xacro:...) as one error at its first sign.
std::optional<std::string> xacroProblem(const TiXmlElement* robot, const std::string& source) {
  if (robot->Attribute("xmlns:xacro") != nullptr)
    return whereIs(source, robot) + "this is a xacro file (<robot xmlns:xacro=...>); " + xacroAdvice(source);
  if (const TiXmlElement* element = firstXacroElement(robot))
    return whereIs(source, element) + "this is a xacro file (<" + element->Value() + ">); " + xacroAdvice(source);
  return std::nullopt;
}

/// Checks the URDF text for the problems users make most, each with its line and column; the text urdfdom is to
/// parse (infinite bounds replaced) in *urdfdom_xml when the check rewrote it.
/// Messages "SOURCE:LINE:COL: ..." in file order (the checks run part by part); the others keep their place last.
void sortByPlace(std::vector<std::string>& messages, const std::string& source) {
  const auto place = [&](const std::string& message) {
    long line = 0, column = 0;
    if (message.compare(0, source.size() + 1, source + ":") == 0)
      std::sscanf(message.c_str() + source.size() + 1, "%ld:%ld", &line, &column);
    return std::make_pair(line > 0 ? line : std::numeric_limits<long>::max(), column);
  };
  std::stable_sort(messages.begin(), messages.end(),
                   [&](const std::string& a, const std::string& b) { return place(a) < place(b); });
}

UrdfCheck precheckUrdf(const std::string& xml, const std::string& source, std::string* urdfdom_xml) {
  UrdfCheck check;
  // TinyXML 2.6 trusts lead bytes and reads past the end of a text that ends inside a sequence: checked first.
  if (const std::size_t bad = firstInvalidUtf8(xml); bad != std::string::npos) {
    check.errors.push_back(source + ":" + textPosition(xml, bad) + ": error: " + notUtf8Problem(xml, bad) +
                           " (is it a URDF file?)");
    return check;
  }
  TiXmlDocument document;
  document.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (document.Error()) {
    check.errors.push_back(source + ":" + std::to_string(document.ErrorRow()) + ":" +
                           std::to_string(document.ErrorCol()) + ": error: malformed XML: " + document.ErrorDesc());
    return check;
  }
  TiXmlElement* robot = document.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    check.errors.push_back(source + ":1:1: error: the root element is " +
                           (robot ? "<" + std::string(robot->Value()) + ">" : std::string("missing")) +
                           ", expected <robot>");
    return check;
  }
  if (auto problem = xacroProblem(robot, source)) {
    check.errors.push_back(*problem);
    return check;
  }
  LinkIndex links;
  links.list = checkLinks(robot, source, links.names, check.collision_locations, check.errors);
  std::set<std::string> joint_names;
  for (TiXmlElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint"))
    checkJoint(joint, source, joint_names, links, check);
  checkMimics(robot, source, check.errors);
  checkOrigins(robot, source, check.errors);
  checkLinkContents(robot, source, check.errors);
  checkNoLoop(links, source, check.errors);
  sortByPlace(check.errors, source);
  if (check.rewritten) {
    TiXmlPrinter printer;
    document.Accept(&printer);
    *urdfdom_xml = printer.CStr();
  }
  return check;
}

Pose toPose(const urdf::Pose& pose) {
  Pose result;
  result.t = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond quaternion(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  result.R = quaternion.normalized().toRotationMatrix();
  return result;
}

/// A <mesh>'s file, through the resolver; where it was looked for if not found.
void resolveMesh(CollisionBody& body, PackageResolver& resolver, const std::string& source) {
  MeshResolution resolution = resolver.resolve(body.mesh_filename, source);
  body.mesh_path = resolution.path;
  body.mesh_searched = std::move(resolution.searched);
}

/// A URDF <collision> element as a body of link link_index ("link/collision_N" if unnamed); meshes resolved
/// against the URDF file and the package folders.
CollisionBody collisionBody(const urdf::Collision& collision, int link_index, const std::string& link_name, int count,
                            const std::string& source, PackageResolver& resolver) {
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
      resolveMesh(body, resolver, source);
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
                          const RobotLoadOptions& options, const UrdfCheck& check) {
    RobotModel model;
    model.warnings_ = check.warnings;
    PackageResolver resolver(options);
    const BuildContext context{source, resolver, check};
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
      addLink(model, *root, &joint, context);
    } else {
      addLink(model, *root, nullptr, context);
    }
    applyPositionLimits(model, check);
    linkMimics(model, urdf);
    assignCoordinates(model);
    narrowMasterLimits(model, source);
    for (auto& link : model.links_) {
      for (int j = link.parent_joint; j >= 0; j = model.links_[model.joints_[j].parent_link].parent_joint)
        if (model.joints_[j].nv > 0 || model.joints_[j].isMimic()) link.support_joints.insert(link.support_joints.begin(), j);
    }
    return model;
  }

 private:
  /// Position limits as the pre-check read them (urdfdom's 0 for a missing bound, ±inf where written); every joint's
  /// urdf_limits the limits as given.
  static void applyPositionLimits(RobotModel& model, const UrdfCheck& check) {
    for (auto& joint : model.joints_) {
      const auto limits = check.position_limits.find(joint.name);
      if (limits != check.position_limits.end() && joint.type != JointType::Floating) {
        joint.limits.lower = limits->second.first;
        joint.limits.upper = limits->second.second;
      }
      joint.urdf_limits = joint.limits;
    }
  }

  /// Each <mimic>: the joint it follows, multiplier and offset (the pre-check made sure the master exists).
  static void linkMimics(RobotModel& model, const urdf::ModelInterface& urdf) {
    for (auto& joint : model.joints_) {
      const auto urdf_joint = urdf.getJoint(joint.name);
      if (!urdf_joint || !urdf_joint->mimic) continue;
      joint.mimic_of = *model.findJoint(urdf_joint->mimic->joint_name);
      joint.mimic_multiplier = urdf_joint->mimic->multiplier;
      joint.mimic_offset = urdf_joint->mimic->offset;
    }
  }

  /// Coordinates in joint order: one per revolute, continuous and prismatic joint, 7 (q) and 6 (v) per floating
  /// joint, none for fixed and mimic joints; a mimic joint reads its master's.
  static void assignCoordinates(RobotModel& model) {
    int q_index = 0, v_index = 0;
    for (auto& joint : model.joints_) {
      switch (joint.type) {
        case JointType::Fixed: joint.nq = joint.nv = 0; break;
        case JointType::Floating: joint.nq = 7; joint.nv = 6; model.has_floating_ = true; break;
        default: joint.nq = joint.nv = joint.isMimic() ? 0 : 1; break;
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
    for (auto& joint : model.joints_) {
      if (!joint.isMimic()) continue;
      joint.q_index = model.joints_[joint.mimic_of].q_index;
      joint.v_index = model.joints_[joint.mimic_of].v_index;
    }
  }

  /// A master's box narrowed to where every mimic joint following it stays inside its own limits: for
  /// q_j = m q + c in [l_j, u_j], q in [(l_j − c)/m, (u_j − c)/m] (ends swapped for m < 0); |q̇| <= v_j/|m|.
  static void narrowMasterLimits(RobotModel& model, const std::string& source) {
    for (const auto& joint : model.joints_) {
      if (!joint.isMimic()) continue;
      Joint& master = model.joints_[joint.mimic_of];
      const double m = joint.mimic_multiplier, c = joint.mimic_offset;
      double low = (joint.limits.lower - c) / m, high = (joint.limits.upper - c) / m;
      if (m < 0) std::swap(low, high);
      master.limits.lower = std::max(master.limits.lower, low);
      master.limits.upper = std::min(master.limits.upper, high);
      master.limits.velocity = std::min(master.limits.velocity, joint.limits.velocity / std::abs(m));
      if (master.limits.lower > master.limits.upper) {
        std::ostringstream message;
        message << source << ": error: joint '" << master.name << "' has no position that keeps mimic joint '"
                << joint.name << "' (q = " << m << " q_" << master.name << " + " << c << ") inside its limits ["
                << joint.limits.lower << ", " << joint.limits.upper << "]; '" << master.name << "' allows ["
                << master.urdf_limits.lower << ", " << master.urdf_limits.upper << "]";
        throw RobotModelError(message.str());
      }
    }
  }

  // Depth-first: a joint always comes after the joint of its parent link.
  /// What building needs besides the model: the file's name, the mesh resolver, the pre-check's findings.
  struct BuildContext {
    const std::string& source;
    PackageResolver& resolver;
    const UrdfCheck& check;
  };

  /// The link's collision bodies, each mesh with the location of its <mesh> element.
  static void addCollisionBodies(RobotModel& model, const urdf::Link& urdf_link, int link_index,
                                 const BuildContext& context) {
    const auto locations = context.check.collision_locations.find(urdf_link.name);
    int collision_count = 0;
    for (std::size_t k = 0; k < urdf_link.collision_array.size(); ++k) {
      const auto& collision = urdf_link.collision_array[k];
      if (!collision || !collision->geometry) continue;
      CollisionBody body =
          collisionBody(*collision, link_index, urdf_link.name, collision_count++, context.source, context.resolver);
      if (body.shape == CollisionBody::Shape::Mesh && locations != context.check.collision_locations.end() &&
          k < locations->second.size())
        body.mesh_location = locations->second[k];
      model.collision_bodies_.push_back(std::move(body));
    }
  }

  /// The files of the link's <visual> meshes, resolved as collision meshes are (a viewer draws them).
  static void addVisualMeshes(RobotModel& model, const urdf::Link& urdf_link, const BuildContext& context) {
    for (const auto& visual : urdf_link.visual_array) {
      if (!visual || !visual->geometry || visual->geometry->type != urdf::Geometry::MESH) continue;
      const std::string& filename = static_cast<const urdf::Mesh&>(*visual->geometry).filename;
      if (model.visual_mesh_files_.count(filename) == 0)
        model.visual_mesh_files_[filename] = context.resolver.resolve(filename, context.source).path;
    }
  }

  static void addLink(RobotModel& model, const urdf::Link& urdf_link, Joint* parent_joint, const BuildContext& context) {
    const std::string& source = context.source;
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
    addCollisionBodies(model, urdf_link, link_index, context);
    addVisualMeshes(model, urdf_link, context);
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
      addLink(model, *child_link, &joint, context);
    }
  }
};

RobotModel RobotModel::fromUrdfFile(const std::string& path, const RobotLoadOptions& options) {
  if (std::filesystem::path(path).extension() == ".xacro")
    throw RobotModelError(path + ": error: this is a xacro file (by its name); " + xacroAdvice(path));
  return fromUrdfString(readFile(path), path, options);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source_name,
                                      const RobotLoadOptions& options) {
  std::string urdfdom_xml;
  const UrdfCheck check = precheckUrdf(xml, source_name, &urdfdom_xml);
  if (!check.errors.empty()) {
    std::string message;
    for (const auto& problem : check.errors) message += (message.empty() ? "" : "\n") + problem;
    throw RobotModelError(message);
  }
  // console_bridge has one global handler: serialise parses so that captures do not mix.
  static std::mutex console_mutex;
  urdf::ModelInterfaceSharedPtr parsed;
  CapturingOutputHandler handler;
  {
    std::lock_guard<std::mutex> lock(console_mutex);
    console_bridge::useOutputHandler(&handler);
    parsed = urdf::parseURDF(check.rewritten ? urdfdom_xml : xml);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!parsed) {
    std::string message = source_name + ": error: urdfdom rejected the URDF";
    if (!handler.captured.empty()) message += "\n  note: urdfdom says: " + handler.captured;
    throw RobotModelError(message);
  }
  return UrdfBuilder::build(*parsed, source_name, options, check);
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
