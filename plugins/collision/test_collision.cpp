// map/collision: distances against FCL and against closed forms, J and J̇ẏ against finite differences for every kind
// of shape pair, penetration, degenerate meshes, allocation (rmp/collision_avoidance below it, loaded by id).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/task_map_check.hpp"
#include "support_distance.hpp"
#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;

namespace {

using namespace rmpkit::collision::test_helpers;

struct Built {
  std::shared_ptr<const CollisionMap> map;
};

Built buildMap(const std::shared_ptr<const RobotModel>& robot, const World& world, const std::string& params_yaml) {
  return Built{makeMap(robot, world, params_yaml)};
}

/// World pose of a body's shape frame at q.
Pose bodyPose(const RobotModel& robot, const CollisionBody& b, const Eigen::VectorXd& q) {
  Kinematics kin(robot);
  kin.update(q, Eigen::VectorXd::Zero(robot.nv()));
  return kin.linkPose(b.link) * b.origin;
}

const std::vector<CollisionBody::Shape> kBodyShapes = {CollisionBody::Shape::Sphere, CollisionBody::Shape::Capsule,
                                                       CollisionBody::Shape::Box, CollisionBody::Shape::Cylinder,
                                                       CollisionBody::Shape::Mesh};
const std::vector<std::string> kObstacleTypes = {"sphere", "capsule", "box", "cylinder", "plane", "mesh"};

}  // namespace

TEST_CASE("map/collision is registered with defaults that pass", "[collision]") {
  const RegisteredPlugin* plugin = test::pluginRegistry()->find("map/collision");
  REQUIRE(plugin != nullptr);
  CHECK(plugin->schema.checkDefaults().empty());
}

TEST_CASE("map/collision J and J̇ẏ against finite differences for every kind of shape pair", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  const std::string mesh_file = cubeObj(0.05, false);
  std::mt19937 rng(7);
  for (auto shape : kBodyShapes) {
    for (const auto& type : kObstacleTypes) {
      const CollisionBody b = body(shape, "panda_link7", *robot,
                                   Pose{Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                                        Eigen::Vector3d(0.01, 0.02, 0.05)});
      const Pose at = bodyPose(*robot, b, readyPose());
      const Eigen::Vector3d direction = Eigen::Vector3d(0.3, 0.5, -0.8).normalized();
      World world;
      world.has_robot_bodies = true;
      world.robot_bodies = {b};
      const Eigen::Vector3d rpy(0.4, 0.3, 0.2);
      if (type == "plane") {
        // The plane's normal (frame z) faces the body; the body sits 0.2 m above it.
        const Eigen::Vector3d n = -direction;
        const double roll = std::atan2(-n.y(), n.z()), pitch = std::asin(n.x());
        world.obstacles = {obstacle(type, at.t + 0.2 * direction, Eigen::Vector3d(roll, pitch, 0))};
      } else if (type == "mesh") {
        world.obstacles = {obstacle(type, at.t + 0.2 * direction, rpy, ", file: " + mesh_file)};
      } else {
        world.obstacles = {obstacle(type, at.t + 0.2 * direction, rpy)};
      }
      const Built built = buildMap(robot, world, "{influence_radius: 1.0, self_collision: false, cylinders: cylinder}");
      REQUIRE(built.map->pairs().size() == 1);
      const Shape& body_shape = built.map->bodies()[0].shape;
      const Shape& obstacle_shape = built.map->obstacles()[0].shape;
      const bool by_support = !built.map->pairs()[0].analytic && bySupport(body_shape, obstacle_shape);
      const bool exact = (built.map->pairs()[0].analytic && shape != CollisionBody::Shape::Cylinder) || by_support;
      const double step = built.map->pairs()[0].analytic || by_support ? 1e-6 : 1e-4;
      for (int trial = 0; trial < 5; ++trial) {
        Eigen::VectorXd q = readyPose();
        for (int i = 0; i < 7; ++i) q[i] += std::uniform_real_distribution<double>(-0.03, 0.03)(rng);
        const Eigen::VectorXd v = test::randomVelocity(*robot, rng, 0.5);
        const auto result = test::checkMapOnRobot(*built.map, *robot, q, v, step);
        INFO(collisionShapeName(shape) << " vs " << type
                                       << (built.map->pairs()[0].analytic ? " (exact)" : by_support ? " (support)" : " (FCL)")
                                       << ": " << result.describe());
        CHECK(result.evaluated);
        CHECK(result.velocity_error < 1e-12);
        CHECK(result.jacobian_error < (built.map->pairs()[0].analytic || by_support ? 1e-6 : 2e-3));
        if (exact) CHECK(result.curvature_error < 1e-5);
      }
    }
  }
}

