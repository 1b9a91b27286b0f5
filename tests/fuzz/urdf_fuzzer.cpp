// libFuzzer target for the URDF reader: any input either builds a robot model or gives a RobotModelError;
// anything else (another exception, a crash, a leak, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rmpkit/errors.hpp"
#include "rmpkit/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    rmpkit::RobotModel::fromUrdfString(xml, "fuzz.urdf");
  } catch (const rmpkit::RobotModelError&) {
  }
  return 0;
}
