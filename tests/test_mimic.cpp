// URDF <mimic> joints: the configuration counts only independent joints, the limits of both joints hold, and the
// kinematics equal those of the same robot written by hand without the <mimic> elements (its joints independent,
// driven by the mimic relation: poses equal, J = J_free S and J̇q̇ = J̇_free q̇_free with q̇_free = S q̇).
// Finite differences of J and J̇q̇: tests/test_kinematics.cpp.
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

/// dq_free/dq: the free robot's coordinates from the mimic robot's (a mimic joint's row holds its multiplier).
Eigen::MatrixXd selection(const RobotModel& mimic, const RobotModel& free) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(free.nv(), mimic.nv());
  for (const auto& joint : mimic.joints()) {
    if (joint.nv == 0 && !joint.isMimic()) continue;
    const Joint& twin = free.joints()[free.jointIndex(joint.name)];
    S(twin.v_index, joint.v_index) = joint.rateScale();
  }
  return S;
}

/// The free robot's configuration for the mimic robot's q: every mimic joint at m q_master + offset.
Eigen::VectorXd freeConfiguration(const RobotModel& mimic, const RobotModel& free, const Eigen::VectorXd& q) {
  Eigen::VectorXd q_free(free.nq());
  for (const auto& joint : mimic.joints()) {
    if (joint.nq == 0 && !joint.isMimic()) continue;
    const double value = joint.isMimic() ? joint.mimic_multiplier * q[joint.q_index] + joint.mimic_offset : q[joint.q_index];
    q_free[free.joints()[free.jointIndex(joint.name)].q_index] = value;
  }
  return q_free;
}

}  // namespace

TEST_CASE("a mimic joint has no coordinate of its own and narrows its master's limits", "[robot][mimic]") {
  const RobotModel robot = RobotModel::fromUrdfFile(test::sourcePath("tests/robots/mimic_chain.urdf"));
  CHECK(robot.nq() == 2);
  CHECK(robot.nv() == 2);
  CHECK(robot.configurationNames() == std::vector<std::string>{"base_yaw", "shoulder"});
  const Joint& elbow = robot.joints()[robot.jointIndex("elbow")];
  const Joint& shoulder = robot.joints()[robot.jointIndex("shoulder")];
  REQUIRE(elbow.isMimic());
  CHECK(elbow.mimic_of == robot.jointIndex("shoulder"));
  CHECK(elbow.mimic_multiplier == -2.0);
  CHECK(elbow.mimic_offset == 0.1);
  CHECK(elbow.nq == 0);
  CHECK(elbow.q_index == shoulder.q_index);
  // elbow = −2 shoulder + 0.1 in [−2, 1.5] ⇔ shoulder in [−0.7, 1.05]; |elbow rate| <= 3 ⇔ |shoulder rate| <= 1.5.
  CHECK(shoulder.urdf_limits.lower == -1.5);
  CHECK(shoulder.urdf_limits.upper == 1.5);
  CHECK(shoulder.limits.lower == Approx(-0.7).margin(1e-15));
  CHECK(shoulder.limits.upper == Approx(1.05).margin(1e-15));
  CHECK(shoulder.limits.velocity == 1.5);
  // slide = 0.1 base_yaw + 0.02 in [0, 0.3] ⇔ base_yaw in [−0.2, 2.8], met by base_yaw's own [−2.5, 2.5] above.
  const Joint& base_yaw = robot.joints()[robot.jointIndex("base_yaw")];
  CHECK(base_yaw.limits.lower == Approx(-0.2).margin(1e-15));
  CHECK(base_yaw.limits.upper == 2.5);
  CHECK(base_yaw.limits.velocity == 2.0);  // 0.5 / 0.1 = 5 allows more than its own 2
  CHECK(robot.lowerLimits()[shoulder.v_index] == shoulder.limits.lower);
  CHECK(robot.upperLimits()[base_yaw.v_index] == 2.5);
}

TEST_CASE("mimic joints move as the same robot without <mimic> driven by the relation", "[kinematics][mimic]") {
  const RobotModel mimic = RobotModel::fromUrdfFile(test::sourcePath("tests/robots/mimic_chain.urdf"));
  const RobotModel free = RobotModel::fromUrdfFile(test::sourcePath("tests/robots/mimic_chain_free.urdf"));
  REQUIRE(free.nv() == 4);
  const Eigen::MatrixXd S = selection(mimic, free);
  std::mt19937 rng(25);
  Kinematics kin_mimic(mimic), kin_free(free);
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(mimic, rng), v = test::randomVelocity(mimic, rng, 1.5);
    const Eigen::VectorXd q_free = freeConfiguration(mimic, free, q), v_free = S * v;
    kin_mimic.update(q, v);
    kin_free.update(q_free, v_free);
    for (const auto& link : mimic.links()) {
      const int a = mimic.linkIndex(link.name), b = free.linkIndex(link.name);
      INFO("sample " << sample << ", link " << link.name);
      CHECK((kin_mimic.linkPose(a).t - kin_free.linkPose(b).t).norm() < 1e-14);
      CHECK((kin_mimic.linkPose(a).R - kin_free.linkPose(b).R).norm() < 1e-14);
      const Eigen::Vector3d offset(0.03, -0.02, 0.05);
      Eigen::MatrixXd J(6, mimic.nv()), J_free(6, free.nv());
      kin_mimic.frameJacobian(a, offset, J);
      kin_free.frameJacobian(b, offset, J_free);
      CHECK(test::relativelyClose(J, J_free * S, 1e-14));
      CHECK(test::relativelyClose(kin_mimic.frameJdotV(a, offset), kin_free.frameJdotV(b, offset), 1e-13));
    }
  }
}

