// The `rmpkit robot` command, run as a user runs it: output values against the library, errors and exit codes.
#include <cstdio>
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

using Run = test::CliRun;
Run runCli(const std::string& arguments) { return test::runCli(arguments, true); }

/// Reads every number in a text in order (the JSON output's values).
std::vector<double> numbersIn(const std::string& text) {
  std::vector<double> values;
  const char* p = text.c_str();
  while (*p) {
    if ((*p >= '0' && *p <= '9') || *p == '-') {
      char* end = nullptr;
      values.push_back(std::strtod(p, &end));
      p = end;
    } else {
      ++p;
    }
  }
  return values;
}

}  // namespace

TEST_CASE("rmpkit robot --json prints the library's pose, Jacobian and J̇q̇", "[cli]") {
  const std::string urdf = test::sourcePath("robots/free_flyer/inspection_drone.urdf");
  const auto robot = test::loadRobot("free_flyer/inspection_drone.urdf");
  const Run run = runCli("robot " + urdf + " --frame tool_tip --q 0.1,0.2,1.5,0.9238795325112867,0,0,0.3826834323650898 "
                                "--qd 0.3,0,0,0,0.2,1.0 --json");
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::StartsWith("{\"frame\": \"tool_tip\", \"position\": ["));
  CHECK_THAT(run.out, Catch::Contains("\"rotation\": [[") && Catch::Contains("\"jacobian\": [[") &&
                          Catch::Contains("\"jdot_qdot\": ["));
  Eigen::VectorXd q(7), v(6);
  q << 0.1, 0.2, 1.5, 0.9238795325112867, 0, 0, 0.3826834323650898;
  v << 0.3, 0, 0, 0, 0.2, 1.0;
  Kinematics kinematics(*robot);
  kinematics.update(q, v);
  const int link = robot->linkIndex("tool_tip");
  Eigen::MatrixXd J(6, 6);
  kinematics.frameJacobian(link, Eigen::Vector3d::Zero(), J);
  std::vector<double> expected;
  for (int i = 0; i < 3; ++i) expected.push_back(kinematics.linkPose(link).t[i]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) expected.push_back(kinematics.linkPose(link).R(r, c));
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) expected.push_back(J(r, c));
  const auto jdot = kinematics.frameJdotV(link, Eigen::Vector3d::Zero());
  for (int i = 0; i < 6; ++i) expected.push_back(jdot[i]);
  const auto printed = numbersIn(run.out.substr(run.out.find("position")));
  REQUIRE(printed.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(printed[i] == expected[i]);  // %.17g round-trips
}

TEST_CASE("rmpkit robot lists links, joints, frames and collision bodies", "[cli]") {
  const Run run = runCli("robot " + test::sourcePath("robots/panda/panda.urdf"));
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("robot 'panda' from "));
  CHECK_THAT(run.out, Catch::Contains("nq = 7, nv = 7"));
  CHECK_THAT(run.out, Catch::Contains("panda_joint4  revolute  panda_link3 -> panda_link4  axis [0, 0, 1]  limits "
                                      "[-3.0718, -0.0698] rad  |v| <= 2.175 rad/s  q[3] v[3]"));
  CHECK_THAT(run.out, Catch::Contains("frames (10):"));
  CHECK_THAT(run.out, Catch::Contains("collision bodies ("));
}

