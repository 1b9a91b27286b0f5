#include "rmpkit/live/robot_interface.hpp"

#include "rmpkit/live/live_frame.hpp"

#include <ctime>

#include "rmpkit/live/device_input.hpp"

namespace rmpkit::live {

// Out of line: the capabilities' type information lives in librmpkit_live, so that dynamic_cast finds them across the
// plugin libraries (see rmp.cpp in the core).
RobotInterface::~RobotInterface() = default;
DeviceInput::~DeviceInput() = default;

SeqLock<BrowserInputSample>& browserInputChannel() {
  static SeqLock<BrowserInputSample> channel;
  return channel;
}

std::atomic<bool>& browserPageServed() {
  static std::atomic<bool> served{false};
  return served;
}

std::int64_t monotonicNanoseconds() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000LL + now.tv_nsec;
}

SimulatedRobotInterface::SimulatedRobotInterface(const Configuration& configuration, double dt)
    : robot_(configuration.robot, configuration.simulation.integrator, configuration.q0, configuration.qd0),
      qdd_(Eigen::VectorXd::Zero(configuration.qd0.size())),
      dt_(dt > 0.0 ? dt : configuration.simulation.dt) {}

bool SimulatedRobotInterface::read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v) noexcept {
  if (q.size() != robot_.q().size() || v.size() != robot_.v().size()) return false;
  q = robot_.q();
  v = robot_.v();
  return true;
}

bool SimulatedRobotInterface::write(const Eigen::Ref<const Eigen::VectorXd>& qdd) noexcept {
  if (qdd.size() != qdd_.size()) return false;
  qdd_ = qdd;
  return robot_.integrate(qdd_, dt_);
}

}  // namespace rmpkit::live