TEST_CASE("the mimic gripper: five coordinates, the right finger follows the left inside both limits", "[robot][mimic]") {
  const auto robot = test::loadRobot("mimic_gripper/mimic_gripper.urdf");
  CHECK(robot->nq() == 5);
  const Joint& left = robot->joints()[robot->jointIndex("left_finger_joint")];
  CHECK(left.limits.lower == 0.0);
  CHECK(left.limits.upper == 0.035);
  // Opened by 0.03, the fingers' frames are 0.06 apart along the hand's y, symmetric about it.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
  q[left.q_index] = 0.03;
  Kinematics kinematics(*robot);
  kinematics.update(q, Eigen::VectorXd::Zero(5));
  const Eigen::Vector3d l = kinematics.linkPose(robot->linkIndex("left_finger")).t;
  const Eigen::Vector3d r = kinematics.linkPose(robot->linkIndex("right_finger")).t;
  CHECK((l - Eigen::Vector3d(0.61, 0.03, 0.3)).norm() < 1e-12);
  CHECK((r - Eigen::Vector3d(0.61, -0.03, 0.3)).norm() < 1e-12);
}

TEST_CASE("a mimic joint's problems are located", "[robot][mimic][errors]") {
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="k" type="continuous"><parent link="b"/><child link="c"/><mimic joint="jj"/></joint>
  <joint name="m" type="continuous"><parent link="c"/><child link="d"/><mimic joint="j" multiplier="0"/></joint>
  <joint name="n" type="continuous"><parent link="d"/><child link="e"/><mimic joint="m" offset="x"/></joint>
</robot>
)";
  try {
    RobotModel::fromUrdfString(xml, "mimic.urdf");
    FAIL("expected an error");
  } catch (const RobotModelError& error) {
    const std::string text = error.what();
    CHECK_THAT(text, Catch::Contains("mimic.urdf:5:72: error: joint 'k': <mimic joint=\"jj\">: there is no joint 'jj'\n"
                                     "  note: did you mean 'j'?"));
    CHECK_THAT(text, Catch::Contains("mimic.urdf:6:72: error: joint 'm': <mimic multiplier=\"0\">: expected a finite "
                                     "non-zero number (a joint that does not move is a fixed joint)"));
    CHECK_THAT(text, Catch::Contains("mimic.urdf:7:72: error: joint 'n': <mimic joint=\"m\">: 'm' is itself a mimic "
                                     "joint; expected a joint with its own coordinate (chains of mimic joints are not "
                                     "supported: let both follow the first)"));
    CHECK_THAT(text, Catch::Contains("mimic.urdf:7:72: error: joint 'n': <mimic offset=\"x\">: expected a finite number"));
  }
  const std::string disjoint = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
  <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="k" type="prismatic"><parent link="a"/><child link="c"/><limit lower="0.5" upper="0.6" effort="1" velocity="1"/>
    <mimic joint="j"/></joint>
</robot>)";
  REQUIRE_THROWS_WITH(RobotModel::fromUrdfString(disjoint, "apart.urdf"),
                      "apart.urdf: error: joint 'j' has no position that keeps mimic joint 'k' (q = 1 q_j + 0) inside "
                      "its limits [0.5, 0.6]; 'j' allows [0, 0.1]");
}

TEST_CASE("the joint policies refuse a mimic joint by name and say to name its master", "[mimic][errors]") {
  const auto robot = test::loadRobot("mimic_gripper/mimic_gripper.urdf");
  const auto root = test::robotRoot(*robot);
  const std::string prefix = "joint 'right_finger_joint' is a mimic joint of 'left_finger_joint' and has no coordinate "
                             "of its own; ";
  const std::pair<const char*, const char*> cases[] = {
      {"rmp/joint_limits", "its limits already narrow its master's, guard the master"},
      {"rmp/posture", "its position follows its master's, name the master"},
      {"rmp/velocity_limits", "its speed limit already narrows its master's, guard the master"},
  };
  for (const auto& [id, advice] : cases) {
    INFO(id);
    try {
      test::leafFromYaml(id, "{joints: [joint1, right_finger_joint]}", root, robot);
      FAIL("expected an error");
    } catch (const ParameterError& error) {
      CHECK(std::string(error.what()) == prefix + advice);
      CHECK(error.index() == 1);
    }
  }
}

TEST_CASE("rmp/joint_limits guards a continuous joint whose mimic joint gives it limits", "[mimic][joint_limits]") {
  const std::string urdf = R"(<robot name="wheel_and_pointer">
  <link name="base"/><link name="wheel"/><link name="pointer"/>
  <joint name="wheel_joint" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 0 1"/></joint>
  <joint name="pointer_joint" type="revolute"><parent link="wheel"/><child link="pointer"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="0.5" effort="1" velocity="1"/><mimic joint="wheel_joint" multiplier="0.5"/></joint>
</robot>)";
  const auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(urdf, "wheel.urdf"));
  const Joint& wheel = robot->joints()[robot->jointIndex("wheel_joint")];
  CHECK(wheel.limits.lower == -2.0);  // 0.5 q in [-1, 0.5]
  CHECK(wheel.limits.upper == 1.0);
  // Every guardable joint (the default) is the wheel alone: one rest value is expected, and given by name it loads.
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/joint_limits", "{rest: [0, 0]}", test::robotRoot(*robot), robot),
                      "got 2 values, expected 1 (one per guarded joint)");
  CHECK(test::leafFromYaml("rmp/joint_limits", "{joints: [wheel_joint]}", test::robotRoot(*robot), robot) != nullptr);
}
