// Helpers shared by the framework tests: robots, random states, finite differences, comparisons.
#pragma once

#include <memory>
#include <random>
#include <string>

#include <Eigen/Core>

#include "rmpkit/robot_model.hpp"
#include "support/random_state.hpp"

namespace rmpkit::test {

/// Absolute path of a file below the source tree (robots/..., tests/...).
std::string sourcePath(const std::string& relative);

/// The robot at robots/<relative>, loaded once per call.
std::shared_ptr<const RobotModel> loadRobot(const std::string& relative, const RobotLoadOptions& options = {});

/// A URDF that exercises every joint type, a floating joint in mid-chain and tilted axes.
std::string allJointTypesUrdf();

/// What a run of the rmpkit CLI printed and returned.
struct CliRun {
  int exit_code = -1;  ///< -1 if it did not exit normally
  std::string out;     ///< stdout
  std::string err;     ///< stderr (or, with merge_stderr, empty: it went to out)
};
/// Runs the built rmpkit CLI with a shell-quoted argument string.
CliRun runCli(const std::string& arguments, bool merge_stderr = false);

/// A path in the temporary directory unique to this process: temp/<stem>_<pid><extension>. Tests write there so that two
/// builds' suites (or two ctest jobs) never share a file.
std::string scratchPath(const std::string& name);

/// How many samples a long closed-loop test draws: `full`, or `quick` when the environment sets
/// RMPKIT_QUICK_TESTS=1 (the sanitizer pass of tools/run_tests.sh: the same code ~10x slower, run for memory and
/// undefined-behaviour errors, while the plain pass checks the statistics on the full count).
int sampleCount(int full, int quick);

/// ‖a − b‖ <= tolerance · max(‖b‖, floor) (Frobenius norms): a relative comparison that survives b = 0.
bool relativelyClose(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tolerance, double floor = 1.0);

}  // namespace rmpkit::test
