// URDF parsing: the model's layout, collision bodies, and every error message by its text.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <fcntl.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "rmpkit/robot_model.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

/// Runs f while stderr goes to a temporary file; returns what was written to stderr.
template <typename F>
std::string captureStderr(F&& f) {
  std::fflush(stderr);
  char path[] = "/tmp/rmpkit_stderr_XXXXXX";
  const int file = mkstemp(path);
  const int saved = dup(2);
  dup2(file, 2);
  try {
    f();
  } catch (...) {
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    close(file);
    unlink(path);
    throw;
  }
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::string text;
  char buffer[4096];
  lseek(file, 0, SEEK_SET);
  ssize_t n;
  while ((n = read(file, buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(n));
  close(file);
  unlink(path);
  return text;
}

std::string robotWith(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n";
}

const char* kTwoLinks = "  <link name=\"base\"/>\n  <link name=\"arm\"/>\n";

}  // namespace

TEST_CASE("the Panda model has the published layout and limits", "[robot]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  CHECK(robot->name() == "panda");
  CHECK(robot->nq() == 7);
  CHECK(robot->nv() == 7);
  CHECK_FALSE(robot->hasFloatingJoint());
  const Joint& j4 = robot->joints()[robot->jointIndex("panda_joint4")];
  CHECK(j4.type == JointType::Revolute);
  CHECK(j4.limits.lower == -3.0718);
  CHECK(j4.limits.upper == -0.0698);
  CHECK(j4.limits.velocity == 2.175);
  CHECK(robot->velocityLimits()[6] == 2.61);
  CHECK(robot->configurationNames().front() == "panda_joint1");
  // Collision bodies are primitives only, every link of the arm has some.
  for (const auto& body : robot->collisionBodies()) CHECK(body.shape != CollisionBody::Shape::Mesh);
  for (int k = 1; k <= 7; ++k) {
    const int link = robot->linkIndex("panda_link" + std::to_string(k));
    int count = 0;
    for (const auto& body : robot->collisionBodies()) count += body.link == link;
    CHECK(count > 0);
  }
}

TEST_CASE("the free-flying robot has a floating base and a tool tip", "[robot][floating]") {
  const auto robot = test::loadRobot("free_flyer/inspection_drone.urdf");
  CHECK(robot->hasFloatingJoint());
  CHECK(robot->nq() == 7);
  CHECK(robot->nv() == 6);
  CHECK(robot->velocityNames() == std::vector<std::string>{"base_free/vx", "base_free/vy", "base_free/vz",
                                                           "base_free/wx", "base_free/wy", "base_free/wz"});
  CHECK(robot->findLink("tool_tip").has_value());
}

TEST_CASE("collision elements of every shape are parsed with their sizes and origins", "[robot]") {
  const std::string xml = robotWith(R"(  <link name="base">
    <collision name="ball"><origin xyz="0 0 0.1"/><geometry><sphere radius="0.2"/></geometry></collision>
    <collision><origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
    <collision><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/part.stl" scale="2 2 2"/></geometry></collision>
  </link>
)");
  const RobotModel model = RobotModel::fromUrdfString(xml, "/data/robots/r.urdf");
  const auto& bodies = model.collisionBodies();
  REQUIRE(bodies.size() == 4);
  CHECK(bodies[0].name == "ball");
  CHECK(bodies[0].shape == CollisionBody::Shape::Sphere);
  CHECK(bodies[0].radius == 0.2);
  CHECK(bodies[0].origin.t.z() == 0.1);
  CHECK(bodies[1].name == "base/collision_1");
  CHECK(bodies[1].box_size == Eigen::Vector3d(0.1, 0.2, 0.3));
  CHECK((bodies[1].origin.R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK(bodies[2].shape == CollisionBody::Shape::Cylinder);
  CHECK(bodies[2].length == 0.4);
  CHECK(bodies[3].mesh_filename == "meshes/part.stl");
  CHECK(bodies[3].mesh_path.empty());  // resolved against the URDF's folder, where no such file is
  CHECK(bodies[3].mesh_searched == std::vector<std::string>{"no file /data/robots/meshes/part.stl"});
  CHECK(bodies[3].mesh_scale == Eigen::Vector3d(2, 2, 2));
}

TEST_CASE("a missing URDF file is named", "[robot][errors]") {
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfFile("/nonexistent/robot.urdf"),
                      "/nonexistent/robot.urdf: error: cannot read URDF: the file does not exist");
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfFile(test::sourcePath("robots")),
                      Catch::EndsWith("robots: error: cannot read URDF: this is a directory, expected a .urdf file"));
}

TEST_CASE("malformed XML gives its line and column", "[robot][errors]") {
  const std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\">\n</robot>\n";
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfString(xml, "bad.urdf"),
                      "bad.urdf:4:1: error: malformed XML: Error reading end tag.");
}

