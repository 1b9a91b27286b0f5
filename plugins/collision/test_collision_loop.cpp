// Closed loops of map/collision and rmp/collision_avoidance on the Panda: random cluttered worlds, a target
// that folds the arm into itself, and an obstacle that moves into the arm.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "random_world.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;

namespace {

using namespace rmpkit::collision::test_helpers;

struct LoopResult {
  double min_clearance = std::numeric_limits<double>::infinity();
  std::string closest;
  double final_error = 0.0;  // m, hand to goal
  Eigen::VectorXd q, v;
};

/// The reaching tree: hand target, collision avoidance (optional), joint limits, damping and posture.
LoopResult runLoop(const std::shared_ptr<const RobotModel>& robot, const std::shared_ptr<const CollisionMap>& map,
                   const std::optional<Eigen::Vector3d>& goal, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                   double duration, double dt, bool avoid, const std::string& avoid_params = "{}") {
  RmpTree tree(robot);
  const ParentSpace root = test::robotRoot(*robot);
  const NodeId hand = tree.addTaskMap(tree.root(), "hand", test::mapFromYaml("map/link_point", "{link: panda_hand_tcp}", root, robot));
  if (goal)
    tree.addLeaf(hand, "reach", test::leafFromYaml("rmp/position_target",
                                                   "{goal: " + vec(*goal) + ", k_p: 20, k_d: 12, c: 0.05, m: 1}",
                                                   test::vectorSpace(3)));
  const NodeId collision = tree.addTaskMap(tree.root(), "collision", map, NodeOptions(avoid ? 1.0 : 0.0));
  tree.addLeaf(collision, "avoid", test::leafFromYaml("rmp/collision_avoidance", avoid_params, test::vectorSpace(map->dim())));
  tree.addLeaf(tree.root(), "limits", test::leafFromYaml("rmp/joint_limits", "{}", root, robot));
  tree.addLeaf(tree.root(), "posture", test::leafFromYaml("rmp/posture", "{goal: [0, -0.785, 0, -2.356, 0, 1.571, 0.785], metric: 0.02}", root, robot));
  const NodeId joints = tree.addTaskMap(tree.root(), "joints", test::mapFromYaml("map/joint_subset", "{}", root, robot));
  tree.addLeaf(joints, "damping", test::leafFromYaml("rmp/damping", "{eta: 1.0, metric: 0.02}", test::vectorSpace(7)));
  TreeData data = tree.createData();
  LoopResult result;
  Eigen::VectorXd q = q0, v = v0;
  const long steps = std::lround(duration / dt);
  StepMetric metrics[4];
  // With avoidance off, the clearance still comes from the same map: evaluate it alone for the measurement.
  auto measure = map->createWorkspace(root);
  const int m = map->dim();
  Eigen::VectorXd mx(m), mxd(m), mjd(m);
  Eigen::MatrixXd mJ(m, 7);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    tree.step(data, q, v, t);
    TaskMapInput in{q, v, data.kinematics(), t};
    TaskMapOutput out{mx, mxd, mJ, mjd};
    map->evaluate(in, out, measure.get());
    const int n = map->stepMetrics(measure.get(), metrics, 4);
    for (int j = 0; j < n; ++j)
      if (std::string(metrics[j].key) == "min_clearance_m" && metrics[j].value < result.min_clearance) {
        result.min_clearance = metrics[j].value;
        result.closest = *metrics[j].label[0] + " ~ " + *metrics[j].label[1];
      }
    v += dt * data.acceleration();
    robot->integrate(q, v, dt, q);
  }
  if (goal) result.final_error = (data.x(hand) - *goal).norm();
  result.q = q;
  result.v = v;
  return result;
}

}  // namespace

TEST_CASE("closed loop: 50 random worlds of 5 to 20 obstacles, random targets, no penetration", "[collision][loop]") {
  const int worlds = test::sampleCount(50, 8);
  const auto robot = test::loadRobot("panda/panda.urdf");
  std::mt19937 rng(2024);
  int targets = 0, reached = 0;
  double worst_clearance = std::numeric_limits<double>::infinity();
  for (int world_index = 0; world_index < worlds; ++world_index) {
    // Obstacles around the arm, none within 0.08 m of it in the ready pose; a floor below everything.
    RandomWorldSpec spec;
    spec.count = 5 + static_cast<int>(unitDraw(rng) * 16);
    spec.centre = aroundThePanda;
    spec.keep_clear = {readyPose()};
    spec.margin = 0.08;
    const World world = randomWorld(rng, robot, spec).world;
    const auto map = makeMap(robot, world, "{}");
    const auto world_only = makeMap(robot, world, "{self_collision: false}");
    // Targets: the hand position of a random configuration that is clear of the world by 0.05 m and of itself,
    // so that each target can be reached without collision.
    Eigen::VectorXd q = readyPose(), v = Eigen::VectorXd::Zero(7);
    for (int target = 0; target < 2; ++target) {
      const std::optional<Eigen::VectorXd> qg = randomClearConfiguration(rng, *robot, *world_only, *map);
      if (!qg) continue;
      const std::optional<Eigen::Vector3d> goal = handPosition(*robot, *qg);
      const LoopResult run = runLoop(robot, map, goal, q, v, 3.0, 0.01, true);
      INFO("world " << world_index << " (" << world.obstacles.size() << " obstacles), target " << target << ": clearance "
                    << run.min_clearance << " m at " << run.closest << ", final error " << run.final_error << " m");
      CHECK(run.min_clearance > 0.0);
      worst_clearance = std::min(worst_clearance, run.min_clearance);
      ++targets;
      if (run.final_error < 0.02) ++reached;
      q = run.q;
      v = run.v;
    }
  }
  WARN("random worlds: " << reached << " of " << targets << " targets reached within 2 cm in 3 s; smallest clearance "
                         << worst_clearance << " m");
  CHECK(targets >= 0.9 * 2 * worlds);  // a target that cannot be placed clear of the world is skipped
  CHECK(reached >= 0.9 * targets);
}

