// rmp/posture: the c-space target per joint, its default goal, messages, and that it leaves the floating base alone;
// with ik_link, q₀ from inverse kinematics of a pose goal, re-solved on a worker thread, and its messages.
#include <optional>
#include <random>
#include <sstream>

#include <catch2/catch.hpp>
#include <Eigen/Geometry>

#include "rmpkit/async_ik.hpp"
#include "rmpkit/kinematics.hpp"
#include "rmpkit/lie.hpp"
#include "support/allocation_counter.hpp"
#include "support/plugin_test.hpp"
#include "support/random_state.hpp"
#include "support/test_support.hpp"
#include "support/yaml_text.hpp"

using namespace rmpkit;

TEST_CASE("rmp/posture pulls each joint to its goal, by default the middle of its range", "[posture]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  const auto leaf = test::leafFromYaml("rmp/posture", "{k_p: 4, k_d: 2, metric: 0.5}", test::robotRoot(*panda), panda);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3), v = Eigen::VectorXd::Constant(7, -0.1);
  const auto rmp = test::evaluateLeaf(*leaf, q, v);
  CHECK(rmp.M == 0.5 * Eigen::MatrixXd::Identity(7, 7));
  for (const auto& joint : panda->joints()) {
    if (joint.nv != 1) continue;
    const double middle = 0.5 * (joint.limits.lower + joint.limits.upper);
    CHECK(rmp.f[joint.v_index] == Approx(0.5 * (4 * (middle - 0.3) + 2 * 0.1)));
  }
}

TEST_CASE("rmp/posture on a robot with a floating joint acts on the joints only", "[posture]") {
  const auto robot = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfString(test::allJointTypesUrdf(), "all.urdf"));
  const auto leaf = test::leafFromYaml("rmp/posture", "{}", test::robotRoot(*robot), robot);
  std::mt19937 rng(111);
  const auto rmp = test::evaluateLeaf(*leaf, test::randomConfiguration(*robot, rng), test::randomVelocity(*robot, rng));
  const Joint& floating = robot->joints()[robot->jointIndex("j_floating")];
  CHECK(rmp.M.block(floating.v_index, floating.v_index, 6, 6).isZero(0.0));
  CHECK(rmp.f.segment(floating.v_index, 6).isZero(0.0));
  CHECK(test::isSymmetricPsd(rmp.M));
}

TEST_CASE("rmp/posture rejects bad parameters by message", "[posture]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{goal: [0, 0]}", test::robotRoot(*panda), panda),
                      "got 2 values, expected 7 (one per joint)");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{joints: [panda_joint8]}", test::robotRoot(*panda), panda),
                      "joint 'panda_joint8' is fixed; expected revolute, continuous or prismatic joints");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{k_d: -1}", test::robotRoot(*panda), panda),
                      "params.yaml:1:7: error: /tree/test (rmp/posture): parameter 'k_d' must be >= 0; got -1, "
                      "expected a number >= 0");
}

namespace {

/// The hand's pose at q as ik_ parameters: "ik_position: [...], ik_orientation_quaternion: [w, x, y, z]".
std::string ikGoalYaml(const RobotModel& robot, const Eigen::VectorXd& q, Pose& pose) {
  Kinematics kinematics(robot);
  kinematics.update(q, Eigen::VectorXd::Zero(robot.nv()));
  pose = kinematics.linkPose(robot.linkIndex("panda_hand_tcp"));
  const Eigen::Quaterniond rotation(pose.R);
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "ik_link: panda_hand_tcp, ik_position: [" << pose.t.x() << ", " << pose.t.y() << ", " << pose.t.z()
       << "], ik_orientation_quaternion: [" << rotation.w() << ", " << rotation.x() << ", " << rotation.y() << ", "
       << rotation.z() << "]";
  return yaml.str();
}

/// The goal q₀ the leaf pulls to, read back from its force at rest: q₀ = q + f / (m k_p) with m k_p = 1 here.
Eigen::VectorXd pulledTo(const LeafPolicy& leaf, const Eigen::VectorXd& q) {
  const auto rmp = test::evaluateLeaf(leaf, q, Eigen::VectorXd::Zero(q.size()));
  REQUIRE(rmp.ok);
  return q + rmp.f;
}

double poseError(const RobotModel& robot, const Eigen::VectorXd& q, const Pose& goal) {
  Kinematics kinematics(robot);
  kinematics.update(q, Eigen::VectorXd::Zero(robot.nv()));
  const Pose& pose = kinematics.linkPose(robot.linkIndex("panda_hand_tcp"));
  return (pose.t - goal.t).norm() + so3Log(goal.R.transpose() * pose.R).norm();
}

}  // namespace

