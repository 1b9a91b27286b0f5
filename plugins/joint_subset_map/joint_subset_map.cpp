// map/joint_subset: selected 1-DoF joints of the robot (all of them by default).
//
//   joints:
//     type: map/joint_subset
//     params: {joints: [panda_joint1, panda_joint2]}
#include <rmpkit/plugin.hpp>
#include <rmpkit/plugin_helpers.hpp>
#include <rmpkit/task_maps.hpp>

namespace {

std::vector<std::string> checkedJoints(const rmpkit::PluginContext& context) {
  if (!context.robot) throw rmpkit::ParameterError("", "needs a robot, and this tree has none");
  const rmpkit::RobotModel& robot = *context.robot;
  std::vector<std::string> joints = context.params.list("joints");
  if (joints.empty()) joints = rmpkit::JointSubsetMap::allSingleDofJoints(robot);
  if (joints.empty()) throw rmpkit::ParameterError("joints", "robot '" + robot.name() + "' has no 1-DoF joint to select");
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const rmpkit::Joint& joint = rmpkit::requireJoint(robot, joints[k], "joints", static_cast<int>(k));
    if (joint.nv != 1)
      throw rmpkit::ParameterError("joints", "joint '" + joints[k] + "' is " + rmpkit::jointTypeName(joint.type) +
                                   "; expected revolute, continuous or prismatic joints", "", static_cast<int>(k));
  }
  return joints;
}

/// x = the selected joint coordinates (rad or m); J selects their velocity columns; J̇ẏ = 0.
class JointSubsetPlugin : public rmpkit::JointSubsetMap {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.list("joints", "1-DoF joints to select, in this order; empty: all of them in model order")
        .defaultsTo(std::vector<std::string>{});
    return s;
  }
  explicit JointSubsetPlugin(const rmpkit::PluginContext& context)
      : JointSubsetMap(*context.robot, checkedJoints(context)) {}
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::taskMapPlugin<JointSubsetPlugin>("map/joint_subset",
                                                               "selected 1-DoF joint coordinates (rad or m)"))
