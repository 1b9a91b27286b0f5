// map/collision on a robot from the ROS world: collision meshes named by package:// URLs (the test package
// tests/robots/ros_ws/src/gripper_pkg), found through robot.packages, and the error when they cannot be found.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;
using namespace rmpkit::collision::test_helpers;

namespace {

const char* kGripper = "tests/robots/ros_ws/src/gripper_pkg/urdf/gripper.urdf";

/// The gripper and a ball of radius 0.05 m at (0.2, 0, 0.1), through the real loader; packages_yaml: robot.packages.
Configuration gripperScene(const std::string& packages_yaml) {
  unsetenv("ROS_PACKAGE_PATH");
  unsetenv("AMENT_PREFIX_PATH");
  const std::string config = "robot:\n  urdf: " + test::sourcePath(kGripper) + "\n" + packages_yaml +
                             "world: {obstacles: [{name: ball, type: sphere, radius: 0.05, position: [0.2, 0, 0.1]}]}\n"
                             "tree: {d: {type: rmp/damping}}\nsimulation: {duration: 1}\n";
  LoadOptions options;
  options.registry = test::pluginRegistry();
  return loadConfigurationFromString(config, "gripper.yaml", test::sourcePath("tests/robots"), options);
}

}  // namespace

TEST_CASE("map/collision measures a robot's package:// STL meshes at their known distances, as meshes and as hulls",
          "[collision][packages]") {
  const Configuration scene = gripperScene("  packages: {rmpkit_test_gripper: ros_ws/src/gripper_pkg}\n");
  const auto robot = scene.robot;
  const bool hulls = GENERATE(false, true);
  INFO((hulls ? "meshes: hull" : "meshes: mesh"));
  const auto map = makeMap(robot, scene.world, std::string("{influence_radius: 1.0, self_collision: false, ") +
                                                   "max_active_pairs: 3, meshes: " + (hulls ? "hull}" : "mesh}"));
  REQUIRE(map->pairs().size() == 3);
  for (const auto& body : map->bodies()) CHECK((body.shape.hull != nullptr) == hulls);
  auto workspace = map->createWorkspace(test::robotRoot(*robot));
  Kinematics kinematics(*robot);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(robot->nq()), v = Eigen::VectorXd::Zero(robot->nv());
  kinematics.update(q, v);
  Eigen::VectorXd x(3), xd(3), jd(3);
  Eigen::MatrixXd J(3, robot->nv());
  TaskMapInput in{q, v, &kinematics, 0.0};
  TaskMapOutput out{x, xd, J, jd};
  REQUIRE(map->evaluate(in, out, workspace.get()));
  std::vector<double> distances(x.data(), x.data() + 3);
  std::sort(distances.begin(), distances.end());
  // The palm box (half sizes 0.05, 0.02, 0.02 at z = 0.1): 0.2 − 0.05 − 0.05. Each finger box's nearest point to
  // the ball's centre is (0.01, 0, 0.12): |(0.19, 0, −0.02)| − 0.05.
  const double finger = std::hypot(0.19, 0.02) - 0.05;
  CHECK(distances[0] == Approx(0.10).margin(1e-9));
  CHECK(distances[1] == Approx(finger).margin(1e-9));
  CHECK(distances[2] == Approx(finger).margin(1e-9));
}

TEST_CASE("a package:// mesh that cannot be found is an error with its URDF line and the places searched",
          "[collision][packages]") {
  const Configuration scene = gripperScene("");
  try {
    makeMap(scene.robot, scene.world, "{influence_radius: 1.0, self_collision: false}");
    FAIL("expected an error");
  } catch (const ParameterError& error) {
    CHECK(std::string(error.what()) ==
          "collision body 'palm/collision_0' of link 'palm': mesh 'package://rmpkit_test_gripper/meshes/palm.stl' (" +
              test::sourcePath(kGripper) + ":9:17) cannot be found: package 'rmpkit_test_gripper' was not found; "
              "robot.packages: none given; --package-path: none given; ROS_PACKAGE_PATH: not set; AMENT_PREFIX_PATH: "
              "not set; a package is a folder named 'rmpkit_test_gripper' or with <name>rmpkit_test_gripper</name> in "
              "its package.xml, the search folder itself or up to 3 levels below it; under an AMENT_PREFIX_PATH "
              "prefix, PREFIX/share/rmpkit_test_gripper or a folder of PREFIX/share with that package.xml");
    CHECK(error.note() == "give the package's folder with --package-path DIR or robot.packages, or replace the link's "
                          "bodies by primitives in robot.collision_bodies");
  }
}