TEST_CASE("rmp/posture with ik_link pulls to an IK solution of the pose goal, the one nearest its goal",
          "[posture][ik]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  std::mt19937 rng(5);
  const Eigen::VectorXd target = test::randomConfiguration(*panda, rng);
  Pose goal;
  const std::string ik = ikGoalYaml(*panda, target, goal);
  // With `goal` at the target itself, the nearest solution is the target: the redundancy resolved by the reference.
  const auto at_target = test::leafFromYaml("rmp/posture", "{k_p: 1, metric: 1, " + ik + ", goal: " +
                                                               test::yamlList(target) + "}", test::robotRoot(*panda), panda);
  const Eigen::VectorXd q = test::randomConfiguration(*panda, rng);
  CHECK((pulledTo(*at_target, q) - target).norm() < 1e-9);
  // From the middle of the ranges: some solution, reached to 1e-9 inside the limits, nearer the middle than target.
  const auto from_middle = test::leafFromYaml("rmp/posture", "{k_p: 1, metric: 1, " + ik + "}", test::robotRoot(*panda),
                                              panda);
  const Eigen::VectorXd solved = pulledTo(*from_middle, q);
  CHECK(poseError(*panda, solved, goal) < 2e-9);
  const Eigen::VectorXd middle = 0.5 * (panda->lowerLimits() + panda->upperLimits());
  CHECK((solved - middle).norm() <= (target - middle).norm() + 1e-9);
  CHECK(((solved - panda->lowerLimits()).minCoeff() >= 0 && (panda->upperLimits() - solved).minCoeff() >= 0));
}

TEST_CASE("rmp/posture re-solves a new pose goal off the control thread and takes it up without allocating",
          "[posture][ik]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  std::mt19937 rng(6);
  Pose first, second;
  const std::string ik = ikGoalYaml(*panda, test::randomConfiguration(*panda, rng), first);
  ikGoalYaml(*panda, test::randomConfiguration(*panda, rng), second);
  const auto leaf = test::leafFromYaml("rmp/posture", "{k_p: 1, metric: 1, " + ik + "}", test::robotRoot(*panda), panda);
  const auto* guided = dynamic_cast<const IkGuided*>(leaf.get());
  REQUIRE(guided != nullptr);
  const Eigen::VectorXd q = test::randomConfiguration(*panda, rng);
  CHECK(poseError(*panda, pulledTo(*leaf, q), first) < 2e-9);
  const std::uint64_t generation = guided->retarget(second.t, second.R, q);
  guided->waitForGoal(generation);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(7);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(7, 7);
  LeafOutput out{f, M};
  const Eigen::VectorXd at_rest = Eigen::VectorXd::Zero(7);
  const LeafInput in{q, at_rest, 0.0, nullptr};
  test::startCountingAllocations();  // the worker waits for the next request: only evaluate() runs
  const bool ok = leaf->evaluate(in, out, nullptr);
  CHECK(test::stopCountingAllocations() == 0);
  REQUIRE(ok);
  CHECK(poseError(*panda, q + f, second) < 2e-9);
  // Position only: the orientation left free.
  guided->waitForGoal(guided->retarget(first.t, std::nullopt, q));
  Kinematics kinematics(*panda);
  kinematics.update(pulledTo(*leaf, q), Eigen::VectorXd::Zero(7));
  CHECK((kinematics.linkPose(panda->linkIndex("panda_hand_tcp")).t - first.t).norm() < 1e-9);
}

TEST_CASE("rmp/posture refuses bad IK goals by message", "[posture][ik]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  const auto root = test::robotRoot(*panda);
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{ik_position: [0.4, 0, 0.4]}", root, panda),
                      "is empty, but ik_position or ik_orientation_* is given: name the link whose pose goal "
                      "that is");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{ik_link: panda_hand_tcp}", root, panda),
                      Catch::StartsWith("has no pose goal: give ik_position, ik_orientation_rpy or "
                                        "ik_orientation_quaternion"));
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{ik_link: panda_hand_tcp, ik_position: [1, 2]}", root, panda),
                      "got 2 values, expected 3 (x, y, z in m)");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{ik_link: panda_hnad, ik_position: [0.4, 0, 0.4]}", root, panda),
                      "robot 'panda' has no frame 'panda_hnad'");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{ik_link: panda_hand_tcp, ik_position: [2, 0, 0.4]}", root,
                                         panda),
                      Catch::StartsWith("'panda_hand_tcp' cannot reach its pose goal inside the joint limits: the "
                                        "closest configuration found is ") &&
                          Catch::EndsWith(" m and 0 rad from it"));  // the orientation is free
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/posture", "{ik_link: panda_hand_tcp, ik_position: [0.4, 0, 0.4], "
                                                        "ik_unreachable: nearest}", root, panda),
                      Catch::Contains("parameter 'ik_unreachable'") && Catch::Contains("nearest"));
  CHECK_NOTHROW(test::leafFromYaml(
      "rmp/posture", "{ik_link: panda_hand_tcp, ik_position: [2, 0, 0.4], ik_unreachable: closest}", root, panda));
  const auto plain = test::leafFromYaml("rmp/posture", "{}", root, panda);
  const auto* guided = dynamic_cast<const IkGuided*>(plain.get());
  REQUIRE(guided != nullptr);
  REQUIRE_THROWS_WITH(guided->retarget(Eigen::Vector3d(0.4, 0, 0.4), std::nullopt, panda->neutralConfiguration()),
                      "/tree/test (rmp/posture): has no ik_link, so there is no pose goal to change");
}