TEST_CASE("closed loop: a target that folds the arm into itself is stopped by self-collision avoidance",
          "[collision][loop]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  const auto map = makeMap(robot, World{}, "{}");
  // The hand is asked to go behind and below its own shoulder, through the base column.
  const Eigen::Vector3d goal(-0.1, 0.0, 0.1);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  const LoopResult without = runLoop(robot, map, goal, readyPose(), v, 3.0, 0.005, false);
  CHECK(without.min_clearance < 0.0);  // the target really asks for a self-collision
  for (const char* form : {"{form: rmpflow}", "{form: rmp2}"}) {
    const LoopResult with = runLoop(robot, map, goal, readyPose(), v, 3.0, 0.005, true, form);
    INFO(form << ": clearance " << with.min_clearance << " m at " << with.closest << "; without avoidance "
              << without.min_clearance << " m at " << without.closest);
    CHECK(with.min_clearance > 0.0);
  }
}

TEST_CASE("closed loop: the arm gets out of the way of an obstacle moving into it", "[collision][loop]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  Kinematics kin(*robot);
  kin.update(readyPose(), Eigen::VectorXd::Zero(7));
  const Eigen::Vector3d elbow = kin.linkPose(robot->linkIndex("panda_link4")).t;
  // A ball sweeps along y through the elbow: from 0.5 m to one side to 0.5 m to the other in 2 s (phase -π/2).
  World world;
  world.obstacles = loadObstacles({"{name: ball, type: sphere, radius: 0.06, position: " + vec(elbow) +
                                   ", motion: {type: linear, amplitude: [0, 0.5, 0], period: 4, phase: -1.5707963}}"});
  const auto map = makeMap(robot, world, "{}");
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  const LoopResult without = runLoop(robot, map, std::nullopt, readyPose(), v, 2.0, 0.005, false);
  CHECK(without.min_clearance < 0.0);
  for (const char* form : {"{form: rmpflow}", "{form: rmp2}"}) {
    const LoopResult with = runLoop(robot, map, std::nullopt, readyPose(), v, 2.0, 0.005, true, form);
    INFO(form << ": clearance " << with.min_clearance << " m at " << with.closest << "; without avoidance "
              << without.min_clearance << " m");
    CHECK(with.min_clearance > 0.0);
    CHECK((with.q - readyPose()).norm() > 0.1);  // it moved out of the way
  }
}

TEST_CASE("closed loop: configs/examples/panda_obstacles.yaml reaches its goal past a moving ball", "[collision][loop]") {
  LoadOptions options;
  options.registry = test::pluginRegistry();
  const Configuration e = loadConfiguration(test::sourcePath("configs/examples/panda_obstacles.yaml"), options);
  const RmpTree& tree = *e.tree;
  const NodeId collision = *tree.findNode("/tree/collision");
  const NodeId hand = *tree.findNode("/tree/hand");
  TreeData data = tree.createData();
  Eigen::VectorXd q = e.q0, v = e.qd0;
  const double dt = e.simulation.dt;
  double clearance = std::numeric_limits<double>::infinity();
  StepMetric metrics[4];
  for (long k = 0; k * dt <= e.simulation.duration; ++k) {
    tree.step(data, q, v, k * dt);
    const int n = tree.node(collision).reporting->stepMetrics(data.workspace(collision), metrics, 4);
    for (int j = 0; j < n; ++j)
      if (std::string(metrics[j].key) == "min_clearance_m") clearance = std::min(clearance, metrics[j].value);
    v += dt * data.acceleration();
    e.robot->integrate(q, v, dt, q);
  }
  CHECK(clearance > 0.0);
  CHECK((data.x(hand) - Eigen::Vector3d(0.5, 0.25, 0.3)).norm() < 0.01);
}

TEST_CASE("rmpkit run on the example: summary.json has min_clearance_m, closest_pair, pairs_checked_per_step",
          "[collision][loop]") {
  const auto out = std::filesystem::path(test::scratchPath("rmpkit_collision_summary"));
  std::filesystem::remove_all(out);
  const auto run = test::runCli("run " + test::sourcePath("configs/examples/panda_obstacles.yaml") + " --out " +
                                out.string() + " --quiet");
  REQUIRE(run.exit_code == 0);
  std::ifstream file(out / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto number = [&](const std::string& key) {
    const auto at = text.find("\"" + key + "\": ");
    REQUIRE(at != std::string::npos);
    return std::stod(text.substr(at + key.size() + 4));
  };
  CHECK(number("min_clearance_m") > 0.0);
  CHECK(number("min_clearance_m") < 0.1);  // the ball passes close
  CHECK(number("pairs_checked_per_step") > 10.0);
  CHECK_THAT(text, Catch::Contains("\"closest_pair\": [\"panda_link"));
  std::filesystem::remove_all(out);
}