TEST_CASE("robot.packages names an existing folder per package", "[collision][packages]") {
  try {
    gripperScene("  packages: {rmpkit_test_gripper: no/such/folder, other: [1]}\n");
    FAIL("expected an error");
  } catch (const ConfigError& error) {
    CHECK_THAT(error.what(), Catch::Contains("gripper.yaml:3:35: error: /robot: package 'rmpkit_test_gripper': folder '" +
                                             test::sourcePath("tests/robots/no/such/folder") + "' does not exist"));
    CHECK_THAT(error.what(), Catch::Contains("gripper.yaml:3:58: error: /robot: package 'other': expected the path of "
                                             "its folder; got a list"));
  }
}

TEST_CASE("a Collada mesh is read through assimp in metres and in its own axes", "[collision][collada]") {
  // box_cm.dae, written by hand: a 10 x 4 x 2 cm box, its node 10 cm along x, in centimetres, up_axis Z_UP.
  const std::string dae = test::sourcePath("tests/robots/ros_ws/src/gripper_pkg/meshes/box_cm.dae");
  const TriangleMesh mesh = loadMesh(dae);
  CHECK(mesh.vertices.size() == 8);
  CHECK(mesh.triangles.size() == 12);
  Eigen::Vector3d low = mesh.vertices[0], high = mesh.vertices[0];
  for (const auto& v : mesh.vertices) low = low.cwiseMin(v), high = high.cwiseMax(v);
  CHECK((low - Eigen::Vector3d(0.05, -0.02, -0.01)).norm() < 1e-7);
  CHECK((high - Eigen::Vector3d(0.15, 0.02, 0.01)).norm() < 1e-7);
  // Every vertex is a corner of that box, and the triangles are wound outwards: the signed volume is the box's.
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
  CHECK(volume == Approx(0.1 * 0.04 * 0.02).epsilon(1e-6));
  const TriangleMesh scaled = loadMesh(dae, Eigen::Vector3d(2, 1, 1));
  for (const auto& v : scaled.vertices) CHECK(v.x() >= 0.1 - 1e-7);
}

TEST_CASE("map/collision measures a Collada mesh body at the distance of the box it is", "[collision][collada]") {
  const Configuration scene = gripperScene("  packages: {rmpkit_test_gripper: ros_ws/src/gripper_pkg}\n");
  const auto robot = scene.robot;
  CollisionBody body;
  body.name = "dae_box";
  body.link = robot->linkIndex("palm");
  body.shape = CollisionBody::Shape::Mesh;
  body.mesh_filename = "package://rmpkit_test_gripper/meshes/box_cm.dae";
  body.mesh_path = test::sourcePath("tests/robots/ros_ws/src/gripper_pkg/meshes/box_cm.dae");
  body.origin.t = Eigen::Vector3d(-0.05, 0, 0);
  World world = scene.world;
  world.has_robot_bodies = true;
  world.robot_bodies = {body};
  const auto map = makeMap(robot, world, "{influence_radius: 1.0, self_collision: false, max_active_pairs: 1}");
  auto workspace = map->createWorkspace(test::robotRoot(*robot));
  Kinematics kinematics(*robot);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(robot->nq()), v = Eigen::VectorXd::Zero(robot->nv());
  kinematics.update(q, v);
  Eigen::VectorXd x(1), xd(1), jd(1);
  Eigen::MatrixXd J(1, robot->nv());
  TaskMapInput in{q, v, &kinematics, 0.0};
  TaskMapOutput out{x, xd, J, jd};
  REQUIRE(map->evaluate(in, out, workspace.get()));
  // The box, shifted by −0.05 on the palm (z = 0.1), reaches x = 0.10; the ball (radius 0.05) is centred at
  // x = 0.2, z = 0.1.
  CHECK(x[0] == Approx(0.2 - 0.10 - 0.05).margin(1e-7));
}
