// Closed loops on the configurations users run (configs/examples): the Panda reaching 100 seeded random
// poses inside its joint limits (96 by the reactive tree alone, all 100 with IK guidance), the planar arm settling at the closest point to a target out of reach, the
// free flyer turning by 170 degrees, and the summary's `targets` entries checked against the log.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "rmpkit/lie.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "support/test_support.hpp"
#include "support/yaml_text.hpp"

using namespace rmpkit;

namespace {


const TargetResult& targetAt(const RunResult& result, const std::string& path) {
  for (const TargetResult& target : result.targets)
    if (target.path == path) return target;
  FAIL("no target " << path);
  throw std::logic_error("unreachable");
}

std::vector<std::vector<double>> readLog(const std::string& file, std::vector<std::string>& header) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  header.clear();
  std::istringstream names(line);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::vector<double> row;
    for (std::string cell; std::getline(cells, cell, ',');) {
      try {
        row.push_back(std::stod(cell));
      } catch (const std::exception&) {
        row.push_back(NAN);  // status columns
      }
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

namespace {

/// One random pose problem: a start inside the limits and a goal pose of the hand, reached at goal_q.
struct PoseTrial {
  Eigen::VectorXd start, goal_q;
  Pose goal;
};

/// How a run of one trial ended, measured from the final state.
struct PoseOutcome {
  RunResult result;
  double position_error = 0.0, rotation_error = 0.0;
  double closest_to_limit = 0.0;  ///< rad: the nearest any joint ended to one of its limits
  bool reached() const { return position_error < 1e-3 && rotation_error < 0.01; }
};

// Starts and goals are drawn around the Panda's ready posture (±0.8 rad per joint, kept 0.2 rad inside the
// limits); each goal pose is the hand's pose at a drawn configuration, so it is reachable inside the limits.
std::vector<PoseTrial> drawPoseTrials(const RobotModel& robot, int count) {
  const Eigen::VectorXd ready = (Eigen::VectorXd(7) << 0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398).finished();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> offset(-0.8, 0.8);
  Kinematics kinematics(robot);
  std::vector<PoseTrial> trials;
  for (int trial = 0; trial < count; ++trial) {
    PoseTrial drawn{Eigen::VectorXd(7), Eigen::VectorXd(7), Pose{}};
    for (int i = 0; i < 7; ++i) {
      const JointLimits& limits = robot.joints()[static_cast<std::size_t>(i)].limits;
      drawn.start[i] = std::clamp(ready[i] + offset(rng), limits.lower + 0.2, limits.upper - 0.2);
      drawn.goal_q[i] = std::clamp(ready[i] + offset(rng), limits.lower + 0.2, limits.upper - 0.2);
    }
    kinematics.update(drawn.goal_q, Eigen::VectorXd::Zero(7));
    drawn.goal = kinematics.linkPose(robot.linkIndex("panda_hand_tcp"));
    trials.push_back(drawn);
  }
  return trials;
}

/// Runs config (panda_pose.yaml or panda_pose_ik.yaml) on one trial, the goal set on every node that names it.
PoseOutcome runPoseTrial(const std::string& config, const std::shared_ptr<PluginRegistry>& registry,
                         const RobotModel& robot, const PoseTrial& trial, bool guided) {
  const std::string rpy = test::yamlList(trial.goal.R.eulerAngles(2, 1, 0).reverse());
  LoadOptions options;
  options.registry = registry;
  options.overrides = {"robot.q0=" + test::yamlList(trial.start), "tree.hand.reach.params.goal=" + test::yamlList(trial.goal.t),
                       "tree.wrist.params.goal_rpy=" + rpy};
  if (guided) {
    options.overrides.push_back("tree.guide.params.ik_position=" + test::yamlList(trial.goal.t));
    options.overrides.push_back("tree.guide.params.ik_orientation_rpy=" + rpy);
  }
  PoseOutcome outcome{runExperiment(loadConfiguration(config, options), RunOptions{})};
  const int tcp = robot.linkIndex("panda_hand_tcp");
  Kinematics kinematics(robot);
  kinematics.update(outcome.result.final_q, outcome.result.final_qd);
  outcome.position_error = (kinematics.linkPose(tcp).t - trial.goal.t).norm();
  outcome.rotation_error = so3Log(trial.goal.R.transpose() * kinematics.linkPose(tcp).R).norm();
  outcome.closest_to_limit = 1e9;
  for (int i = 0; i < 7; ++i) {
    const JointLimits& limits = robot.joints()[static_cast<std::size_t>(i)].limits;
    outcome.closest_to_limit = std::min({outcome.closest_to_limit, outcome.result.final_q[i] - limits.lower,
                                         limits.upper - outcome.result.final_q[i]});
  }
  return outcome;
}

/// The checks every run makes: it ran, inside the limits, without faults, and its targets report what was measured.
void checkPoseRun(const PoseOutcome& outcome) {
  REQUIRE(outcome.result.ok);
  CHECK(outcome.result.joint_limit_violations == 0);
  CHECK(outcome.result.fault_events == 0);
  const TargetResult& reach = targetAt(outcome.result, "/tree/hand/reach");
  const TargetResult& align = targetAt(outcome.result, "/tree/wrist/align");
  CHECK(reach.final_error == Approx(outcome.position_error).margin(1e-9));
  CHECK(align.final_error == Approx(outcome.rotation_error).margin(1e-9));
  if (outcome.reached()) {
    CHECK(reach.reach_time_s.has_value());
    CHECK(align.reach_time_s.has_value());
  }
}

}  // namespace

// Both configurations on the same seeded draws: panda_pose.yaml (a purely reactive tree) and panda_pose_ik.yaml (the
// same tree with rmp/posture's goal from inverse kinematics of the pose goal).
TEST_CASE("the Panda reaches 100 seeded random poses from random starts with IK guidance and never leaves its limits",
          "[closed_loop][panda][ik]") {
  const std::string reactive = test::sourcePath("configs/examples/panda_pose.yaml");
  const std::string guided = test::sourcePath("configs/examples/panda_pose_ik.yaml");
  const auto robot = test::loadRobot("panda/panda.urdf");
  auto registry = std::make_shared<PluginRegistry>();
  registry->loadDefaults();
  // The sanitizer pass runs 20 of the 100 (the same code ~10x slower): trials 60 to 79, which hold one of the
  // reactive tree's misses (trial 70), so that pass sees a rescue too.
  const std::vector<PoseTrial> drawn = drawPoseTrials(*robot, 100);
  const int first = test::sampleCount(0, 60);
  const std::vector<PoseTrial> trials(drawn.begin() + first, drawn.begin() + first + test::sampleCount(100, 20));
  const int count = static_cast<int>(trials.size());
  int reached = 0, reached_guided = 0, rescued = 0;
  std::ostringstream misses;
  for (int trial = 0; trial < count; ++trial) {
    INFO("trial " << first + trial << ", start " << test::yamlList(trials[trial].start) << ", goal configuration "
                  << test::yamlList(trials[trial].goal_q));
    const PoseOutcome without = runPoseTrial(reactive, registry, *robot, trials[trial], false);
    checkPoseRun(without);
    const PoseOutcome with = runPoseTrial(guided, registry, *robot, trials[trial], true);
    checkPoseRun(with);
    reached += without.reached();
    reached_guided += with.reached();
    CHECK(with.position_error < 1e-3);
    CHECK(with.rotation_error < 0.01);
    if (!without.reached()) {
      // A miss must be the known local minimum: a joint held in its limit band (it stays there with more time).
      CHECK(without.closest_to_limit < 0.2);
      rescued += with.reached();
      misses << "trial " << first + trial << ": " << without.position_error << " m, " << without.rotation_error
             << " rad, a joint " << without.closest_to_limit << " rad from its limit; with IK guidance "
             << with.position_error << " m, " << with.rotation_error << " rad\n";
    }
  }
  INFO(misses.str());
  // Without guidance: issue #4's floor of 95 of 100 (measured 96 for this seed: trials 45, 52, 70 and 85 missed;
  // 19 of 20 in the sanitizer pass). The misses end at rest against the elbow's (joint 4's) upper limit, the nearly
  // straight arm: a local minimum of a reactive policy, checked above. With guidance (issue #23): every one, and
  // the draws must hold misses of the reactive tree for that to show anything.
  CHECK(reached >= count - count / 20);
  CHECK(reached < count);
  CHECK(reached_guided == count);
  CHECK(rescued == count - reached);
}

TEST_CASE("the planar arm given a target out of reach settles at the closest point without oscillating",
          "[closed_loop][planar]") {
  const auto out = test::scratchPath("rmpkit_planar_out_of_reach");
  LoadOptions options;
  options.overrides = {"outputs.log_every=1"};
  const Configuration experiment = loadConfiguration(test::sourcePath("configs/examples/planar_out_of_reach.yaml"), options);
  const RunResult result = runExperiment(experiment, RunOptions{out, {}, {}});
  REQUIRE(result.ok);
  CHECK(result.joint_limit_violations == 0);

  // Reach of the arm: the tool's distance from the base with every joint at 0.
  const RobotModel& robot = *experiment.robot;
  const int tool = robot.linkIndex("tool");
  Kinematics kinematics(robot);
  kinematics.update(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
  const double reach = kinematics.linkPose(tool).t.norm();
  const Eigen::Vector3d goal(2.0, 0.5, 0.0);
  const Eigen::Vector3d closest = reach * goal.normalized();

  std::vector<std::string> header;
  const auto rows = readLog(out + "/log.csv", header);
  REQUIRE(rows.size() > 100);
  double previous = 1e9, largest_rise = 0.0;
  for (const auto& row : rows) {
    const Eigen::Vector3d q(row[1], row[2], row[3]);
    kinematics.update(q, Eigen::VectorXd::Zero(3));
    const double distance = (kinematics.linkPose(tool).t - goal).norm();
    largest_rise = std::max(largest_rise, distance - previous);
    previous = distance;
  }
  CHECK(largest_rise < 1e-6);  // the distance to the goal never grows by a micrometre: no overshoot, no oscillation
  kinematics.update(result.final_q, result.final_qd);
  CHECK((kinematics.linkPose(tool).t - closest).norm() < 1e-3);
  CHECK(result.final_qd.norm() < 1e-3);
  const TargetResult& target = targetAt(result, "/tree/tip/reach");
  CHECK(target.final_error == Approx((goal - closest).norm()).margin(1e-3));
  CHECK_FALSE(target.reach_time_s.has_value());
  std::filesystem::remove_all(out);
}

TEST_CASE("the mimic gripper reaches its point and both fingers stay inside their limits", "[closed_loop][mimic]") {
  const auto out = test::scratchPath("rmpkit_mimic_gripper_grasp");
  LoadOptions options;
  options.overrides = {"outputs.log_every=1"};
  const Configuration experiment = loadConfiguration(test::sourcePath("configs/examples/mimic_gripper_grasp.yaml"), options);
  const RobotModel& robot = *experiment.robot;
  REQUIRE(robot.nq() == 5);
  const RunResult result = runExperiment(experiment, RunOptions{out, {}, {}});
  REQUIRE(result.ok);
  CHECK(result.joint_limit_violations == 0);
  Kinematics kinematics(robot);
  kinematics.update(result.final_q, result.final_qd);
  CHECK((kinematics.linkPose(robot.linkIndex("tcp")).t - Eigen::Vector3d(0.4, 0.2, 0.35)).norm() < 1e-3);
  // The posture pulls the left finger to 0.05 m; the right finger, q_right = q_left, allows 0.035 m: the left one
  // opens (from 0.01 m) but never past 0.035 m, at any logged step.
  const Joint& left = robot.joints()[robot.jointIndex("left_finger_joint")];
  const Joint& right = robot.joints()[robot.jointIndex("right_finger_joint")];
  std::vector<std::string> header;
  const auto rows = readLog(out + "/log.csv", header);
  REQUIRE(rows.size() > 100);
  double widest = 0.0;
  for (const auto& row : rows) widest = std::max(widest, row[1 + left.q_index]);
  CHECK(widest <= right.urdf_limits.upper);
  CHECK(result.final_q[left.q_index] > 0.03);
  std::filesystem::remove_all(out);
}

TEST_CASE("the free flyer turns by 170 degrees from its configuration file", "[closed_loop][free_flyer]") {
  const Configuration experiment = loadConfiguration(test::sourcePath("configs/examples/free_flyer_turn.yaml"));
  const RunResult result = runExperiment(experiment, RunOptions{});
  REQUIRE(result.ok);
  CHECK(result.fault_events == 0);
  Kinematics kinematics(*experiment.robot);
  kinematics.update(experiment.q0, experiment.qd0);
  const int tool = experiment.robot->linkIndex("tool_tip");
  const Eigen::Matrix3d start = kinematics.linkPose(tool).R;
  kinematics.update(result.final_q, result.final_qd);
  const Eigen::Quaterniond goal(0.0871557427, 0.3018925827, -0.5031543046, 0.8050468873);
  CHECK(so3Log(start.transpose() * goal.toRotationMatrix()).norm() > 150.0 * M_PI / 180.0);
  CHECK(so3Log(goal.toRotationMatrix().transpose() * kinematics.linkPose(tool).R).norm() < 0.01);
  CHECK((kinematics.linkPose(tool).t - Eigen::Vector3d(0.3, 0.2, 1.1)).norm() < 1e-3);
  CHECK(targetAt(result, "/tree/tool/reach").reach_time_s.has_value());
  CHECK(targetAt(result, "/tree/heading/align").reach_time_s.has_value());
}

// reach_time_s is when the error entered its tolerance for good: recomputed here from the logged states.
TEST_CASE("summary.json lists every target with its final error and reach time", "[closed_loop][summary]") {
  const auto out = test::scratchPath("rmpkit_targets_summary");
  LoadOptions options;
  options.overrides = {"outputs.log_every=1", "simulation.duration=3.0", "simulation.stop_speed=0"};
  const Configuration experiment = loadConfiguration(test::sourcePath("configs/examples/panda_pose.yaml"), options);
  const RunResult result = runExperiment(experiment, RunOptions{out, {}, {}});
  REQUIRE(result.ok);
  const RobotModel& robot = *experiment.robot;
  const int tcp = robot.linkIndex("panda_hand_tcp");
  const Eigen::Vector3d goal(0.45, 0.2, 0.35);
  std::vector<std::string> header;
  const auto rows = readLog(out + "/log.csv", header);
  Kinematics kinematics(robot);
  double entered = -1.0;
  for (const auto& row : rows) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = row[static_cast<std::size_t>(1 + i)];
    kinematics.update(q, Eigen::VectorXd::Zero(7));
    const double error = (kinematics.linkPose(tcp).t - goal).norm();
    if (error <= 1e-3) {
      if (entered < 0) entered = row[0];
    } else {
      entered = -1.0;
    }
  }
  REQUIRE(entered > 0.0);
  const TargetResult& reach = targetAt(result, "/tree/hand/reach");
  REQUIRE(reach.reach_time_s.has_value());
  CHECK(*reach.reach_time_s == Approx(entered).margin(1e-9));
  std::ifstream file(out + "/summary.json");
  const std::string summary((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::ostringstream entry;
  entry.precision(17);
  entry << "\"/tree/hand/reach\": {\"final_error\": " << reach.final_error << ", \"tolerance\": 0.001, \"reach_time_s\": "
        << *reach.reach_time_s << ", \"goal\": [";
  CHECK_THAT(summary, Catch::Contains("\"targets\": {" + entry.str()));
  CHECK_THAT(summary, Catch::Contains("\"/tree/wrist/align\": {\"final_error\": "));
  std::filesystem::remove_all(out);
}