TEST_CASE("map/collision self-collision pairs of the Panda against finite differences", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  const Built built = buildMap(robot, World{}, "{influence_radius: 0.5}");
  // Every planned pair has its row by default (no cap of 32 nearest: issue #21's campaign).
  CHECK(built.map->dim() == static_cast<int>(built.map->pairs().size()));
  CHECK(built.map->pairs().size() > 32);
  std::mt19937 rng(11);
  int trials = 0;
  while (trials < 20) {
    const Eigen::VectorXd q = test::randomConfiguration(*robot, rng);
    const Eigen::VectorXd v = test::randomVelocity(*robot, rng, 1.0);
    const auto result = test::checkMapOnRobot(*built.map, *robot, q, v);
    INFO(result.describe());
    CHECK(result.jacobian_error < 1e-6);
    CHECK(result.curvature_error < 1e-5);
    ++trials;
  }
  // URDF cylinders kept as cylinders: their self pairs go through FCL.
  const Built fcl_built = buildMap(robot, World{}, "{influence_radius: 0.5, cylinders: cylinder}");
  int fcl_pairs = 0;
  for (const auto& pair : fcl_built.map->pairs()) fcl_pairs += pair.analytic ? 0 : 1;
  CHECK(fcl_pairs > 20);
  // Their J against finite differences is covered pair by pair above (body kinds against obstacle kinds); here,
  // that the always-overlapping sampling also runs through FCL.
  bool fcl_skipped = false;
  for (const auto& line : fcl_built.map->describe()) fcl_skipped = fcl_skipped || line.find("always overlapping") != std::string::npos;
  CHECK(fcl_skipped);
  // Some self pairs overlap whatever the joints do (the upper arm and the elbow housing): not checked.
  bool skipped = false;
  for (const auto& line : built.map->describe()) skipped = skipped || line.find("always overlapping") != std::string::npos;
  CHECK(skipped);
}

TEST_CASE("map/collision with URDF cylinders kept: J and J̇ẏ of the Panda's self pairs against finite differences", "[collision]") {
  // The conformance battery's states (seed 82, velocities up to 1.5): with FCL's GJK and EPA the J error was up
  // to 1 (EPA's depth of overlapping cylinders jumps between neighbouring configurations; GJK's witnesses of
  // cylinders apart are 1e-5 off) and J̇ẏ the fixed-witness value (error up to 3). Their pairs now go by the
  // support functions, exact apart and overlapping, with their second-order terms.
  const auto robot = test::loadRobot("panda/panda.urdf");
  const Built built = buildMap(robot, World{}, "{influence_radius: 0.4, cylinders: cylinder}");
  int support_pairs = 0;
  for (const auto& pair : built.map->pairs()) support_pairs += pair.analytic ? 0 : 1;
  CHECK(support_pairs > 20);
  std::mt19937 rng(82);
  int overlapping_rows = 0;
  const int trials = test::sampleCount(30, 10);
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*robot, rng);
    const Eigen::VectorXd v = test::randomVelocity(*robot, rng, 1.5);
    const auto result = test::checkMapOnRobot(*built.map, *robot, q, v);
    INFO("trial " << trial << ": " << result.describe());
    CHECK(result.jacobian_error < 1e-6);
    CHECK(result.curvature_error < 1e-6);
    CHECK(result.velocity_error < 1e-12);
    const auto rows = test::evaluateMapOnRobot(*built.map, *robot, q, v);
    for (Eigen::Index k = 0; k < rows.x.size(); ++k) overlapping_rows += rows.x[k] < 0.0 ? 1 : 0;
  }
  CHECK(overlapping_rows > trials);  // overlapping cylinder pairs are among the rows checked
}

