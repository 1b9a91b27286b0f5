#include "support/test_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>

namespace rmpkit::test {

std::string sourcePath(const std::string& relative) { return std::string(RMPKIT_SOURCE_DIR) + "/" + relative; }

std::shared_ptr<const RobotModel> loadRobot(const std::string& relative, const RobotLoadOptions& options) {
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(sourcePath("robots/" + relative), options));
}

std::string allJointTypesUrdf() {
  return R"(<?xml version="1.0"?>
<robot name="all_joint_types">
  <link name="base"/>
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/><link name="tip"/>
  <link name="side"/>
  <joint name="j_revolute" type="revolute">
    <parent link="base"/><child link="a"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.5"/><axis xyz="0.2 1 0.4"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>
  <joint name="j_prismatic" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.4 0.1 0" rpy="-0.4 0.1 0.2"/><axis xyz="1 0.3 -0.5"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <joint name="j_continuous" type="continuous">
    <parent link="b"/><child link="c"/>
    <origin xyz="0 0.3 0.2" rpy="0.7 0 -0.3"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j_floating" type="floating">
    <parent link="c"/><child link="d"/>
    <origin xyz="0.2 0 0.1" rpy="0 0.5 0"/>
  </joint>
  <joint name="j_fixed" type="fixed">
    <parent link="d"/><child link="e"/>
    <origin xyz="0.05 0.1 -0.2" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="j_last" type="revolute">
    <parent link="e"/><child link="tip"/>
    <origin xyz="0.3 0 0" rpy="0 0 0.4"/><axis xyz="1 -1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <joint name="j_side" type="revolute">
    <parent link="a"/><child link="side"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="3"/>
  </joint>
</robot>
)";
}

std::string scratchPath(const std::string& name) {
  const std::filesystem::path file(name);  // the process id goes before the extension: name_<pid>.csv
  return (std::filesystem::temp_directory_path() /
          (file.stem().string() + "_" + std::to_string(::getpid()) + file.extension().string()))
      .string();
}

int sampleCount(int full, int quick) {
  const char* flag = std::getenv("RMPKIT_QUICK_TESTS");
  return flag != nullptr && std::string(flag) == "1" ? quick : full;
}

CliRun runCli(const std::string& arguments, bool merge_stderr) {
  const std::string err_file = "/tmp/rmpkit_cli_err_" + std::to_string(::getpid());
  const std::string command =
      std::string(RMPKIT_CLI) + " " + arguments + (merge_stderr ? " 2>&1" : " 2>" + err_file);
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!merge_stderr) {
    std::ifstream file(err_file);
    std::ostringstream err;
    err << file.rdbuf();
    run.err = err.str();
    std::remove(err_file.c_str());
  }
  return run;
}

bool relativelyClose(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tolerance, double floor) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  return (a - b).norm() <= tolerance * std::max(b.norm(), floor);
}

}  // namespace rmpkit::test