TEST_CASE("a root element other than <robot> is refused", "[robot][errors]") {
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfString("<world name=\"w\"/>", "w.urdf"),
                      "w.urdf:1:1: error: the root element is <world>, expected <robot>");
}

TEST_CASE("a joint naming a missing link is located, with the nearest names", "[robot][errors]") {
  const std::string xml = robotWith(std::string(kTwoLinks) + R"(  <joint name="j" type="fixed">
    <parent link="base"/>
    <child link="armm"/>
  </joint>
)");
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfString(xml, "robot.urdf"),
                      "robot.urdf:7:5: error: joint 'j' names child link 'armm', which does not exist\n"
                      "  note: did you mean 'arm'?");
}

TEST_CASE("every problem of a URDF is reported at once", "[robot][errors]") {
  const std::string xml = robotWith(std::string(kTwoLinks) + R"(  <joint name="spin" type="revolute">
    <parent link="base"/><child link="arm"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="tip"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/>
  </joint>
  <joint name="flat" type="planar">
    <parent link="bse"/><child link="arm"/>
  </joint>
  <link name="arm"/>
)");
  try {
    RobotModel::fromUrdfString(xml, "many.urdf");
    FAIL("expected an error");
  } catch (const RobotModelError& error) {
    const std::string text = error.what();
    CHECK_THAT(text, Catch::Contains("many.urdf:5:3: error: joint 'spin' is revolute but has no <limit>; expected "
                                     "<limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>"));
    CHECK_THAT(text, Catch::Contains("many.urdf:9:26: error: joint 'slide' names child link 'tip', which does not exist"));
    CHECK_THAT(text, Catch::Contains("many.urdf:10:5: error: joint 'slide': limit lower 1 is not below upper -1"));
    CHECK_THAT(text, Catch::Contains("many.urdf:12:3: error: joint 'flat': type 'planar' is not supported"));
    CHECK_THAT(text, Catch::Contains("many.urdf:13:5: error: joint 'flat' names parent link 'bse'"));
    CHECK_THAT(text, Catch::Contains("many.urdf:13:25: error: link 'arm' is the child of both joint 'spin' and joint 'flat'"));
    CHECK_THAT(text, Catch::Contains("many.urdf:15:3: error: link 'arm' is defined twice"));
  }
}

TEST_CASE("a zero joint axis is refused", "[robot][errors]") {
  const std::string xml = robotWith(std::string(kTwoLinks) + R"(  <link name="c"/>
  <joint name="j" type="continuous">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 0"/>
  </joint>
  <joint name="m" type="continuous">
    <parent link="base"/><child link="c"/><mimic joint="j"/>
  </joint>
)");
  try {
    RobotModel::fromUrdfString(xml, "axis.urdf");
    FAIL("expected an error");
  } catch (const RobotModelError& error) {
    CHECK_THAT(error.what(), Catch::Contains("axis.urdf:7:45: error: joint 'j': axis '0 0 0' is not a non-zero vector of 3 numbers"));
    CHECK_THAT(error.what(), !Catch::Contains("joint 'm'"));  // a continuous joint following another one is fine
  }
}

TEST_CASE("urdfdom's own complaint is captured into the message, not printed", "[robot][errors]") {
  // Passes our checks but not urdfdom's: a joint's damping that is no number.
  const std::string xml = robotWith(std::string(kTwoLinks) + R"(  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><dynamics damping="lots"/>
  </joint>
)");
  std::string message;
  const std::string printed = captureStderr([&] {
    try {
      RobotModel::fromUrdfString(xml, "origin.urdf");
    } catch (const RobotModelError& error) {
      message = error.what();
    }
  });
  CHECK(printed.empty());
  CHECK_THAT(message, Catch::StartsWith("origin.urdf: error: urdfdom rejected the URDF\n  note: urdfdom says: "));
  CHECK_THAT(message, Catch::Contains("j"));
}

