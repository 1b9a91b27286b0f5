// The framework's task maps against finite differences, and their parent checks by message.
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/task_maps.hpp"
#include "rmpkit/tree.hpp"
#include "support/task_map_check.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {
constexpr double kTolerance = 1e-6;

Eigen::VectorXd randomVector(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> unit(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = unit(rng);
  return v;
}

void requireClose(const test::MapCheckResult& result) {
  INFO(result.describe());
  REQUIRE(result.evaluated);
  CHECK(result.jacobian_error < kTolerance);
  CHECK(result.curvature_error < kTolerance);
  CHECK(result.velocity_error < 1e-12);
}
}  // namespace

TEST_CASE("identity, linear and distance maps against finite differences", "[task_map]") {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd y = randomVector(4, rng, 2.0), yd = randomVector(4, rng, 3.0);
    requireClose(test::checkMapOnVectorSpace(IdentityMap(4), y, yd));
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(3, 4);
    requireClose(test::checkMapOnVectorSpace(LinearMap(A, Eigen::VectorXd::Random(3)), y, yd));
    requireClose(test::checkMapOnVectorSpace(DistanceToPointMap(randomVector(4, rng)), y, yd));
  }
}

TEST_CASE("distance map fails cleanly at its centre", "[task_map]") {
  const Eigen::VectorXd centre = Eigen::Vector3d(1, 2, 3);
  const auto result = test::checkMapOnVectorSpace(DistanceToPointMap(centre), centre, Eigen::Vector3d(1, 0, 0));
  CHECK_FALSE(result.evaluated);
}

TEST_CASE("link point and joint subset maps on every robot against finite differences", "[task_map]") {
  std::mt19937 rng(32);
  for (const char* file : {"planar_3link/planar_3link.urdf", "panda/panda.urdf", "free_flyer/inspection_drone.urdf"}) {
    const auto robot = test::loadRobot(file);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(*robot, rng);
      const Eigen::VectorXd v = test::randomVelocity(*robot, rng, 1.5);
      for (const auto& link : robot->links()) {
        INFO(file << " link " << link.name);
        requireClose(test::checkMapOnRobot(LinkPointMap(*robot, link.name, randomVector(3, rng, 0.2)), *robot, q, v));
      }
      const auto joints = JointSubsetMap::allSingleDofJoints(*robot);
      if (!joints.empty()) requireClose(test::checkMapOnRobot(JointSubsetMap(*robot, joints), *robot, q, v));
    }
  }
}

TEST_CASE("robot maps refuse to hang anywhere but the root, with a message", "[task_map]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  RmpTree tree(robot);
  const NodeId point = tree.addTaskMap(tree.root(), "hand", std::make_shared<LinkPointMap>(*robot, "panda_link8",
                                                                                          Eigen::Vector3d::Zero()));
  REQUIRE_THROWS_WITH(tree.addTaskMap(point, "joints", std::make_shared<JointSubsetMap>(
                                                           *robot, std::vector<std::string>{"panda_joint1"}),
                                      NodeOptions{1.0, true, "rmp/joints"}),
                      "/tree/hand/joints (rmp/joints): error: reads the robot's kinematics, so it must hang directly "
                      "below the root of a tree with a robot");
}

TEST_CASE("joint subset names unknown joints with the nearest ones", "[task_map]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  REQUIRE_THROWS_WITH(JointSubsetMap(*robot, {"panda_joint9"}),
                      Catch::Contains("has no joint 'panda_joint9'") &&
                          Catch::Contains("did you mean 'panda_joint1', 'panda_joint2' or 'panda_joint3'?"));
  REQUIRE_THROWS_WITH(JointSubsetMap(*robot, {"panda_joint8"}),
                      Catch::Contains("joint 'panda_joint8' is fixed; a joint subset takes revolute, continuous "
                                      "or prismatic joints"));
}

TEST_CASE("identity map below a floating root is refused with the sizes", "[task_map][floating]") {
  const auto robot = test::loadRobot("free_flyer/inspection_drone.urdf");
  RmpTree tree(robot);
  REQUIRE_THROWS_WITH(tree.addTaskMap(tree.root(), "all", std::make_shared<IdentityMap>(6)),
                      "/tree/all: error: needs a vector-space parent, but the parent's coordinates (7) and velocity (6) "
                      "differ in size (a floating base); hang it below a joint-subset or frame map instead");
}
