// Core costs: one kinematics pass per robot, frame Jacobian and J̇v reads, and one full control step.
#include <ctime>
#include <random>

#include <benchmark/benchmark.h>

#include "rmpkit/kinematics.hpp"
#include "rmpkit/leaves.hpp"
#include "rmpkit/task_maps.hpp"
#include "rmpkit/tree.hpp"
#include "support/point_obstacles.hpp"

using namespace rmpkit;

namespace {

std::shared_ptr<const RobotModel> robot(const std::string& file) {
  return std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(std::string(RMPKIT_SOURCE_DIR) + "/robots/" + file));
}

Eigen::VectorXd someConfiguration(const RobotModel& model) {
  Eigen::VectorXd q = model.neutralConfiguration();
  for (const auto& joint : model.joints())
    if (joint.nq == 1) q[joint.q_index] = 0.3 + 0.1 * joint.q_index;
  return q;
}

void kinematicsPass(benchmark::State& state, const std::string& file) {
  const auto model = robot(file);
  Kinematics kinematics(*model);
  const Eigen::VectorXd q = someConfiguration(*model);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(model->nv(), 0.4);
  for (auto _ : state) {
    kinematics.update(q, v);
    benchmark::DoNotOptimize(kinematics.linkPose(static_cast<int>(model->links().size()) - 1));
  }
}

void frameJacobianAndJdot(benchmark::State& state, const std::string& file) {
  const auto model = robot(file);
  Kinematics kinematics(*model);
  kinematics.update(someConfiguration(*model), Eigen::VectorXd::Constant(model->nv(), 0.4));
  const int link = static_cast<int>(model->links().size()) - 1;
  Eigen::MatrixXd J(6, model->nv());
  for (auto _ : state) {
    kinematics.frameJacobian(link, Eigen::Vector3d(0.01, 0.0, 0.02), J);
    auto jdot = kinematics.frameJdotV(link, Eigen::Vector3d(0.01, 0.0, 0.02));
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(jdot);
  }
}

void pandaReachStep(benchmark::State& state, bool curvature) {
  const auto model = robot("panda/panda.urdf");
  TreeOptions options;
  options.curvature_terms = curvature;
  RmpTree tree(model, options);
  const NodeId hand = tree.addTaskMap(tree.root(), "hand",
                                      std::make_shared<LinkPointMap>(*model, "panda_hand_tcp", Eigen::Vector3d::Zero()));
  tree.addLeaf(hand, "reach", std::make_shared<SpringDamperLeaf>(Eigen::Vector3d(0.4, 0.2, 0.4), 25.0, 10.0, 10.0));
  const NodeId joints = tree.addTaskMap(tree.root(), "joints",
                                        std::make_shared<JointSubsetMap>(*model, JointSubsetMap::allSingleDofJoints(*model)));
  tree.addLeaf(joints, "damping", std::make_shared<DampingLeaf>(2.0, 0.05));
  tree.addLeaf(tree.root(), "posture", std::make_shared<SpringDamperLeaf>(Eigen::VectorXd::Zero(7), 2.0, 3.0, 0.005));
  TreeData data = tree.createData();
  const Eigen::VectorXd q = someConfiguration(*model), v = Eigen::VectorXd::Constant(7, 0.4);
  for (auto _ : state) benchmark::DoNotOptimize(tree.step(data, q, v, 0.0).data());
}

namespace po = rmpkit::point_obstacles;

