#include "rmpkit/plugin_helpers.hpp"

namespace rmpkit {

const Joint& requireJoint(const RobotModel& robot, const std::string& name, const std::string& parameter, int index) {
  if (const auto found = robot.findJoint(name)) return robot.joints()[*found];
  std::vector<std::string> known;
  for (const auto& joint : robot.joints()) known.push_back(joint.name);
  const std::string note = suggestionNote(name, known, "its joints");
  throw ParameterError(parameter, "robot '" + robot.name() + "' has no joint '" + name + "'",
                       note.substr(note.find("note: ") + 6), index);
}

}  // namespace rmpkit