TEST_CASE("map/collision on a moving obstacle: ẋ and J̇ẏ include the obstacle's own motion", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  World world;
  world.has_robot_bodies = true;
  world.robot_bodies = {body(CollisionBody::Shape::Sphere, "panda_link7", *robot)};
  const Pose at = bodyPose(*robot, world.robot_bodies[0], readyPose());
  ObstacleConfig o = obstacle("sphere", at.t + Eigen::Vector3d(0.2, 0.0, 0.0), Eigen::Vector3d::Zero());
  o.motion.type = ObstacleMotion::Type::Linear;
  o.motion.amplitude = Eigen::Vector3d(0.05, 0.02, 0.0);
  o.motion.period = 2.0;
  world.obstacles = {o};
  const Built built = buildMap(robot, world, "{self_collision: false, influence_radius: 1.0}");
  auto ws = built.map->createWorkspace(test::robotRoot(*robot));
  Kinematics kin(*robot);
  const Eigen::VectorXd q = readyPose(), v = Eigen::VectorXd::Zero(7);
  kin.update(q, v);
  auto xAt = [&](double t) {
    Eigen::VectorXd x(1), xd(1), jd(1);
    Eigen::MatrixXd J(1, 7);
    TaskMapInput in{q, v, &kin, t};
    TaskMapOutput out{x, xd, J, jd};
    REQUIRE(built.map->evaluate(in, out, ws.get()));
    return std::array<double, 3>{x[0], xd[0], jd[0]};
  };
  for (double t : {0.1, 0.7, 1.3}) {
    const double h = 1e-5;
    const auto now = xAt(t), plus = xAt(t + h), minus = xAt(t - h);
    CHECK(now[1] == Approx((plus[0] - minus[0]) / (2 * h)).margin(1e-7));
    CHECK(now[2] == Approx((plus[1] - minus[1]) / (2 * h)).margin(1e-5));
  }
}

TEST_CASE("a mesh with degenerate triangles gives the distances of the clean mesh and of the box", "[collision]") {
  const std::string clean = cubeObj(0.05, false), dirty = cubeObj(0.05, true);
  const TriangleMesh mesh = loadMesh(dirty);
  CHECK(mesh.dropped_degenerate == 3);
  const auto robot = test::loadRobot("panda/panda.urdf");
  const CollisionBody probe = body(CollisionBody::Shape::Sphere, "panda_link7", *robot);
  const Pose at = bodyPose(*robot, probe, readyPose());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d offset = Eigen::Vector3d::Random().normalized() * (0.15 + 0.05 * trial / 10.0);
    double d[3];
    int k = 0;
    for (const std::string& extra : {", file: " + clean, ", file: " + dirty, std::string()}) {
      World world;
      world.has_robot_bodies = true;
      world.robot_bodies = {probe};
      world.obstacles = {obstacle(extra.empty() ? "box" : "mesh", at.t + offset, Eigen::Vector3d(0.1, 0.2, 0.3),
                                  extra.empty() ? ", size: [0.1, 0.1, 0.1]" : extra)};
      const Built built = buildMap(robot, world, "{self_collision: false, influence_radius: 1.0}");
      auto ws = built.map->createWorkspace(test::robotRoot(*robot));
      Kinematics kin(*robot);
      const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
      kin.update(readyPose(), v);
      Eigen::VectorXd x(1), xd(1), jd(1);
      Eigen::MatrixXd J(1, 7);
      TaskMapInput in{readyPose(), v, &kin, 0.0};
      TaskMapOutput out{x, xd, J, jd};
      REQUIRE(built.map->evaluate(in, out, ws.get()));
      d[k++] = x[0];
    }
    INFO("offset " << offset.transpose());
    CHECK(d[0] > 0.0);
    CHECK(d[1] == Approx(d[0]).margin(1e-6));
    CHECK(d[2] == Approx(d[0]).margin(1e-5));
  }
}