/// Issue #22's flat reference: the sum of fixed-size 3x3 terms and a 3x3 Cholesky, obstacles = state.range(0).
void pointObstaclesFlat(benchmark::State& state, bool curvature) {
  const po::Problem problem = po::makeProblem(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(po::flatAcceleration(problem, curvature));
}

/// The same problem as an rmpkit tree of the given shape, one RmpTree::step; fails the benchmark if its q̈ differs
/// from the flat loop's by more than 1e-12 (relative).
void pointObstaclesTree(benchmark::State& state, po::Shape shape, bool curvature) {
  const po::Problem problem = po::makeProblem(static_cast<int>(state.range(0)));
  const RmpTree tree = po::makeTree(problem, shape, curvature);
  TreeData data = tree.createData();
  const Eigen::VectorXd x = problem.x, xd = problem.xd;
  const Eigen::Vector3d reference = po::flatAcceleration(problem, curvature);
  const Eigen::VectorXd& qdd = tree.step(data, x, xd, 0.0);
  if ((qdd - reference).norm() > 1e-12 * reference.norm()) {
    state.SkipWithError("the tree's acceleration differs from the flat loop's");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(tree.step(data, x, xd, 0.0).data());
}

/// This thread's CPU time (s): what it ran, whatever else the core ran meanwhile.
double threadSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// Both in one loop, in blocks of 256 steps each, alternating, timed by the thread's CPU clock: the ratio tree / flat
/// measured within milliseconds, robust to a shared machine's changes of speed and to preemption (counters: flat_ns
/// and tree_ns of CPU time per step, and their ratio).
void pointObstaclesRatio(benchmark::State& state, po::Shape shape, bool curvature) {
  constexpr int kBlock = 256;
  const po::Problem problem = po::makeProblem(static_cast<int>(state.range(0)));
  const RmpTree tree = po::makeTree(problem, shape, curvature);
  TreeData data = tree.createData();
  const Eigen::VectorXd x = problem.x, xd = problem.xd;
  double flat = 0.0, stepped = 0.0;
  for (auto _ : state) {
    const double start = threadSeconds();
    for (int k = 0; k < kBlock; ++k) benchmark::DoNotOptimize(po::flatAcceleration(problem, curvature));
    const double middle = threadSeconds();
    for (int k = 0; k < kBlock; ++k) benchmark::DoNotOptimize(tree.step(data, x, xd, 0.0).data());
    const double end = threadSeconds();
    flat += middle - start;
    stepped += end - middle;
  }
  const double steps = static_cast<double>(state.iterations()) * kBlock;
  state.counters["flat_ns"] = 1e9 * flat / steps;
  state.counters["tree_ns"] = 1e9 * stepped / steps;
  state.counters["ratio"] = stepped / flat;
}

}  // namespace

BENCHMARK_CAPTURE(pointObstaclesRatio, map_and_leaf_curvature_off, po::Shape::MapAndLeaf, false)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesRatio, one_leaf_curvature_off, po::Shape::OneLeaf, false)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesRatio, batch_curvature_off, po::Shape::Batch, false)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesRatio, map_and_leaf_curvature_on, po::Shape::MapAndLeaf, true)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesRatio, one_leaf_curvature_on, po::Shape::OneLeaf, true)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesRatio, batch_curvature_on, po::Shape::Batch, true)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesFlat, curvature_off, false)->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesTree, map_and_leaf_curvature_off, po::Shape::MapAndLeaf, false)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesTree, one_leaf_curvature_off, po::Shape::OneLeaf, false)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesTree, batch_curvature_off, po::Shape::Batch, false)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesFlat, curvature_on, true)->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesTree, map_and_leaf_curvature_on, po::Shape::MapAndLeaf, true)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesTree, one_leaf_curvature_on, po::Shape::OneLeaf, true)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(pointObstaclesTree, batch_curvature_on, po::Shape::Batch, true)
    ->ArgName("obstacles")->Arg(1)->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(kinematicsPass, planar_3link, std::string("planar_3link/planar_3link.urdf"));
BENCHMARK_CAPTURE(kinematicsPass, panda, std::string("panda/panda.urdf"));
BENCHMARK_CAPTURE(kinematicsPass, free_flyer, std::string("free_flyer/inspection_drone.urdf"));
BENCHMARK_CAPTURE(frameJacobianAndJdot, panda_tcp, std::string("panda/panda.urdf"));
BENCHMARK_CAPTURE(frameJacobianAndJdot, free_flyer_tip, std::string("free_flyer/inspection_drone.urdf"));
BENCHMARK_CAPTURE(pandaReachStep, curvature_on, true);
BENCHMARK_CAPTURE(pandaReachStep, curvature_off, false);
