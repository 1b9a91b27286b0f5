// rmp/joint_limits: loaded by id, messages, the method's formulas (derivatives by finite differences),
// the RMPflow metric's growth only towards a limit, the proximity barrier, and closed loops that keep the Panda
// inside its limits.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/experiments/simulation.hpp"
#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

// The barrier of docs/mathematics.md, written again here from the formula, to check the plugin's analytic derivatives.
double barrier(double q, double qd, double l, double u, double sigma) {
  const double s = (q - l) / (u - l), d = 4 * s * (1 - s);
  const double g = std::exp(-qd * qd / (2 * sigma * sigma));
  const double al = qd < 0 ? 1 - g : 0, au = qd > 0 ? 1 - g : 0;
  const double b = s * (au * d + 1 - au) + (1 - s) * (al * d + 1 - al);
  return 1 / (b * b);
}

// The proximity barrier's metric μ (φ(d_l)² + φ(d_u)²) and push φ(d_l)² − φ(d_u)², φ(d) = ζ/d − 1 for d < ζ.
double proximityPhi(double d, double zone) { return d < zone ? zone / d - 1 : 0.0; }
double proximityMetric(double q, double l, double u, double zone) {
  return std::pow(proximityPhi(q - l, zone), 2) + std::pow(proximityPhi(u - q, zone), 2);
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
  const double lambda = 0.2, sigma = 0.4, nu_p = 0.7, nu_d = 1.3, kappa = 0.3, mu = 0.6, zone = 0.5;
  const auto leaf = limitsFor(robot, "{metric: 0.2, sigma: 0.4, nu_p: 0.7, nu_d: 1.3, barrier: 0.3, "
                                     "barrier_metric: 0.6, zone: 0.5}");
  int in_band = 0;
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
      const double m_b = mu * proximityMetric(qi, l, u, zone);
      const double dm_b = mu * (proximityMetric(qi + h, l, u, zone) - proximityMetric(qi - h, l, u, zone)) / (2 * h);
      const double push = kappa * (std::pow(proximityPhi(qi - l, zone), 2) - std::pow(proximityPhi(u - qi, zone), 2));
      if (m_b > 0) ++in_band;
      const double M = lambda * a + 0.5 * lambda * qdi * da_dqd + m_b;
      const double f = lambda * a * (nu_p * (0.5 * (l + u) - qi) - nu_d * qdi) - 0.5 * lambda * da_dq * qdi * qdi +
                       m_b * (push - nu_d * qdi) - 0.5 * dm_b * qdi * qdi;
      INFO("joint " << joint.name << " q " << qi << " qd " << qdi);
      CHECK(rmp.M(i, i) == Approx(M).epsilon(1e-6));
      CHECK(rmp.f[i] == Approx(f).epsilon(1e-6).margin(1e-9));
    }
  }
  CHECK(in_band > 5);  // the proximity barrier was exercised, not only the RMPflow part
}

TEST_CASE("the proximity barrier is zero outside its band and grows without bound at a limit, at any speed",
          "[joint_limits]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  const auto leaf = limitsFor(panda, "{zone: 0.2, barrier_metric: 1.0, barrier: 1.0}");
  const auto rmpflow = limitsFor(panda, "{zone: 0.2, barrier_metric: 0, barrier: 0}");
  const Joint& j4 = panda->joints()[panda->jointIndex("panda_joint4")];
  auto at = [&](const LeafPolicy& policy, double distance_to_upper, double qd) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7), v = Eigen::VectorXd::Zero(7);
    q[j4.q_index] = j4.limits.upper - distance_to_upper;
    v[j4.v_index] = qd;
    const auto rmp = test::evaluateLeaf(policy, q, v);
    return std::make_pair(rmp.M(j4.v_index, j4.v_index), rmp.f[j4.v_index]);
  };
  for (double qd : {-0.3, 0.0, 0.3}) {
    INFO("qd = " << qd);
    CHECK(at(*leaf, 0.25, qd).first == Approx(at(*rmpflow, 0.25, qd).first));  // outside the band: RMPflow's
    CHECK(at(*leaf, 0.25, qd).second == Approx(at(*rmpflow, 0.25, qd).second));
    double previous = at(*leaf, 0.2, qd).first;
    for (double d : {0.15, 0.1, 0.05, 0.02, 0.01}) {
      const auto [M, f] = at(*leaf, d, qd);
      CHECK(M > previous);
      CHECK(M - at(*rmpflow, d, qd).first == Approx(std::pow(0.2 / d - 1, 2)).epsilon(1e-9));
      if (qd >= 0.0) CHECK(f < 0.0);  // pushes down, away from the upper limit
      previous = M;
    }
    CHECK(at(*leaf, 0.01, qd).first > 300.0);  // (0.2/0.01 - 1)^2 = 361
  }
}

TEST_CASE("the joint-limit metric grows towards a limit only while moving towards it", "[joint_limits]") {
  const auto panda = test::loadRobot("panda/panda.urdf");
  const auto leaf = limitsFor(panda, "{barrier_metric: 0, barrier: 0}");  // RMPflow's form alone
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
// RMPflow form alone (barrier_metric: 0, barrier: 0) lets the strong pull creep through; the defaults hold both.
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
    const RunResult result = runExperiment(loadConfigurationFromString(config(posture_metric, limits), "l.yaml", ""), RunOptions{});
    REQUIRE(result.ok);
    return result.joint_limit_violations;
  };
  CHECK(violations("0.1", "") > 0);  // without the policy the pull leaves the limits
  const std::string rmpflow = "{metric: 1.0, nu_p: 1.0, barrier_metric: 0, barrier: 0}";
  CHECK(violations("0.1", rmpflow) == 0);
  CHECK(violations("1.0", rmpflow) > 0);  // RMPflow's form alone creeps through
  CHECK(violations("1.0", "{metric: 1.0, nu_p: 1.0}") == 0);
  CHECK(violations("10.0", "{}") == 0);  // the defaults hold even a pull 100 times stronger
}

TEST_CASE("rmp/joint_limits guards only joints with a finite range and names the others", "[joint_limits][limits]") {
  const auto robot = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(test::sourcePath("tests/robots/limits_left_out.urdf")));
  // wheel reads [0, 0] and turret [-inf, inf]: by default only lift, [0, 0.4], is guarded (one rest value).
  CHECK(limitsFor(robot, "{rest: [0.2]}") != nullptr);
  REQUIRE_THROWS_WITH(limitsFor(robot, "{rest: [0.2, 0]}"), "got 2 values, expected 1 (one per guarded joint)");
  REQUIRE_THROWS_WITH(limitsFor(robot, "{joints: [wheel]}"),
                      "joint 'wheel' has the range [0, 0]; expected finite limits with lower < upper to guard");
  REQUIRE_THROWS_WITH(limitsFor(robot, "{joints: [lift, turret]}"),
                      "joint 'turret' has the range [-inf, inf]; expected finite limits with lower < upper to guard");
}