TEST_CASE("map/collision in an overlap: finite rows whose pullback pushes the bodies apart", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  for (const std::string type : {"sphere", "box", "capsule", "cylinder"}) {
    World world;
    world.has_robot_bodies = true;
    world.robot_bodies = {body(CollisionBody::Shape::Sphere, "panda_link7", *robot)};
    const Pose at = bodyPose(*robot, world.robot_bodies[0], readyPose());
    world.obstacles = {obstacle(type, at.t + Eigen::Vector3d(0.03, 0.01, 0.0), Eigen::Vector3d::Zero())};
    const Built built = buildMap(robot, world, "{self_collision: false}");
    RmpTree tree(robot);
    const NodeId node = tree.addTaskMap(tree.root(), "collision", built.map);
    tree.addLeaf(node, "avoid", test::leafFromYaml("rmp/collision_avoidance", "{}", test::vectorSpace(1)));
    TreeData data = tree.createData();
    Eigen::VectorXd q = readyPose(), v = Eigen::VectorXd::Zero(7);
    tree.step(data, q, v, 0.0);
    INFO(type);
    CHECK(data.x(node)[0] < 0.0);
    CHECK(data.acceleration().allFinite());
    // The resolved acceleration increases the distance: J q̈ > 0.
    CHECK((data.J(node) * data.acceleration())[0] > 0.0);
  }
}

TEST_CASE("map/collision evaluates without allocating, exact pairs and FCL pairs (URDF cylinders as cylinders)", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  World world;
  for (int k = 0; k < 6; ++k)
    world.obstacles.push_back(obstacle(k % 2 ? "box" : "sphere", Eigen::Vector3d(0.3 + 0.1 * k, -0.3 + 0.1 * k, 0.4),
                                       Eigen::Vector3d(0.1 * k, 0, 0)));
  world.obstacles.push_back(obstacle("plane", Eigen::Vector3d(0, 0, 0.0), Eigen::Vector3d::Zero()));
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) world.obstacles[k].name += std::to_string(k);
  for (const char* cylinders : {"capsule", "cylinder"}) {
    const Built built = buildMap(robot, world, std::string("{cylinders: ") + cylinders + "}");
    auto ws = built.map->createWorkspace(test::robotRoot(*robot));
    Kinematics kin(*robot);
    const int m = built.map->dim();
    Eigen::VectorXd x(m), xd(m), jd(m);
    Eigen::MatrixXd J(m, 7);
    std::mt19937 rng(2);
    std::size_t allocations = 0;
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(*robot, rng), v = test::randomVelocity(*robot, rng);
      kin.update(q, v);
      TaskMapInput in{q, v, &kin, 0.01 * trial};
      TaskMapOutput out{x, xd, J, jd};
      test::startCountingAllocations();
      built.map->evaluate(in, out, ws.get());
      allocations += test::stopCountingAllocations();
    }
    // As cylinders, the self pairs and the pairs with the boxes go to FCL, some of them overlapping (before
    // fcl_distance.cpp avoided FCL's allocations: 381 in these 50 evaluations).
    INFO("cylinders as " << cylinders << ": " << allocations << " allocations in 50 evaluations");
    CHECK(allocations == 0);
  }
}

