// rmp/joint_limits: loaded by id, messages, the method's formulas (derivatives by finite differences),
// the metric's growth only towards a limit, and a closed loop that keeps the Panda inside its limits.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/simulation.hpp"
#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

// The barrier of method.md §2, written again here from the formula, to check the plugin's analytic derivatives.
double barrier(double q, double qd, double l, double u, double sigma) {
  const double s = (q - l) / (u - l), d = 4 * s * (1 - s);
  const double g = std::exp(-qd * qd / (2 * sigma * sigma));
  const double al = qd < 0 ? 1 - g : 0, au = qd > 0 ? 1 - g : 0;
  const double b = s * (au * d + 1 - au) + (1 - s) * (al * d + 1 - al);
  return 1 / (b * b);
}

std::shared_ptr<const LeafPolicy> limitsFor(const std::shared_ptr<const RobotModel>& robot, const std::string& yaml) {
  return test::leafFromYaml("rmp/joint_limits", yaml, test::robotRoot(*robot), robot);
}

}  // namespace

TEST_CASE("rmp/joint_limits is registered with defaults that pass", "[joint_limits]") {
  const RegisteredPlugin* plugin = test::pluginRegistry()->find("rmp/joint_limits");
  REQUIRE(plugin != nullptr);
  CHECK(plugin->entry->kind == PluginKind::LeafPolicy);
  CHECK(plugin->schema.checkDefaults().empty());
}

TEST_CASE("rmp/joint_limits rejects bad parameters and parents by message", "[joint_limits]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  REQUIRE_THROWS_WITH(limitsFor(panda, "{metric: 0}"),
                      "params.yaml:1:10: error: /tree/test (rmp/joint_limits): parameter 'metric' must be > 0; got 0, "
                      "expected a number > 0");
  REQUIRE_THROWS_WITH(limitsFor(panda, "{sigma: [1]}"),
                      "params.yaml:1:9: error: /tree/test (rmp/joint_limits): parameter 'sigma' has the wrong type; "
                      "got a list, expected a number > 0");
  try {
    limitsFor(panda, "{joints: [panda_joint1, panda_joint77]}");
    FAIL("expected an error");
  } catch (const ParameterError& error) {
    CHECK(std::string(error.what()) == "robot 'panda' has no joint 'panda_joint77'");
    CHECK(error.index() == 1);
  }
  REQUIRE_THROWS_WITH(limitsFor(panda, "{rest: [0, 0]}"), "got 2 values, expected 7 (one per guarded joint)");
  const auto all = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfString(test::allJointTypesUrdf(), "all.urdf"));
  REQUIRE_THROWS_WITH(limitsFor(all, "{joints: [j_continuous]}"),
                      "joint 'j_continuous' is continuous and has no position limits; expected revolute or prismatic "
                      "joints");
  const auto leaf = limitsFor(panda, "{}");
  CHECK(leaf->checkParent(test::vectorSpace(7)) ==
        "reads joint coordinates by their index in the configuration, so it must hang directly below the root of "
        "the tree's robot");
}

TEST_CASE("rmp/joint_limits follows the method's formulas, derivatives checked by finite differences",
          "[joint_limits]") {
  // The free flyer has no bounded joint; use the robot with every joint type and a floating joint mid-chain.
  const auto robot = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfString(test::allJointTypesUrdf(), "all.urdf"));
  const double lambda = 0.2, sigma = 0.4, nu_p = 0.7, nu_d = 1.3, kappa = 0.3;
  const auto leaf = limitsFor(robot, "{metric: 0.2, sigma: 0.4, nu_p: 0.7, nu_d: 1.3, barrier: 0.3}");
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*robot, rng);
    const Eigen::VectorXd v = test::randomVelocity(*robot, rng, 1.0);
    const auto rmp = test::evaluateLeaf(*leaf, q, v);
    REQUIRE(rmp.ok);
    CHECK(test::isSymmetricPsd(rmp.M));
    for (const auto& joint : robot->joints()) {
      const int i = joint.v_index;
      if (joint.type != JointType::Revolute && joint.type != JointType::Prismatic) {
        if (joint.nv > 0) CHECK(rmp.M.col(i).isZero(0.0));
        continue;
      }
      const double qi = q[joint.q_index], qdi = v[i], l = joint.limits.lower, u = joint.limits.upper;
      if ((qi - l) / (u - l) < 0.01 || (qi - l) / (u - l) > 0.99) continue;  // inside the clamp margin only
      const double h = 1e-6;
      const double a = barrier(qi, qdi, l, u, sigma);
      const double da_dq = (barrier(qi + h, qdi, l, u, sigma) - barrier(qi - h, qdi, l, u, sigma)) / (2 * h);
      const double da_dqd = (barrier(qi, qdi + h, l, u, sigma) - barrier(qi, qdi - h, l, u, sigma)) / (2 * h);
      const double M = lambda * a + 0.5 * lambda * qdi * da_dqd;
      const double push = kappa * (1 / (qi - l) - 1 / (u - qi));
      const double f = lambda * a * (nu_p * (0.5 * (l + u) - qi) - nu_d * qdi + push) - 0.5 * lambda * da_dq * qdi * qdi;
      INFO("joint " << joint.name << " q " << qi << " qd " << qdi);
      CHECK(rmp.M(i, i) == Approx(M).epsilon(1e-6));
      CHECK(rmp.f[i] == Approx(f).epsilon(1e-6).margin(1e-9));
    }
  }
}