TEST_CASE("asking for an unknown frame names the file and the nearest frames", "[robot][errors]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  REQUIRE_THROWS_WITH(robot->linkIndex("panda_hand"),
                      Catch::EndsWith("/robots/panda/panda.urdf: error: robot 'panda' has no frame 'panda_hand'\n"
                                      "  note: did you mean 'panda_hand_tcp'?"));
  REQUIRE_THROWS_WITH(robot->linkIndex("gripper"),
                      Catch::EndsWith("panda.urdf: error: robot 'panda' has no frame 'gripper'\n"
                                      "  note: its frames are: panda_link0, panda_link1, panda_link2, panda_link3, "
                                      "panda_link4, panda_link5, panda_link6, panda_link7, panda_link8, panda_hand_tcp"));
}

TEST_CASE("integrate and checkState", "[robot]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), out(7);
  robot->integrate(q, Eigen::VectorXd::Ones(7), 0.5, out);
  CHECK(out == Eigen::VectorXd::Constant(7, 0.5));
  REQUIRE_THROWS_WITH(robot->checkState(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(7)),
                      Catch::StartsWith("configuration has 6 values, expected nq = 7 for robot 'panda' ("));
  Eigen::VectorXd nan_v = Eigen::VectorXd::Zero(7);
  nan_v[2] = std::nan("");
  REQUIRE_THROWS_WITH(robot->checkState(q, nan_v), Catch::StartsWith("velocity is not finite for robot 'panda'"));
}

TEST_CASE("a xacro file is refused with the command that expands it", "[robot][errors][xacro]") {
  const std::string named = test::scratchPath("rmpkit_arm.urdf.xacro");
  {
    std::ofstream file(named);
    file << robotWith(kTwoLinks);
  }
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfFile(named),
                      named + ": error: this is a xacro file (by its name); rmpkit reads URDF, not xacro macros; expand "
                      "it first: xacro " + named + " > model.urdf (xacro comes with ROS, e.g. ros-humble-xacro; Debian "
                      "has no package of it), then load model.urdf");
  const std::string declared = "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n"
                               "  <link name=\"base\"/>\n</robot>\n";
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfString(declared, "arm.urdf"),
                      Catch::StartsWith("arm.urdf:2:1: error: this is a xacro file (<robot xmlns:xacro=...>); rmpkit "
                                        "reads URDF, not xacro macros; expand it first: xacro arm.urdf > model.urdf"));
  const std::string used = robotWith("  <link name=\"base\"/>\n  <xacro:include filename=\"arm.xacro\"/>\n");
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfString(used, "arm.urdf"),
                      Catch::StartsWith("arm.urdf:4:3: error: this is a xacro file (<xacro:include>); rmpkit reads URDF"));
}

TEST_CASE("limits without bounds read as urdfdom, MoveIt and Pinocchio read them, with a located warning",
          "[robot][limits]") {
  const auto path = test::sourcePath("tests/robots/limits_left_out.urdf");
  const RobotModel robot = RobotModel::fromUrdfFile(path);
  const Joint& wheel = robot.joints()[robot.jointIndex("wheel")];
  CHECK(wheel.type == JointType::Revolute);
  CHECK(wheel.limits.lower == 0.0);
  CHECK(wheel.limits.upper == 0.0);
  CHECK(wheel.limits.velocity == 2.0);
  const Joint& lift = robot.joints()[robot.jointIndex("lift")];
  CHECK(lift.limits.lower == 0.0);
  CHECK(lift.limits.upper == 0.4);
  const Joint& turret = robot.joints()[robot.jointIndex("turret")];
  CHECK(turret.limits.lower == -std::numeric_limits<double>::infinity());
  CHECK(turret.limits.upper == std::numeric_limits<double>::infinity());
  const auto& warnings = robot.warnings();
  REQUIRE(warnings.size() == 4);
  CHECK(warnings[0] == path + ":14:5: warning: joint 'wheel': <limit> has no 'lower' and no 'upper'; read as 0, as "
                              "urdfdom reads it for MoveIt and Pinocchio: the range is [0, 0], so the joint cannot move "
                              "(MoveIt holds it there; rmp/joint_limits leaves it out); give 'lower' and 'upper', or "
                              "type=\"continuous\" for a joint that turns freely");
  CHECK(warnings[1] == path + ":19:5: warning: joint 'lift': <limit> has no 'lower'; read as 0, as urdfdom reads it "
                              "for MoveIt and Pinocchio: the range is [0, 0.4]");
  CHECK(warnings[2] == path + ":24:5: warning: joint 'turret': lower -inf: no bound on that side (ROS 1's urdfdom "
                              "reads it so for MoveIt and Pinocchio; Debian's urdfdom refuses it, so rmpkit reads it "
                              "itself); rmp/joint_limits leaves the joint out");
  CHECK_THAT(warnings[3], Catch::StartsWith(path + ":24:5: warning: joint 'turret': upper inf: no bound on that side"));
  // The unbounded joint still moves its child: a quarter turn takes the tip from +x to +y.
  Kinematics kinematics(robot);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq());
  q[turret.q_index] = M_PI / 2;
  q[lift.q_index] = 0.25;
  kinematics.update(q, Eigen::VectorXd::Zero(robot.nv()));
  CHECK((kinematics.linkPose(robot.linkIndex("tip")).t - Eigen::Vector3d(0.0, 0.3, 0.35)).norm() < 1e-12);
}