TEST_CASE("map/collision with culling off gives the same rows and checks every pair", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  World world;
  // Near the arm and 3 m away (culled), of every primitive kind, and a floor.
  for (int k = 0; k < 8; ++k) {
    const char* type = k % 4 == 0 ? "sphere" : k % 4 == 1 ? "box" : k % 4 == 2 ? "capsule" : "cylinder";
    const double far = k < 4 ? 0.0 : 3.0;
    world.obstacles.push_back(obstacle(type, Eigen::Vector3d(0.35 + far + 0.1 * k, -0.3 + 0.15 * k, 0.3 + 0.05 * k),
                                       Eigen::Vector3d(0.2 * k, 0.1, 0)));
    world.obstacles.back().name += std::to_string(k);
  }
  world.obstacles.push_back(obstacle("plane", Eigen::Vector3d(0, 0, -0.02), Eigen::Vector3d::Zero()));
  const auto culled = makeMap(robot, world, "{}");
  const auto every = makeMap(robot, world, "{culling: false}");
  REQUIRE(every->pairs().size() == culled->pairs().size());
  auto culled_ws = culled->createWorkspace(test::robotRoot(*robot));
  auto every_ws = every->createWorkspace(test::robotRoot(*robot));
  Kinematics kin(*robot);
  const int m = culled->dim();
  Eigen::VectorXd x(m), xd(m), jd(m), x2(m), xd2(m), jd2(m);
  Eigen::MatrixXd J(m, 7), J2(m, 7);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*robot, rng), v = test::randomVelocity(*robot, rng);
    kin.update(q, v);
    TaskMapInput in{q, v, &kin, 0.0};
    TaskMapOutput out{x, xd, J, jd}, out2{x2, xd2, J2, jd2};
    REQUIRE(culled->evaluate(in, out, culled_ws.get()));
    REQUIRE(every->evaluate(in, out2, every_ws.get()));
    CHECK((x2 == x && xd2 == xd && J2 == J && jd2 == jd));  // bit for bit: the same pairs make the rows
    StepMetric culled_metrics[2], every_metrics[2];
    REQUIRE(culled->stepMetrics(culled_ws.get(), culled_metrics, 2) >= 1);
    REQUIRE(every->stepMetrics(every_ws.get(), every_metrics, 2) == 2);
    CHECK(every_metrics[0].value == static_cast<double>(every->pairs().size()));  // pairs_checked_per_step
    CHECK(culled_metrics[0].value < every_metrics[0].value);
  }
  // A wall panel 0.78 m behind the arm whose bounding sphere (radius 0.85 m) reaches the base: culled by the box.
  World walled = world;
  walled.obstacles.push_back(obstacle("box", Eigen::Vector3d(-0.8, 0, 0.6), Eigen::Vector3d::Zero(), ", size: [0.05, 1.2, 1.2]"));
  walled.obstacles.back().name = "panel";
  const auto with_panel = makeMap(robot, walled, "{}");
  auto panel_ws = with_panel->createWorkspace(test::robotRoot(*robot));
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  kin.update(readyPose(), v);
  TaskMapInput in{readyPose(), v, &kin, 0.0};
  TaskMapOutput out{x, xd, J, jd}, out2{x2, xd2, J2, jd2};
  REQUIRE(culled->evaluate(in, out, culled_ws.get()));
  REQUIRE(with_panel->evaluate(in, out2, panel_ws.get()));
  StepMetric without_metrics[2], with_metrics[2];
  REQUIRE(culled->stepMetrics(culled_ws.get(), without_metrics, 2) >= 1);
  REQUIRE(with_panel->stepMetrics(panel_ws.get(), with_metrics, 2) >= 1);
  CHECK(with_metrics[0].value == without_metrics[0].value);  // none of the panel's pairs reached the narrow phase
  CHECK((x2 == x && J2 == J));
}

TEST_CASE("map/collision told that J̇ẏ is not read gives the same x, xd and J and leaves J̇ẏ alone", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  World world;  // self pairs (the default) and obstacles of every primitive kind near the arm, moving
  for (int k = 0; k < 4; ++k) {
    const char* type = k == 0 ? "sphere" : k == 1 ? "box" : k == 2 ? "capsule" : "cylinder";
    world.obstacles.push_back(obstacle(type, Eigen::Vector3d(0.35 + 0.1 * k, -0.3 + 0.15 * k, 0.3 + 0.05 * k),
                                       Eigen::Vector3d(0.2 * k, 0.1, 0)));
    world.obstacles.back().name += std::to_string(k);
    world.obstacles.back().motion.type = ObstacleMotion::Type::Linear;
    world.obstacles.back().motion.amplitude = Eigen::Vector3d(0.05, 0.02, 0.0);
    world.obstacles.back().motion.period = 2.0;
  }
  const auto map = makeMap(robot, world, "{influence_radius: 0.3}");
  auto with_ws = map->createWorkspace(test::robotRoot(*robot));
  auto without_ws = map->createWorkspace(test::robotRoot(*robot));
  Kinematics kin(*robot);
  const int m = map->dim();
  Eigen::VectorXd x(m), xd(m), jd(m), x2(m), xd2(m), jd2(m);
  Eigen::MatrixXd J(m, 7), J2(m, 7);
  std::mt19937 rng(5);
  int rows_seen = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*robot, rng), v = test::randomVelocity(*robot, rng);
    kin.update(q, v);
    const TaskMapInput with{q, v, &kin, 0.1 * trial, true}, without{q, v, &kin, 0.1 * trial, false};
    TaskMapOutput out{x, xd, J, jd}, out2{x2, xd2, J2, jd2};
    jd2.setConstant(7.0);
    REQUIRE(map->evaluate(with, out, with_ws.get()));
    REQUIRE(map->evaluate(without, out2, without_ws.get()));
    CHECK((x2 == x && xd2 == xd && J2 == J));  // bit for bit
    CHECK((jd2.array() == 7.0).all());
    for (int r = 0; r < m; ++r) rows_seen += J.row(r).squaredNorm() > 0.0 && jd[r] != 0.0 ? 1 : 0;
  }
  CHECK(rows_seen > 30);  // rows with a curvature term were there to skip
}

