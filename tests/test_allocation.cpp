// The control step allocates nothing: heap allocations are counted over 1000 steps of realistic trees, over
// the whole inspection missions with task adaptation and the simulated operator running, and over the IK-guided
// examples before and after a new goal.
#include <atomic>
#include <limits>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "rmpkit/async_ik.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/leaves.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "rmpkit/task_maps.hpp"
#include "rmpkit/tree.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

class NaNLeaf : public LeafPolicy {
 public:
  int dim() const override { return kAnyDimension; }
  bool evaluate(const LeafInput&, LeafOutput& out, Workspace*) const override {
    out.f.setConstant(std::numeric_limits<double>::quiet_NaN());
    return true;
  }
};

std::size_t allocationsOver(const RmpTree& tree, TreeData& data, const RobotModel& robot, int steps, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::VectorXd q = test::randomConfiguration(robot, rng);
  Eigen::VectorXd v = test::randomVelocity(robot, rng, 0.5);
  tree.step(data, q, v, 0.0);  // warm-up outside the count
  const double dt = 0.002;
  test::startCountingAllocations();
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd& qdd = tree.step(data, q, v, k * dt);
    v += dt * qdd;
    robot.integrate(q, v, dt, q);
  }
  return test::stopCountingAllocations();
}

}  // namespace

TEST_CASE("the allocation counter counts every thread, or with this_thread_only the calling thread alone", "[allocation]") {
  // Another thread makes two allocations (a vector and its elements) while this one makes one. The other thread
  // runs and allocates once before the count starts: its start-up allocates too (under ASan, 3 more).
  for (const bool this_thread_only : {false, true}) {
    std::atomic<int> stage{0};
    std::thread other([&] {
      auto warm_up = std::make_unique<std::vector<int>>(100, 1);
      stage.store(1);
      while (stage.load() == 1) std::this_thread::yield();
      auto values = std::make_unique<std::vector<int>>(100, 1);
      stage.store(values->size() == warm_up->size() ? 3 : 4);
    });
    while (stage.load() == 0) std::this_thread::yield();
    test::startCountingAllocations(this_thread_only);
    stage.store(2);
    while (stage.load() == 2) std::this_thread::yield();
    auto own = std::make_unique<int>(3);
    const std::size_t counted = test::stopCountingAllocations();
    other.join();
    INFO("this_thread_only " << this_thread_only << ", own value " << *own);
    CHECK(counted == (this_thread_only ? 1u : 3u));
  }
}

TEST_CASE("the allocation counter sees allocations", "[allocation]") {
  static std::vector<double>* volatile vector_sink = nullptr;
  test::startCountingAllocations();
  vector_sink = new std::vector<double>(100);
  Eigen::VectorXd eigen_vector = Eigen::VectorXd::Random(50);
  const std::size_t count = test::stopCountingAllocations();
  CHECK(eigen_vector.size() == 50);
  delete vector_sink;
  CHECK(count >= 3);  // the std::vector object, its buffer, the Eigen buffer
}

TEST_CASE("1000 control steps of a Panda tree allocate nothing", "[allocation]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  for (auto estimate : {ConditionEstimate::CholeskyDiagonal, ConditionEstimate::Exact}) {
    for (double max_condition : {1e12, 1.0}) {  // 1.0 forces the pseudo-inverse path every step
      TreeOptions options;
      options.condition_estimate = estimate;
      options.max_condition = max_condition;
      RmpTree tree(robot, options);
      const NodeId hand = tree.addTaskMap(tree.root(), "hand",
                                          std::make_shared<LinkPointMap>(*robot, "panda_hand_tcp", Eigen::Vector3d::Zero()));
      tree.addLeaf(hand, "reach", std::make_shared<SpringDamperLeaf>(Eigen::Vector3d(0.4, 0.2, 0.5), 10.0, 5.0, 1.0));
      const NodeId obstacle = tree.addTaskMap(hand, "obstacle",
                                              std::make_shared<DistanceToPointMap>(Eigen::Vector3d(0.5, 0.0, 0.3)));
      tree.addLeaf(obstacle, "keep_away", std::make_shared<SpringDamperLeaf>(Eigen::VectorXd::Constant(1, 0.3), 2.0, 1.0, 0.5));
      tree.addLeaf(hand, "broken", std::make_shared<NaNLeaf>());
      const NodeId joints = tree.addTaskMap(tree.root(), "joints",
                                            std::make_shared<JointSubsetMap>(*robot, JointSubsetMap::allSingleDofJoints(*robot)));
      tree.addLeaf(joints, "damping", std::make_shared<DampingLeaf>(2.0, 0.1));
      tree.addLeaf(tree.root(), "posture", std::make_shared<SpringDamperLeaf>(Eigen::VectorXd::Zero(7), 1.0, 2.0, 0.05));
      TreeData data = tree.createData();
      INFO("estimate " << static_cast<int>(estimate) << " max_condition " << max_condition);
      CHECK(allocationsOver(tree, data, *robot, 1000, 51) == 0);
      CHECK(data.faultCount(*tree.findNode("/tree/hand/broken")) == 1001);
      CHECK(data.acceleration().allFinite());
      CHECK(data.resolveReport().used_pseudo_inverse == (max_condition == 1.0));
    }
  }
}