TEST_CASE("a limit bound that is not a number, or NaN, is refused at its line", "[robot][limits][errors]") {
  const std::string xml = robotWith(std::string(kTwoLinks) + R"(  <link name="c"/>
  <joint name="a" type="revolute">
    <parent link="base"/><child link="arm"/><limit lower="nan" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="b" type="prismatic">
    <parent link="base"/><child link="c"/><limit lower="-1" upper="1e400" effort="1" velocity="1"/>
  </joint>
)");
  try {
    RobotModel::fromUrdfString(xml, "nan.urdf");
    FAIL("expected an error");
  } catch (const RobotModelError& error) {
    CHECK_THAT(error.what(), Catch::Contains("nan.urdf:7:45: error: joint 'a': <limit lower=\"nan\"> is not a number; "
                                             "expected a finite number, or -inf / inf for no bound on that side"));
    CHECK_THAT(error.what(), Catch::Contains("nan.urdf:10:43: error: joint 'b': <limit upper=\"1e400\"> is not a number"));
  }
}

namespace {

const std::string kGripper = "tests/robots/ros_ws/src/gripper_pkg/urdf/gripper.urdf";

/// The gripper with ROS_PACKAGE_PATH and AMENT_PREFIX_PATH as given (unset when empty), restored afterwards.
RobotModel gripperWith(const RobotLoadOptions& options, const std::string& ros_package_path = "",
                       const std::string& ament_prefix_path = "") {
  auto set = [](const char* name, const std::string& value) {
    if (value.empty()) unsetenv(name);
    else setenv(name, value.c_str(), 1);
  };
  set("ROS_PACKAGE_PATH", ros_package_path);
  set("AMENT_PREFIX_PATH", ament_prefix_path);
  RobotModel robot = RobotModel::fromUrdfFile(test::sourcePath(kGripper), options);
  unsetenv("ROS_PACKAGE_PATH");
  unsetenv("AMENT_PREFIX_PATH");
  return robot;
}

}  // namespace

TEST_CASE("<visual> meshes resolve as collision meshes do, for the viewer, and one not found stays empty",
          "[robot][packages]") {
  const std::string package = test::sourcePath("tests/robots/ros_ws/src/gripper_pkg");
  const std::string urdf = R"(<robot name="visuals"><link name="base">
    <visual><geometry><mesh filename="package://rmpkit_test_gripper/meshes/palm.stl"/></geometry></visual>
    <visual><geometry><mesh filename="../meshes/finger.stl"/></geometry></visual>
    <visual><geometry><mesh filename="package://rmpkit_test_gripper/meshes/finger.stl"/></geometry></visual>
    <visual><geometry><mesh filename="package://not_a_package/meshes/x.stl"/></geometry></visual>
    <visual><geometry><box size="1 1 1"/></geometry></visual></link></robot>)";
  RobotLoadOptions options;
  options.packages = {{"rmpkit_test_gripper", package}};
  const RobotModel robot = RobotModel::fromUrdfString(urdf, package + "/urdf/visuals.urdf", options);
  const std::map<std::string, std::string> expected = {
      {"package://rmpkit_test_gripper/meshes/palm.stl", package + "/meshes/palm.stl"},
      {"../meshes/finger.stl", package + "/meshes/finger.stl"},
      {"package://rmpkit_test_gripper/meshes/finger.stl", package + "/meshes/finger.stl"},
      {"package://not_a_package/meshes/x.stl", ""}};
  CHECK(robot.visualMeshFiles().size() == expected.size());
  for (const auto& [name, path] : expected) {
    INFO(name);
    REQUIRE(robot.visualMeshFiles().count(name) == 1);
    CHECK(std::filesystem::path(robot.visualMeshFiles().at(name)).lexically_normal() ==
          std::filesystem::path(path).lexically_normal());
  }
}