TEST_CASE("mesh files: malformed ones are reported by line", "[collision]") {
  const std::string dir = tempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  auto message = [](const std::string& path) {
    try {
      loadMesh(path);
    } catch (const MeshError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  CHECK(message(write("a.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n")) ==
        "line 3: face refers to vertex 3, but 2 vertices are defined before it");
  CHECK(message(write("b.obj", "v 0 0 x\n")) == "line 1: expected a finite number; got 'x'");
  CHECK(message(write("c.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n")) ==
        "line 6: a facet has 2 vertices; expected 3");
  CHECK(message(write("d.stl", "garbage")) ==
        "neither ASCII STL (starts with 'solid') nor binary STL (84 + 50 n bytes for n facets; the file has 7 bytes)");
  CHECK(message(write("e.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")) ==
        "the mesh has no triangle of non-zero area (all 1 are degenerate)");
  CHECK(message(write("f.wrl", "#VRML V2.0 utf8\n")) ==
        "unsupported mesh format '.wrl'; expected .stl or .obj, or a format assimp reads (.dae, .ply, .3ds, .fbx, ...)");
  CHECK(message(write("f.ply", "ply\n")) == "assimp cannot read it: Invalid .ply file: Missing format specification");
  // A binary STL of one triangle and the same as ASCII give the same mesh.
  std::string binary(84 + 50, '\0');
  const std::uint32_t one = 1;
  std::memcpy(&binary[80], &one, 4);
  const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(&binary[84 + 12], tri, sizeof(tri));
  const TriangleMesh b = loadMesh(write("g.stl", binary));
  const TriangleMesh a = loadMesh(write("h.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                                 "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n"));
  REQUIRE(a.triangles.size() == 1);
  REQUIRE(b.triangles.size() == 1);
  for (int k = 0; k < 3; ++k) CHECK(a.vertices[k] == b.vertices[k]);
}

TEST_CASE("configuration: obstacle motions and per-link body overrides are read", "[collision]") {
  const std::string config = "robot:\n  urdf: " + test::sourcePath("robots/panda/panda.urdf") +
                             "\n  collision_bodies:\n    panda_link7: [{type: capsule, radius: 0.05, length: 0.1, position: [0, 0, 0.05]}]\n"
                             "    panda_link6: []\n"
                             "world:\n  obstacles:\n"
                             "    - {name: a, type: sphere, radius: 0.1, position: [1, 0, 0], motion: {type: linear, amplitude: [0, 0.5, 0], period: 2}}\n"
                             "    - {name: b, type: box, size: [1, 1, 1], motion: {type: circular, radius: 0.2, period: 4, axis: [0, 0, 2], phase: 1}}\n"
                             "tree: {d: {type: rmp/damping}}\nsimulation: {duration: 1}\n";
  LoadOptions options;
  options.registry = test::pluginRegistry();
  const Configuration e = loadConfigurationFromString(config, "c.yaml", "", options);
  REQUIRE(e.world.obstacles.size() == 2);
  const ObstacleConfig& a = e.world.obstacles[0];
  CHECK(a.motion.type == ObstacleMotion::Type::Linear);
  const ObstacleState at = obstacleStateAt(a, 0.5);  // a quarter period: at the amplitude, at rest
  CHECK((at.pose.t - Eigen::Vector3d(1, 0.5, 0)).norm() < 1e-12);
  CHECK(at.velocity.norm() < 1e-12);
  CHECK((at.acceleration - Eigen::Vector3d(0, -0.5 * std::pow(M_PI, 2), 0)).norm() < 1e-9);
  const ObstacleConfig& b = e.world.obstacles[1];
  CHECK(b.motion.axis == Eigen::Vector3d::UnitZ());
  for (double t : {0.0, 0.3, 2.9}) {
    const ObstacleState s = obstacleStateAt(b, t);
    CHECK(s.pose.t.norm() == Approx(0.2));
    CHECK(s.velocity.norm() == Approx(2 * M_PI * 0.2 / 4));
    CHECK(s.pose.t.dot(s.velocity) == Approx(0.0).margin(1e-12));
  }
  REQUIRE(e.world.has_robot_bodies);
  const int link6 = e.robot->linkIndex("panda_link6"), link7 = e.robot->linkIndex("panda_link7");
  int on6 = 0, on7 = 0;
  for (const auto& body : e.world.robot_bodies) {
    on6 += body.link == link6;
    if (body.link == link7) {
      ++on7;
      CHECK(body.shape == CollisionBody::Shape::Capsule);
      CHECK(body.name == "panda_link7/override_0");
    }
  }
  CHECK(on6 == 0);
  CHECK(on7 == 1);
  CHECK(e.world.robot_bodies.size() == e.robot->collisionBodies().size() - 3 - 2 + 1);
}

TEST_CASE("rmpkit describe lists the collision pairs that are checked", "[collision]") {
  const auto run = test::runCli("describe " + test::sourcePath("configs/examples/panda_obstacles.yaml"));
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("pairs checked ("));
  CHECK_THAT(run.out, Catch::Contains("self pair: panda_link1/link1_column ~ panda_link7/override_0"));
  CHECK_THAT(run.out, Catch::Contains("always overlapping, not checked: panda_link2/link2_upper_arm ~ panda_link4/link4_elbow"));
  CHECK_THAT(run.out, Catch::Contains("world: 5 obstacles"));
}

TEST_CASE("1000 control steps of a Panda tree with collision avoidance in a moving world allocate nothing", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  World world;
  world.obstacles = loadObstacles({"{name: floor, type: plane, position: [0, 0, -0.02]}",
                                   "{name: ball, type: sphere, radius: 0.06, position: [0.4, 0, 0.5], "
                                   "motion: {type: circular, radius: 0.2, period: 1}}",
                                   "{name: crate, type: box, size: [0.2, 0.2, 0.2], position: [0.5, 0.3, 0.2], "
                                   "motion: {type: linear, amplitude: [0, 0.2, 0], period: 2}}",
                                   "{name: bar, type: capsule, radius: 0.03, length: 0.4, position: [0.3, -0.3, 0.4]}"});
  const auto map = makeMap(robot, world, "{}");
  RmpTree tree(robot);
  const NodeId node = tree.addTaskMap(tree.root(), "collision", map);
  tree.addLeaf(node, "avoid", test::leafFromYaml("rmp/collision_avoidance", "{}", test::vectorSpace(map->dim())));
  tree.addLeaf(tree.root(), "posture", test::leafFromYaml("rmp/posture", "{}", test::robotRoot(*robot), robot));
  TreeData data = tree.createData();
  Eigen::VectorXd q = readyPose(), v = Eigen::VectorXd::Zero(7);
  tree.step(data, q, v, 0.0);
  const double dt = 0.002;
  test::startCountingAllocations();
  for (int k = 1; k <= 1000; ++k) {
    tree.step(data, q, v, k * dt);
    v += dt * data.acceleration();
    robot->integrate(q, v, dt, q);
  }
  CHECK(test::stopCountingAllocations() == 0);
  CHECK(data.acceleration().allFinite());
}
