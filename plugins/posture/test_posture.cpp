// rmp/posture: the c-space target per joint, its default goal, messages, and that it leaves the floating base alone.
#include <random>

#include <catch2/catch.hpp>

#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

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