TEST_CASE("package:// meshes resolve from --package-path, ROS_PACKAGE_PATH, AMENT_PREFIX_PATH and robot.packages",
          "[robot][packages]") {
  const std::string package = test::sourcePath("tests/robots/ros_ws/src/gripper_pkg");
  const std::string palm = package + "/meshes/palm.stl", finger = package + "/meshes/finger.stl";
  auto meshes = [](const RobotModel& robot) {
    std::vector<std::string> paths;
    for (const auto& body : robot.collisionBodies()) paths.push_back(body.mesh_path);
    return paths;
  };
  const std::vector<std::string> expected = {palm, finger, finger};
  RobotLoadOptions search;  // the workspace: the package is two levels down, found by its package.xml's <name>
  search.package_paths = {test::sourcePath("tests/robots/ros_ws")};
  CHECK(meshes(gripperWith(search)) == expected);
  CHECK(meshes(gripperWith({}, "/nonexistent:" + test::sourcePath("tests/robots/ros_ws/src"))) == expected);
  RobotLoadOptions named;
  named.packages = {{"rmpkit_test_gripper", package}};
  CHECK(meshes(gripperWith(named)) == expected);
  // An ament install prefix: PREFIX/share/NAME.
  const std::filesystem::path prefix = test::scratchPath("rmpkit_ament_prefix");
  std::filesystem::remove_all(prefix);
  std::filesystem::create_directories(prefix / "share" / "rmpkit_test_gripper" / "meshes");
  for (const char* mesh : {"palm.stl", "finger.stl"})
    std::filesystem::copy_file(package + "/meshes/" + mesh, prefix / "share" / "rmpkit_test_gripper" / "meshes" / mesh);
  const std::string installed = (prefix / "share" / "rmpkit_test_gripper" / "meshes").string();
  CHECK(meshes(gripperWith({}, "", "/nonexistent:" + prefix.string())) ==
        std::vector<std::string>{installed + "/palm.stl", installed + "/finger.stl", installed + "/finger.stl"});
  // The explicit folder comes first, then --package-path, then the environment.
  CHECK(meshes(gripperWith(named, "", prefix.string())) == expected);
}

TEST_CASE("an unresolved package:// mesh keeps its URDF location and every place searched", "[robot][packages]") {
  const RobotModel robot = gripperWith({});
  const CollisionBody& palm = robot.collisionBodies()[0];
  CHECK(palm.mesh_path.empty());
  CHECK(palm.mesh_location == test::sourcePath(kGripper) + ":9:17");
  CHECK(palm.mesh_searched == std::vector<std::string>{
            "package 'rmpkit_test_gripper' was not found", "robot.packages: none given", "--package-path: none given",
            "ROS_PACKAGE_PATH: not set", "AMENT_PREFIX_PATH: not set",
            "a package is a folder named 'rmpkit_test_gripper' or with <name>rmpkit_test_gripper</name> in its "
            "package.xml, the search folder itself or up to 3 levels below it; under an AMENT_PREFIX_PATH prefix, "
            "PREFIX/share/rmpkit_test_gripper or a folder of PREFIX/share with that package.xml"});
  RobotLoadOptions named;
  named.packages = {{"rmpkit_test_gripper", "/tmp/elsewhere"}};
  const std::string xml = robotWith("  <link name=\"base\">\n    <collision><geometry>"
                                    "<mesh filename=\"package://rmpkit_test_gripper/meshes/none.stl\"/></geometry>"
                                    "</collision>\n  </link>\n  <link name=\"b\"><collision><geometry>"
                                    "<mesh filename=\"missing.stl\"/></geometry></collision></link>\n"
                                    "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/><child link=\"b\"/></joint>\n");
  const RobotModel inline_robot = RobotModel::fromUrdfString(xml, "/data/robot.urdf", named);
  CHECK(inline_robot.collisionBodies()[0].mesh_location == "/data/robot.urdf:4:26");
  CHECK(inline_robot.collisionBodies()[0].mesh_searched ==
        std::vector<std::string>{"package 'rmpkit_test_gripper' is /tmp/elsewhere, which has no file 'meshes/none.stl'"});
  CHECK(inline_robot.collisionBodies()[1].mesh_searched == std::vector<std::string>{"no file /data/missing.stl"});
}
