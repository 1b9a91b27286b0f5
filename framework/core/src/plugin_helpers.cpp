#include "rmpkit/plugin_helpers.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace rmpkit {

const Joint& requireJoint(const RobotModel& robot, const std::string& name, const std::string& parameter, int index) {
  if (const auto found = robot.findJoint(name)) return robot.joints()[*found];
  std::vector<std::string> known;
  for (const auto& joint : robot.joints()) known.push_back(joint.name);
  const std::string note = suggestionNote(name, known, "its joints");
  throw ParameterError(parameter, "robot '" + robot.name() + "' has no joint '" + name + "'",
                       note.substr(note.find("note: ") + 6), index);
}

const Joint& requireCoordinateJoint(const RobotModel& robot, const std::string& name, const std::string& parameter,
                                    int index, const std::string& what_to_do) {
  const Joint& joint = requireJoint(robot, name, parameter, index);
  if (joint.isMimic())
    throw ParameterError(parameter, "joint '" + name + "' is a mimic joint of '" + robot.joints()[joint.mimic_of].name +
                                        "' and has no coordinate of its own; " + what_to_do, "", index);
  return joint;
}

const RobotModel& requireRobot(const PluginContext& context) {
  if (!context.robot) throw ParameterError("", "needs a robot, and this tree has none");
  return *context.robot;
}

int requireLink(const RobotModel& robot, const std::string& name, const std::string& parameter) {
  if (const auto found = robot.findLink(name)) return *found;
  std::vector<std::string> known;
  for (const auto& link : robot.links()) known.push_back(link.name);
  const std::string note = suggestionNote(name, known, "its frames");
  throw ParameterError(parameter, "robot '" + robot.name() + "' has no frame '" + name + "'",
                       note.substr(note.find("note: ") + 6));
}

int requireLinkOrWorld(const RobotModel& robot, const std::string& name, const std::string& parameter) {
  return name.empty() ? -1 : requireLink(robot, name, parameter);
}

RelativeFrame requireRelativeFrame(const PluginContext& context, const std::string& link,
                                   const std::string& relative_to, const Eigen::Vector3d& offset,
                                   const Eigen::Matrix3d& rotation) {
  const RobotModel& robot = requireRobot(context);
  return RelativeFrame(requireLink(robot, link, "link"), offset, rotation,
                       requireLinkOrWorld(robot, relative_to, "relative_to"), robot.nv());
}

Eigen::Matrix3d requireRotation(const RotationParams& given, const std::string& prefix, const std::string& what) {
  const std::string rpy_name = prefix + "_rpy", quaternion_name = prefix + "_quaternion";
  const Eigen::VectorXd& rpy = given.rpy;
  const Eigen::VectorXd& quaternion = given.quaternion;
  if (rpy.size() != 0 && quaternion.size() != 0)
    throw ParameterError(quaternion_name, "give the " + what + " as " + rpy_name + " or as " + quaternion_name +
                                              ", not both");
  if (quaternion.size() != 0) {
    if (quaternion.size() != 4)
      throw ParameterError(quaternion_name, "got " + std::to_string(quaternion.size()) + " values, expected 4 (w x y z)");
    if (std::abs(quaternion.norm() - 1.0) > 1e-6)
      throw ParameterError(quaternion_name, "is not of unit norm (norm " + std::to_string(quaternion.norm()) +
                                                "); expected w x y z with w² + x² + y² + z² = 1");
    return Eigen::Quaterniond(quaternion[0], quaternion[1], quaternion[2], quaternion[3]).toRotationMatrix();
  }
  if (rpy.size() == 0) return Eigen::Matrix3d::Identity();
  if (rpy.size() != 3)
    throw ParameterError(rpy_name, "got " + std::to_string(rpy.size()) + " values, expected 3 (roll pitch yaw)");
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d requireDirection(const Eigen::Vector3d& given, const std::string& parameter) {
  if (!(given.norm() > 1e-12))
    throw ParameterError(parameter, "is the zero vector, which has no direction; give a nonzero vector (it is normalised)");
  return given.normalized();
}

NodeId requireTarget(const RmpTree& tree, const std::string& path, const std::string& parameter, std::size_t index) {
  const auto id = tree.findNode(path);
  if (!id) throw ParameterError(parameter, "there is no node '" + path + "'", "", static_cast<int>(index));
  const TreeNode& node = tree.nodes()[static_cast<std::size_t>(*id)];
  if (node.kind != TreeNode::Kind::Leaf || !node.goal)
    throw ParameterError(parameter, "'" + path + "' is not a target (a leaf with a goal)", "", static_cast<int>(index));
  return *id;
}

}  // namespace rmpkit
