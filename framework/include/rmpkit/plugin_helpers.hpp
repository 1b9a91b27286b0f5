// Helpers plugin constructors share: robot look-ups that fail with a ParameterError naming the parameter.
#pragma once

#include <string>

#include "rmpkit/parameters.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// The joint named in entry `index` of list parameter `parameter`; throws ParameterError with the nearest names.
const Joint& requireJoint(const RobotModel& robot, const std::string& name, const std::string& parameter, int index);

}  // namespace rmpkit