TEST_CASE("rmpkit robot reports bad input with exit code 2", "[cli][errors]") {
  const std::string panda = test::sourcePath("robots/panda/panda.urdf");
  const std::string drone = test::sourcePath("robots/free_flyer/inspection_drone.urdf");
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {panda + " --frame panda_lnk8 --q 0,0,0,0,0,0,0", "error: robot 'panda' has no frame 'panda_lnk8'\n  note: did you mean 'panda_link8'"},
      {panda + " --frame panda_link8 --q 0,0,0", "rmpkit robot: error: --q has 3 values, robot 'panda' expects nq = 7\n"},
      {panda + " --frame panda_link8 --q 0,0,x,0,0,0,0", "rmpkit robot: error: --q: 'x' is not a finite number (in '0,0,x,0,0,0,0')\n"},
      {panda + " --frame panda_link8 --q 0,0,0,0,0,0,nan", "rmpkit robot: error: --q: 'nan' is not a finite number"},
      {panda + " --frame panda_link8", "rmpkit robot: error: --frame needs --q with 7 values\n"},
      {panda + " --frobnicate", "rmpkit robot: error: unknown option '--frobnicate'\nusage: rmpkit robot URDF"},
      {"/no/such.urdf", "/no/such.urdf: error: cannot read URDF: the file does not exist\n"},
      {"", "rmpkit robot: error: missing URDF file\n"},
      {drone + " --frame tool_tip --q 0,0,0,2,0,0,0", "rmpkit robot: error: --q: the quaternion of floating joint 'base_free' has norm 2, expected 1 (order qw qx qy qz)\n"},
      {drone + " --frame tool_tip --q 0,0,0,1,0,0,0 --qd 1,2", "rmpkit robot: error: --qd has 2 values, robot 'inspection_drone' expects nv = 6 (a floating joint takes the body twist vx vy vz wx wy wz)\n"},
  };
  for (const auto& c : cases) {
    INFO("rmpkit robot " << c.arguments);
    const Run run = runCli("robot " + c.arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.out, Catch::Contains(c.message));
  }
  const Run unknown = runCli("frobnicate");
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.out, Catch::StartsWith("rmpkit: error: unknown command 'frobnicate'; expected run, live, check, step, describe, plugins, study, merge, plot, view, new-plugin or robot\n"));
}

TEST_CASE("rmpkit robot shows mimic joints, narrowed limits, limit warnings and package:// meshes", "[cli][mimic]") {
  const Run mimic = runCli("robot " + test::sourcePath("robots/mimic_gripper/mimic_gripper.urdf"));
  REQUIRE(mimic.exit_code == 0);
  CHECK_THAT(mimic.out, Catch::Contains("left_finger_joint  prismatic  hand -> left_finger  axis [0, 1, 0]  limits "
                                        "[0, 0.035] m (URDF [0, 0.04], narrowed by its mimic joints)"));
  CHECK_THAT(mimic.out, Catch::Contains("mimic: q = 1 * left_finger_joint + 0 (no coordinate of its own)"));
  CHECK_THAT(mimic.out, Catch::Contains("nq = 5, nv = 5"));
  const std::string limits = test::sourcePath("tests/robots/limits_left_out.urdf");
  const test::CliRun warned = test::runCli("robot " + limits);
  REQUIRE(warned.exit_code == 0);
  CHECK_THAT(warned.err, Catch::StartsWith(limits + ":14:5: warning: joint 'wheel': <limit> has no 'lower' and no 'upper'"));
  const std::string gripper = test::sourcePath("tests/robots/ros_ws/src/gripper_pkg/urdf/gripper.urdf");
  const Run unresolved = runCli("robot " + gripper);
  CHECK_THAT(unresolved.out, Catch::Contains("mesh 'package://rmpkit_test_gripper/meshes/palm.stl' (unresolved, " +
                                             gripper + ":9:17; --package-path DIR names a folder of packages)"));
  const Run resolved = runCli("robot " + gripper + " --package-path " + test::sourcePath("tests/robots/ros_ws"));
  CHECK_THAT(resolved.out, Catch::Contains("mesh 'package://rmpkit_test_gripper/meshes/palm.stl' -> " +
                                           test::sourcePath("tests/robots/ros_ws/src/gripper_pkg/meshes/palm.stl")));
  const Run xacro = runCli("robot " + test::sourcePath("tests/robots/limits_left_out.urdf") + ".xacro");
  CHECK(xacro.exit_code == 2);
  CHECK_THAT(xacro.out, Catch::Contains("this is a xacro file (by its name)"));
}