TEST_CASE("1000 control steps of the free-flying robot allocate nothing", "[allocation][floating]") {
  const auto robot = test::loadRobot("free_flyer/inspection_drone.urdf");
  RmpTree tree(robot);
  const NodeId tip = tree.addTaskMap(tree.root(), "tip",
                                     std::make_shared<LinkPointMap>(*robot, "tool_tip", Eigen::Vector3d::Zero()));
  tree.addLeaf(tip, "reach", std::make_shared<SpringDamperLeaf>(Eigen::Vector3d(1.0, 0.5, 1.5), 10.0, 5.0, 1.0));
  tree.addLeaf(tree.root(), "damping", std::make_shared<DampingLeaf>(1.0, 0.1));
  TreeData data = tree.createData();
  CHECK(allocationsOver(tree, data, *robot, 1000, 52) == 0);
}

// The missions as `rmpkit run` takes them (configs/inspection): kinematics, surface charts, collision avoidance on the
// arm (24 wall panels, a floor, self-collision), the simulated operator's input, the leaves, task adaptation's
// weights, pullback and resolve, the recorder and the integration, every step from the second to the last (every
// transition of the operator's sequence), with log.csv written.
TEST_CASE("the inspection missions allocate nothing per step, with the adapter, the simulated operator and the log", "[allocation][inspection]") {
  for (const char* config : {"configs/inspection/free_flyer.yaml", "configs/inspection/panda.yaml"}) {
    INFO(config);
    LoadOptions options;
    // The sanitizer pass runs the first 4 s only (same code, ~10x slower).
    if (test::sampleCount(1, 0) == 0) options.overrides.push_back("simulation.duration=4");
    const Configuration experiment = loadConfiguration(test::sourcePath(config), options);
    REQUIRE(experiment.adapter);
    REQUIRE(experiment.input);
    // From the end of step 0 (the warm-up: the adapter forms its groups, the log its header) to the end of the last.
    std::size_t allocations = 0;
    long long counted = 0;
    RunOptions run_options{test::scratchPath("allocation_mission"), {}, {}};
    run_options.after_step = [&](long long step) {
      if (step > 0) allocations += test::stopCountingAllocations(), ++counted;
      test::startCountingAllocations();
    };
    const RunResult run = runExperiment(experiment, run_options);
    test::stopCountingAllocations();  // the summary after the last step
    INFO(counted << " counted steps");
    REQUIRE(run.ok);
    CHECK(counted == run.steps);
    CHECK(allocations == 0);
    CHECK(run.fault_events == 0);
    if (test::sampleCount(1, 0) == 1) CHECK(run.stop_reason == "input_done");  // the operator visited every task
  }
}

// rmp/posture with ik_link: the IK runs when the tree is built and on its worker after retarget(); the steps that
// follow, the one that takes up the new goal included, allocate nothing (counted with the worker idle, waiting).
TEST_CASE("the IK-guided examples allocate nothing per step, also when a new goal is taken up", "[allocation][ik]") {
  for (const char* config : {"configs/examples/panda_pose_ik.yaml", "configs/examples/panda_obstacles.yaml"}) {
    INFO(config);
    const Configuration experiment = loadConfiguration(test::sourcePath(config));
    Controller controller(experiment);
    const TreeNode& guide = experiment.tree->node(*experiment.tree->findNode("/tree/guide"));
    const auto* guided = dynamic_cast<const IkGuided*>(guide.leaf.get());
    REQUIRE(guided != nullptr);
    Eigen::VectorXd q = experiment.q0, v = experiment.qd0;
    const double dt = controller.dt();
    const auto run = [&](int from, int steps) {
      test::startCountingAllocations();
      for (int k = from; k < from + steps; ++k) {
        v += dt * controller.step(q, v, k * dt);
        experiment.robot->integrate(q, v, dt, q);
      }
      return test::stopCountingAllocations();
    };
    controller.step(q, v, 0.0);  // warm-up outside the count
    CHECK(run(1, 500) == 0);
    guided->waitForGoal(guided->retarget(Eigen::Vector3d(0.4, -0.2, 0.4), std::nullopt, q));
    CHECK(run(501, 500) == 0);
    CHECK(controller.data().faultsThisStep().empty());
  }
}