TEST_CASE("the joint-limit metric grows towards a limit only while moving towards it", "[joint_limits]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  const auto leaf = limitsFor(panda, "{}");
  const Joint& j4 = panda->joints()[panda->jointIndex("panda_joint4")];
  auto metricAt = [&](double s, double qd) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7), v = Eigen::VectorXd::Zero(7);
    q[j4.q_index] = j4.limits.lower + s * (j4.limits.upper - j4.limits.lower);
    v[j4.v_index] = qd;
    return test::evaluateLeaf(*leaf, q, v).M(j4.v_index, j4.v_index);
  };
  const double at_rest = metricAt(0.5, 0.0);
  CHECK(at_rest == Approx(0.1));  // b = 1 in the middle: M = λ
  double previous = at_rest;
  for (double s : {0.9, 0.95, 0.99, 0.995}) {
    const double towards = metricAt(s, 0.5), away = metricAt(s, -0.5), still = metricAt(s, 0.0);
    INFO("s = " << s);
    CHECK(towards > previous);         // keeps growing towards the upper limit
    CHECK(towards > 5 * still);
    CHECK(still == Approx(0.1));       // standing still: no barrier
    CHECK(away < towards);             // moving away: only the far limit's term
    CHECK(away < 1.5 * 0.1);
    if (s >= 0.99) CHECK(towards > 10 * away);
    previous = towards;
  }
  CHECK(metricAt(0.005, -0.5) > 5 * metricAt(0.005, 0.5));  // and the same at the lower limit
}

// A posture pulling joints 2 and 4 out of their limits, weak (metric 0.1) and strong (metric 1). The velocity-gated
// RMPflow form alone (barrier: 0, the default) lets the strong pull creep through; a barrier term holds both.
TEST_CASE("with rmp/joint_limits the Panda stays inside its limits when a posture pulls it out", "[joint_limits]") {
  const std::string panda = test::sourcePath("robots/panda/panda.urdf");
  auto config = [&](const std::string& posture_metric, const std::string& limits) {
    return "robot:\n  urdf: " + panda + "\n  q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
           "tree:\n"
           "  joints:\n"
           "    type: map/joint_subset\n"
           "    children:\n"
           "      posture: {type: rmp/spring_damper, params: {goal: [0, 2.5, 0, 0.5, 0, 1.571, 0.785], k_p: 20, "
           "k_d: 9, metric: " + posture_metric + "}}\n" +
           (limits.empty() ? "" : "  limits: {type: rmp/joint_limits, params: " + limits + "}\n") +
           "simulation: {duration: 4.0, dt: 0.001}\n";
  };
  auto violations = [&](const std::string& posture_metric, const std::string& limits) {
    const RunResult result = runExperiment(loadExperimentFromString(config(posture_metric, limits), "l.yaml", ""), RunOptions{});
    REQUIRE(result.ok);
    return result.joint_limit_violations;
  };
  CHECK(violations("0.1", "") > 0);  // without the policy the pull leaves the limits
  CHECK(violations("0.1", "{metric: 1.0, nu_p: 1.0}") == 0);
  CHECK(violations("1.0", "{metric: 1.0, nu_p: 1.0}") > 0);  // RMPflow's form alone (the default) creeps through
  CHECK(violations("1.0", "{metric: 1.0, nu_p: 1.0, barrier: 0.2}") == 0);
}
