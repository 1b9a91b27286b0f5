// Helpers plugin constructors share: robot and tree look-ups that fail with a ParameterError naming the parameter, and
// the declarations (ParamFields) and checks of parameters several plugins have: relative_to, rotations.
#pragma once

#include <string>

#include <Eigen/Core>

#include "rmpkit/param_fields.hpp"
#include "rmpkit/parameters.hpp"
#include "rmpkit/plugin.hpp"
#include "rmpkit/relative_frame.hpp"
#include "rmpkit/robot_model.hpp"
#include "rmpkit/tree.hpp"

namespace rmpkit {

/// The joint named in entry `index` of list parameter `parameter`; throws ParameterError with the nearest names.
const Joint& requireJoint(const RobotModel& robot, const std::string& name, const std::string& parameter, int index);

/// As requireJoint, for a joint with a coordinate of its own: a mimic joint (q = m q_master + c) throws ParameterError
/// naming its master, and `what_to_do` says what to name instead.
const Joint& requireCoordinateJoint(const RobotModel& robot, const std::string& name, const std::string& parameter,
                                    int index, const std::string& what_to_do);

/// The experiment's robot; throws ParameterError "needs a robot, and this tree has none" without one.
const RobotModel& requireRobot(const PluginContext& context);

/// Index of the link (frame) `name`, the value of string parameter `parameter`; throws ParameterError with the
/// nearest names.
int requireLink(const RobotModel& robot, const std::string& name, const std::string& parameter);

/// As requireLink, but an empty name means the world and gives -1 (for reference frames such as relative_to).
int requireLinkOrWorld(const RobotModel& robot, const std::string& name, const std::string& parameter);

/// The frame on `link` (parameter `link`) read in the frame of `relative_to` (parameter `relative_to`; empty: the
/// world), at offset (m) and rotated by rotation in the link's frame; throws as requireRobot and requireLink.
RelativeFrame requireRelativeFrame(const PluginContext& context, const std::string& link,
                                   const std::string& relative_to, const Eigen::Vector3d& offset,
                                   const Eigen::Matrix3d& rotation);

/// A rotation as given by `<prefix>_rpy` and `<prefix>_quaternion` (declareRotation), each empty if not given.
struct RotationParams {
  Eigen::VectorXd rpy;         ///< roll, pitch, yaw about fixed x, y, z (rad), or empty
  Eigen::VectorXd quaternion;  ///< a unit quaternion w x y z, or empty
};

/// Declares the string parameter `relative_to` into `field` (default: its initial value; empty: the world):
/// "link whose frame <what> (empty: the world)".
template <typename T>
void declareRelativeTo(ParamFields<T>& fields, std::string T::*field, const std::string& what) {
  fields.string("relative_to", field, "link whose frame " + what + " (empty: the world)");
}

/// Declares `<prefix>_rpy` (rad) and `<prefix>_quaternion` (w x y z) into `field` (defaults: its initial values,
/// empty), as read by requireRotation: "<what> as roll, pitch, yaw <where> (or give <prefix>_quaternion)" and the
/// quaternion's line.
template <typename T>
void declareRotation(ParamFields<T>& fields, RotationParams T::*field, const std::string& prefix,
                     const std::string& what, const std::string& where) {
  fields.vectorAt(prefix + "_rpy", -1, memberOf(field, &RotationParams::rpy),
                  what + " as roll, pitch, yaw " + where + " (or give " + prefix + "_quaternion)", "rad");
  fields.vectorAt(prefix + "_quaternion", -1, memberOf(field, &RotationParams::quaternion),
                  what + " as a unit quaternion w x y z " + where, "");
}

/// The rotation given as `<prefix>_rpy` (roll, pitch, yaw about fixed x, y, z; rad) or `<prefix>_quaternion`
/// (unit w x y z); neither gives the identity. `what` names the rotation in messages ("goal"). Throws
/// ParameterError for both at once, a wrong size or a non-unit quaternion.
Eigen::Matrix3d requireRotation(const RotationParams& given, const std::string& prefix, const std::string& what);

/// `given`, the value of vector parameter `parameter`, scaled to unit length; throws ParameterError if it is zero.
Eigen::Vector3d requireDirection(const Eigen::Vector3d& given, const std::string& parameter);

/// The target leaf (a leaf with a goal) at tree path `path`, entry `index` of list parameter `parameter`; throws
/// ParameterError "there is no node '<path>'" or "'<path>' is not a target (a leaf with a goal)".
NodeId requireTarget(const RmpTree& tree, const std::string& path, const std::string& parameter, std::size_t index);

}  // namespace rmpkit
