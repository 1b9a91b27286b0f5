// adapter/task_adaptation: the likelihood and prior against hand-derived values, the paper's 2-D example, conflict
// groups, weights that hold under u_H = 0, no NaN at an optimum, no allocation per step, messages.
#include <cmath>
#include <random>

#include <Eigen/LU>
#include <catch2/catch.hpp>

#include "likelihood.hpp"
#include "way_history.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/input_space.hpp"
#include "rmpkit/symmetric_eigen.hpp"
#include "support/adapter_loop.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;
using rmpkit::plugins::Sharpening;
using rmpkit::plugins::targetWeight;
using rmpkit::plugins::LikelihoodParams;

namespace {
// The likelihood with σ, p_min and the defaults horizon T = 0.2 s, v₀ = 0.05.
rmpkit::plugins::TaskLikelihood likelihood(const Eigen::MatrixXd& M, double lambda_max, const Eigen::VectorXd& d,
                                           const Eigen::VectorXd& v, double sigma = 1.0, double p_min = 0.1) {
  LikelihoodParams params;
  params.sigma = sigma;
  params.p_min = p_min;
  return rmpkit::plugins::taskLikelihood(M, lambda_max, d, v, params);
}
// g = (|d|_M − |d − T v|_M)/(T |v|_M) and the evidence e = |v|²/(|v|² + v₀²), written out for the checks.
double agreement(const Eigen::MatrixXd& M, const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
  auto norm = [&](const Eigen::VectorXd& a) { return std::sqrt(a.dot(M * a)); };
  return (norm(d) - norm(d - 0.2 * v)) / (0.2 * norm(v));
}
double evidence(const Eigen::VectorXd& v) { return v.squaredNorm() / (v.squaredNorm() + 0.05 * 0.05); }
}  // namespace

TEST_CASE("the likelihood follows Eqs. 8-10 and the prior, by hand", "[task_adaptation]") {
  // M = I, d = (1, 0), v = (1, 1): |d − 0.2 v| = |(0.8, −0.2)| = sqrt(0.68); g = (1 − sqrt(0.68)) / (0.2 sqrt(2)).
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const auto p = likelihood(I, 1.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1));
  const double g = (1 - std::sqrt(0.68)) / (0.2 * std::sqrt(2.0)), e = 2.0 / (2.0 + 0.0025);
  CHECK(p.cosine == Approx(g * e).epsilon(1e-14));
  CHECK(p.conditional == Approx(0.5 * (1 + g * e)).epsilon(1e-14));
  CHECK(p.prior == Approx(0.1 + 0.9 * std::exp(-0.5)).epsilon(1e-14));  // |d| = 1, σ = 1
  CHECK(p.likelihood == Approx(p.conditional * p.prior).epsilon(1e-14));
  // For a goal far compared to T|v|, g is the paper's cosine <v, d>/(|v||d|) (here 1/sqrt(2)).
  const auto far = likelihood(I, 1.0, Eigen::Vector2d(1e4, 0), Eigen::Vector2d(1, 1), 1e5);
  CHECK(far.cosine / e == Approx(1 / std::sqrt(2.0)).epsilon(1e-3));
  // The metric weighs the directions: M = diag(4, 1) and diag(1, 4) disagree on the same vectors.
  const Eigen::Matrix2d A = Eigen::Vector2d(4, 1).asDiagonal(), B = Eigen::Vector2d(1, 4).asDiagonal();
  const Eigen::Vector2d d(3000, 3000), v(1, 0);
  CHECK(likelihood(A, 4.0, d, v).cosine == Approx(agreement(A, d, v) * evidence(v)).epsilon(1e-9));  // cancellation in g
  CHECK(agreement(A, d, v) == Approx(4 / (2 * std::sqrt(5.0))).epsilon(1e-3));  // ≈ <v, d>_A/(|v|_A |d|_A)
  CHECK(agreement(B, d, v) == Approx(1 / std::sqrt(5.0)).epsilon(1e-3));
  CHECK(likelihood(A, 4.0, d, v, 0.5, 0.05).prior == Approx(0.05 + 0.95 * std::exp(-0.5 * (5 * 9e6 / 4.0) / 0.25)));
  // Zero norms are guarded: no desired motion gives P_cond = 1/2; at the optimum the prior is 1.
  CHECK(likelihood(I, 1.0, Eigen::Vector2d(1, 0), Eigen::Vector2d::Zero()).conditional == 0.5);
  const auto there = likelihood(I, 1.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  CHECK(there.conditional == 0.5);
  CHECK(there.prior == 1.0);
  // At the optimum any motion leads away: g = −1.
  const auto leaving = likelihood(I, 1.0, Eigen::Vector2d::Zero(), Eigen::Vector2d(0, 0.5));
  CHECK(leaving.cosine == Approx(-evidence(Eigen::Vector2d(0, 0.5))).epsilon(1e-12));
  // Pushing towards a goal 3 cm away at 0.1 m/s overshoots it within T, but still counts as towards it.
  const auto closing = likelihood(I, 1.0, Eigen::Vector2d(0.03, 0), Eigen::Vector2d(0.1, 0));
  CHECK(closing.cosine == Approx((0.03 - 0.01) / 0.02 * evidence(Eigen::Vector2d(0.1, 0))).epsilon(1e-12));
  // A slow desired motion carries little evidence: at |v| = v₀ half of it.
  CHECK(likelihood(I, 1.0, Eigen::Vector2d(5, 0), Eigen::Vector2d(0.05, 0)).cosine == Approx(0.5).epsilon(1e-12));
  // A policy whose metric is zero on the desired direction sees nothing.
  CHECK(likelihood(Eigen::Matrix2d(Eigen::Vector2d(1, 0).asDiagonal()), 1.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)).cosine == 0.0);
}

TEST_CASE("target weights: the leader gets 1, rivals follow the sharpening", "[task_adaptation]") {
  CHECK(targetWeight(Sharpening::Softmax, true, 0.2, 0.8, 0.05, 0.1, 8) == 1.0);
  CHECK(targetWeight(Sharpening::Softmax, false, 0.2, 0.7, 0.1, 0.1, 8) == Approx(std::exp(-6.0)).epsilon(1e-12));
  CHECK(targetWeight(Sharpening::Power, false, 0.4, 0.7, 0.1, 0.1, 2) == Approx(0.25).epsilon(1e-12));
  CHECK(targetWeight(Sharpening::Winner, false, 0.69, 0.7, 0.0, 0.1, 2) == 0.0);
  CHECK(targetWeight(Sharpening::Softmax, false, 0.9, 0.7, 0.1, 0.1, 2) == 1.0);  // capped at 1
}

namespace {

// The planar arm's tool in the plane (H = its x, y), two position targets left and right of it and an orientation
// target on a frame map, in a conflict group of its own (named) or found automatically (group empty).
std::string twoTargets(const std::string& adapter_params, const std::string& turn_group = "heading") {
  return "robot:\n  urdf: " + test::sourcePath("robots/planar_3link/planar_3link.urdf") + "\n  q0: [0.0, 1.2, 1.0]\n"
         "tree:\n"
         "  tool:\n    type: map/link_point\n    params: {link: tool}\n    children:\n"
         "      left: {type: rmp/position_target, mission: true, params: {goal: [0.2, 0.7, 0], m: 5, k_p: 2, k_d: 4}}\n"
         "      right: {type: rmp/position_target, mission: true, params: {goal: [0.7, 0.2, 0], m: 5, k_p: 2, k_d: 4}}\n"
         "  heading:\n    type: map/frame_orientation\n    params: {link: tool, goal_rpy: [0, 0, 2.0]}\n"
         "    children:\n      turn: {type: rmp/orientation_target, mission: true, " +
         (turn_group.empty() ? std::string() : "group: " + turn_group + ", ") + "params: {m: 0.01}}\n"
         "  calm: {type: rmp/damping, params: {eta: 2, metric: 0.1}}\n"
         "input_space: {nodes: [/tree/tool], select: [0, 1], scale: [0.5, 0.5]}\n"
         "adapter: {type: adapter/task_adaptation, params: " + adapter_params + "}\n"
         "simulation: {duration: 1.0, dt: 0.002}\n";
}

// The shared adapter loop; run() must succeed at every step.
struct Loop : test::AdapterLoop {
  explicit Loop(const std::string& yaml) : AdapterLoop(yaml, "adapt.yaml") {}
  void run(double seconds) { REQUIRE(AdapterLoop::run(seconds)); }
};

}  // namespace

TEST_CASE("the paper's 2-D example: a desired direction closer to policy 1 raises alpha_1 and lowers alpha_2",
          "[task_adaptation]") {
  // σ = 1 m reaches the other task (0.71 m away): leaving a reached task needs the new one's prior above ½.
  Loop loop(twoTargets("{rate: 4.0, sigma: 1.0}"));
  loop.u = Eigen::Vector2d(-0.2, 1.0).normalized();  // towards 'left' (up and a little left of the tool)
  loop.run(0.8);  // not yet at the goal: an operator stops pushing there
  CHECK(loop.alpha("/tree/tool/left") > 0.9);
  CHECK(loop.alpha("/tree/tool/right") < 0.1);
  loop.u = Eigen::Vector2d(1.0, -0.2).normalized();  // now towards 'right'
  loop.run(1.2);
  CHECK(loop.alpha("/tree/tool/right") > 0.9);
  CHECK(loop.alpha("/tree/tool/left") < 0.1);
  // The orientation target is alone in its group: it keeps its weight whatever the operator does.
  CHECK(loop.alpha("/tree/heading/turn") == Approx(1.0));
}

TEST_CASE("conflict groups: same coordinates of H together, others apart, and the YAML attribute overrides", "[task_adaptation]") {
  Loop loop(twoTargets("{}", ""));
  REQUIRE(loop.step());
  const auto names = loop.controller.adapterChannelNames();
  const Eigen::VectorXd values = loop.channels();
  auto channel = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[static_cast<Eigen::Index>(i)];
    FAIL("no channel " << name);
    return 0.0;
  };
  CHECK(channel("group/tree/tool/left") == channel("group/tree/tool/right"));
  // The planar arm's tool orientation moves with the tool's x, y (through B = J J_H⁺): it depends on the same
  // coordinates of H, so it joins the position targets unless the YAML names its group.
  CHECK(channel("group/tree/heading/turn") == channel("group/tree/tool/left"));
  Loop named(twoTargets("{}"));
  REQUIRE(named.step());
  const Eigen::VectorXd named_values = named.channels();
  const double left = named_values[4 * 3 + 0], turn = named_values[4 * 3 + 2];
  CHECK(left != turn);
  for (const char* name : {"P/tree/tool/left", "P_cond/tree/tool/right", "P_prior/tree/heading/turn", "group/tree/tool/left"})
    CHECK(std::find(names.begin(), names.end(), name) != names.end());
}

TEST_CASE("under u_H = 0 the dominant task keeps its weight, and at its optimum nothing turns NaN", "[task_adaptation]") {
  // alpha_min 0: the rival keeps no pull, so the arm comes to rest exactly at the optimum.
  Loop loop(twoTargets("{rate: 4.0, alpha_min: 0}"));
  loop.u = Eigen::Vector2d(1.0, -0.2).normalized();
  loop.run(0.8);  // released before the goal, as an operator does once the robot heads there
  REQUIRE(loop.alpha("/tree/tool/right") > 0.9);
  loop.u.setZero();
  for (int k = 0; k < 3000; ++k) {  // 6 s: the arm settles at 'right'
    REQUIRE(loop.step());
    REQUIRE(loop.alpha("/tree/tool/right") > 0.9);
    REQUIRE(loop.alpha("/tree/tool/left") < 0.1);
  }
  const NodeId tool = loop.id("/tree/tool");
  // At rest at the goal (the weak heading target, which the 3-joint arm cannot also meet there, holds it about a
  // millimetre off).
  CHECK((loop.data().x(tool).head<2>() - Eigen::Vector2d(0.7, 0.2)).norm() < 3e-3);
  CHECK(loop.robot.v().norm() < 5e-3);  // joint speeds below 5 mrad/s: at rest
  const auto names = loop.controller.adapterChannelNames();
  const Eigen::VectorXd values = loop.channels();
  CHECK(values.allFinite());
  CHECK(loop.controller.adapterWeights().allFinite());
}

TEST_CASE("an adaptation step allocates nothing", "[task_adaptation]") {
  Loop loop(twoTargets("{}"));
  loop.u = Eigen::Vector2d(0.3, 0.8);
  REQUIRE(loop.step());  // the first step forms the groups (in pre-sized storage)
  test::startCountingAllocations();
  for (int k = 0; k < 200; ++k) loop.step();
  CHECK(test::stopCountingAllocations() == 0);
}

TEST_CASE("the largest eigenvalue of a metric: closed forms up to 3 x 3 agree with Jacobi", "[task_adaptation]") {
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  for (int n = 1; n <= 5; ++n) {
    Eigen::MatrixXd scratch(n, n), vectors(n, n), jacobi_scratch(n, n), jacobi_vectors(n, n);
    Eigen::VectorXd values(n), jacobi_values(n);
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
      Eigen::MatrixXd M = A * A.transpose();
      if (trial % 4 == 1) M = 3.0 * Eigen::MatrixXd::Identity(n, n);                  // isotropic: all equal
      if (trial % 4 == 2) M.col(0).setZero(), M.row(0).setZero();                      // singular
      if (trial % 4 == 3) M = A.col(0) * A.col(0).transpose() + 1e-3 * Eigen::MatrixXd::Identity(n, n);  // rank 1 + δI
      if (trial % 8 == 4) M = Eigen::MatrixXd(M.diagonal().asDiagonal());                                 // diagonal, unequal
      if (trial % 8 == 6) M(n - 1, 0) = M(0, n - 1) = n > 1 ? 0.5 : M(0, 0);                              // one coupling
      jacobi_scratch = M;
      REQUIRE(symmetricEigenInPlace(jacobi_scratch, jacobi_vectors, jacobi_values) >= 0);
      const double expected = jacobi_values.maxCoeff();
      INFO("n " << n << ", trial " << trial << "\n" << M);
      CHECK(rmpkit::plugins::largestEigenvalue(M, scratch, vectors, values) ==
            Approx(expected).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("J_H⁺ w from the factor alone equals the pseudo-inverse's product, and B_k w is J_k J_H⁺ w", "[task_adaptation]") {
  Loop loop(twoTargets("{}"));
  loop.robot.setState(loop.robot.q(), Eigen::Vector3d(0.3, -0.2, 0.5));
  loop.step();
  const RmpTree& tree = *loop.experiment.tree;
  const std::vector<NodeId> nodes{loop.id("/tree/tool"), loop.id("/tree/heading")};
  InputSpaceKinematics full(tree, *loop.experiment.input_space, nodes), factor_only(tree, *loop.experiment.input_space, nodes);
  REQUIRE(full.update(loop.data()));
  REQUIRE(factor_only.updateJacobians(loop.data()));
  CHECK(factor_only.h() == full.h());
  CHECK(factor_only.hd() == full.hd());
  CHECK(factor_only.jacobian() == full.jacobian());
  const Eigen::MatrixXd pinv = full.jacobian().transpose() *
                               (full.jacobian() * full.jacobian().transpose() +
                                1e-10 * (1.0 + (full.jacobian() * full.jacobian().transpose()).diagonal().maxCoeff()) *
                                    Eigen::MatrixXd::Identity(2, 2)).inverse();
  const Eigen::Vector2d w(0.7, -0.4);
  Eigen::VectorXd scratch = w, y(3);
  factor_only.pseudoInverseTimes(scratch, y);
  CHECK(test::relativelyClose(y, pinv * w, 1e-12));
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    CHECK(&factor_only.rootJacobian(k) == &loop.data().J(nodes[k]));  // maps below the root: J_root = J, read in place
    CHECK(test::relativelyClose(factor_only.rootJacobian(k) * y, full.B(k) * w, 1e-12));
  }
}

namespace {
// The Panda at a generic state with `tree` (YAML lines at two spaces), damping, `input_space` and the adapter.
std::string pandaAdapterYaml(const std::string& tree, const std::string& input_space) {
  return "robot:\n  urdf: " + test::sourcePath("robots/panda/panda.urdf") +
         "\n  q0: [0.2, -0.5, 0.1, -2.0, 0.1, 1.6, 0.7]\n  qd0: [0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.3]\n"
         "tree:\n" + tree + "  calm: {type: rmp/damping}\ninput_space: " + input_space +
         "\nadapter: {type: adapter/task_adaptation}\nsimulation: {duration: 1.0, dt: 0.002}\n";
}
// J⁺ = Jᵀ(J Jᵀ + εI)⁻¹ with InputSpaceKinematics' ε, by a full-pivot LU: independent of its Cholesky.
Eigen::MatrixXd regularisedPseudoInverse(const Eigen::MatrixXd& J) {
  const Eigen::MatrixXd gram = J * J.transpose();
  const double epsilon = 1e-10 * (1.0 + gram.diagonal().maxCoeff());
  return J.transpose() * (gram + epsilon * Eigen::MatrixXd::Identity(J.rows(), J.rows())).fullPivLu().inverse();
}
}  // namespace

TEST_CASE("on a 6-D input manifold of the Panda, J_H⁺ w and B_k agree with an independent pseudo-inverse", "[task_adaptation]") {
  // d_H = 6 exercises every loop of the Cholesky factor and its solves (the planar case above has d_H = 2).
  Loop loop(pandaAdapterYaml(
      "  hand:\n    type: map/link_point\n    params: {link: panda_hand_tcp}\n    children:\n"
      "      reach: {type: rmp/position_target, mission: true, params: {goal: [0.4, 0.2, 0.5]}}\n"
      "  heading:\n    type: map/frame_orientation\n    params: {link: panda_hand_tcp, goal_rpy: [3.1, 0.1, 0.2]}\n"
      "    children:\n      turn: {type: rmp/orientation_target, mission: true}\n",
      "{nodes: [/tree/hand, /tree/heading], scale: [0.3, 0.3, 0.3, 0.5, 0.5, 0.5]}"));
  loop.step();
  const RmpTree& tree = *loop.experiment.tree;
  const std::vector<NodeId> nodes{loop.id("/tree/hand"), loop.id("/tree/heading")};
  InputSpaceKinematics kinematics(tree, *loop.experiment.input_space, nodes);
  REQUIRE(kinematics.update(loop.data()));
  const Eigen::MatrixXd& J = kinematics.jacobian();
  REQUIRE(J.rows() == 6);
  REQUIRE(J.cols() == 7);
  const Eigen::MatrixXd pinv = regularisedPseudoInverse(J);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd w(6), scratch(6), y(7);
    for (int i = 0; i < 6; ++i) w[i] = normal(rng);
    scratch = w;
    kinematics.pseudoInverseTimes(scratch, y);
    CHECK(test::relativelyClose(y, pinv * w, 1e-10));
    CHECK(test::relativelyClose(J * y, w, 1e-8));  // J_H has full rank here: J_H J_H⁺ = I up to the regularisation
  }
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    CHECK(&kinematics.rootJacobian(k) == &loop.data().J(nodes[k]));  // read in place
    CHECK(test::relativelyClose(kinematics.B(k), loop.data().J(nodes[k]) * pinv, 1e-10));
  }
}

TEST_CASE("an input manifold on a map below a map: the root Jacobian is the chained product", "[task_adaptation]") {
  // H on /tree/some/copy: map/identity below map/joint_subset (joints 2, 4, 6), so J_root = J_copy J_some.
  Loop loop(pandaAdapterYaml(
      "  some:\n    type: map/joint_subset\n    params: {joints: [panda_joint2, panda_joint4, panda_joint6]}\n"
      "    children:\n      copy:\n        type: map/identity\n        children:\n"
      "          hold: {type: rmp/position_target, mission: true, params: {goal: [-0.4, -1.8, 1.5]}}\n",
      "{nodes: [/tree/some/copy], scale: [0.5, 0.5, 0.5]}"));
  loop.step();
  const RmpTree& tree = *loop.experiment.tree;
  const NodeId some = loop.id("/tree/some"), copy = loop.id("/tree/some/copy");
  InputSpaceKinematics kinematics(tree, *loop.experiment.input_space, {copy, some});
  CHECK(kinematics.rootJacobian(0).isZero());  // before the first update
  REQUIRE(kinematics.update(loop.data()));
  const Eigen::MatrixXd chained = loop.data().J(copy) * loop.data().J(some);
  CHECK(kinematics.rootJacobian(0) == chained);
  CHECK(&kinematics.rootJacobian(1) == &loop.data().J(some));
  CHECK(kinematics.jacobian() == chained);
  const Eigen::MatrixXd pinv = regularisedPseudoInverse(chained);
  CHECK(test::relativelyClose(kinematics.B(0), chained * pinv, 1e-12));
  CHECK(test::relativelyClose(kinematics.B(1), loop.data().J(some) * pinv, 1e-12));
}

TEST_CASE("adapter/task_adaptation explains what it needs", "[task_adaptation]") {
  std::string no_space = twoTargets("{}");
  no_space.erase(no_space.find("input_space:"), no_space.find("adapter:") - no_space.find("input_space:"));
  try {
    loadConfigurationFromString(no_space, "adapt.yaml", "");
    FAIL("expected an error");
  } catch (const ConfigError& error) {
    CHECK_THAT(error.what(), Catch::Contains("/adapter (adapter/task_adaptation): needs the operator's input manifold H; "
                                             "add an input_space section (nodes: [...], scale: [...])"));
  }
  std::string no_mission = twoTargets("{}");
  for (std::size_t at; (at = no_mission.find("mission: true, ")) != std::string::npos;) no_mission.erase(at, 15);
  CHECK_THROWS_WITH(loadConfigurationFromString(no_mission, "adapt.yaml", ""),
                    Catch::Contains("the tree has no mission leaf; mark the task targets with 'mission: true'"));
  std::string bad = twoTargets("{sharpening: softmx}");
  CHECK_THROWS_WITH(loadConfigurationFromString(bad, "adapt.yaml", ""),
                    Catch::Contains("parameter 'sharpening' is not a known choice; got 'softmx'") &&
                        Catch::Contains("did you mean 'softmax'?"));
  // A group parameter names groups of mission leaves, each once (a misspelt one would change nothing).
  CHECK_THROWS_WITH(loadConfigurationFromString(twoTargets("{group_sigma: [headng=0.3]}"), "adapt.yaml", ""),
                    Catch::Contains("parameter 'group_sigma': names group 'headng', which no mission leaf has") &&
                        Catch::Contains("did you mean 'heading'?"));
  CHECK_THROWS_WITH(loadConfigurationFromString(twoTargets("{group_slow_speed: [arm=0.1]}"), "adapt.yaml", ""),
                    Catch::Contains("names group 'arm', which no mission leaf has") &&
                        Catch::Contains("expected one of the mission leaves' groups: 'heading'"));
  CHECK_THROWS_WITH(loadConfigurationFromString(twoTargets("{group_sigma: [heading=0.3, heading=1]}"), "adapt.yaml", ""),
                    Catch::Contains("parameter 'group_sigma': entry 'heading=1' names group 'heading' again (entry 0); "
                                    "give each group once"));
  CHECK_NOTHROW(loadConfigurationFromString(twoTargets("{group_sigma: [heading=0.3]}"), "adapt.yaml", ""));
  std::string scale = twoTargets("{}");
  scale.replace(scale.find("scale: [0.5, 0.5]"), 17, "scale: [0.5]");
  CHECK_THROWS_WITH(loadConfigurationFromString(scale, "adapt.yaml", ""),
                    Catch::Contains("input_space: 'scale' has 1 value, expected 2 (one per coordinate of H: /tree/tool[0], /tree/tool[1])"));
}

TEST_CASE("the literal cosine, the evidence forms and the zero guard by hand", "[task_adaptation]") {
  LikelihoodParams params;
  params.cosine = rmpkit::plugins::CosineForm::Literal;
  params.evidence = rmpkit::plugins::EvidenceForm::None;
  const Eigen::Matrix2d M = Eigen::Vector2d(4.0, 1.0).asDiagonal();  // anisotropic: the metric weights x
  const Eigen::VectorXd d = Eigen::Vector2d(1.0, 1.0), v = Eigen::Vector2d(1.0, -1.0);
  // ⟨v, d⟩_M / (‖v‖_M ‖d‖_M) = (4 − 1) / (√5 √5) = 0.6, with no evidence factor.
  const auto literal = rmpkit::plugins::taskLikelihood(M, 4.0, d, v, params);
  CHECK(literal.cosine == Approx(0.6).epsilon(1e-14));
  CHECK(literal.conditional == Approx(0.8).epsilon(1e-14));
  // The zero guard: at the optimum (d = 0) the literal cosine is 0, P_cond = ½ (where the horizon form gives −1).
  CHECK(rmpkit::plugins::taskLikelihood(M, 4.0, Eigen::Vector2d::Zero(), v, params).conditional == 0.5);
  params.cosine = rmpkit::plugins::CosineForm::Horizon;
  CHECK(rmpkit::plugins::taskLikelihood(M, 4.0, Eigen::Vector2d::Zero(), v, params).conditional == Approx(0.0).margin(1e-14));
  // Evidence: speed e = ‖v‖²/(‖v‖² + v₀²) in plain coordinates; metric: ‖v‖²_M / λ_max instead of ‖v‖².
  params.cosine = rmpkit::plugins::CosineForm::Literal;
  params.slow_speed = 1.0;
  const Eigen::VectorXd slow = Eigen::Vector2d(0.0, 1.0), dy = Eigen::Vector2d(0.0, 2.0);  // along y, which M weighs ¼
  params.evidence = rmpkit::plugins::EvidenceForm::Speed;
  CHECK(rmpkit::plugins::taskLikelihood(M, 4.0, dy, slow, params).cosine == Approx(1.0 / 2.0).epsilon(1e-14));
  params.evidence = rmpkit::plugins::EvidenceForm::Metric;  // ‖v‖²_M/λ = 1/4: e = 0.25/1.25
  CHECK(rmpkit::plugins::taskLikelihood(M, 4.0, dy, slow, params).cosine == Approx(0.2).epsilon(1e-14));
  // The cosine read against the way as it was seen (here: the opposite of d) while the prior reads d.
  params.evidence = rmpkit::plugins::EvidenceForm::None;
  const auto seen = rmpkit::plugins::taskLikelihood(M, 4.0, d, v, params, Eigen::Vector2d(-1.0, -1.0));
  CHECK(seen.cosine == Approx(-0.6).epsilon(1e-14));
  CHECK(seen.prior == Approx(literal.prior).epsilon(1e-15));
}

TEST_CASE("what the operator saw: a policy's way held back by the delay at any control period", "[task_adaptation]") {
  for (double dt : {0.0001, 0.002, 0.05}) {
    rmpkit::plugins::WayHistory history(1, 0.5);
    Eigen::VectorXd d(1);
    for (int k = 0; k * dt <= 3.0 + 1e-12; ++k) {
      d[0] = k * dt;  // the way equals the time it was recorded
      history.record(k * dt, d);
    }
    const double t = std::floor(3.0 / dt + 1e-9) * dt;
    INFO("dt " << dt);
    const double seen = history.seenAt(t)[0];
    CHECK(seen <= t - 0.5 + 1e-12);              // at least the delay old
    CHECK(seen >= t - 0.5 - 0.5 / 126 - dt - 1e-9);  // and no older than a row's spacing beyond it
  }
  rmpkit::plugins::WayHistory young(1, 0.5);
  young.record(0.0, Eigen::VectorXd::Constant(1, 7.0));
  young.record(0.1, Eigen::VectorXd::Constant(1, 8.0));
  CHECK(young.seenAt(0.1)[0] == 7.0);  // nothing is 0.5 s old yet: the oldest kept
}

TEST_CASE("the recursive belief: one step of Bayes' rule with the hazard towards the prior, by hand", "[task_adaptation]") {
  Loop loop(twoTargets("{recursive: true, evidence_time: 0.05, hazard: 2.0, rate: 4.0}"));
  loop.u = Eigen::Vector2d(1.0, -0.2).normalized();  // towards 'right'
  REQUIRE(loop.step());
  const auto names = loop.controller.adapterChannelNames();
  auto channel = [&](const Eigen::VectorXd& values, const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[static_cast<Eigen::Index>(i)];
    FAIL("no channel " << name);
    return 0.0;
  };
  const Eigen::VectorXd first = loop.channels();
  REQUIRE(loop.step());
  const Eigen::VectorXd second = loop.channels();
  // b' = normalise(((1 − hΔt) b + hΔt π) P_cond^(Δt/τ_e)) over the group {left, right} (the heading is apart).
  const double dt = 0.002, mix = 2.0 * dt, power = dt / 0.05;
  double unnormalised[2], total = 0.0;
  const double prior_sum = channel(second, "P_prior/tree/tool/left") + channel(second, "P_prior/tree/tool/right");
  int k = 0;
  for (const char* leaf : {"/tree/tool/left", "/tree/tool/right"}) {
    const double b = channel(first, std::string("share") + leaf);
    const double pi = channel(second, std::string("P_prior") + leaf) / prior_sum;
    unnormalised[k] = ((1.0 - mix) * b + mix * pi) * std::pow(channel(second, std::string("P_cond") + leaf), power);
    total += unnormalised[k++];
  }
  CHECK(channel(second, "share/tree/tool/left") == Approx(unnormalised[0] / total).epsilon(1e-12));
  CHECK(channel(second, "share/tree/tool/right") == Approx(unnormalised[1] / total).epsilon(1e-12));
  CHECK(channel(second, "share/tree/tool/right") > channel(first, "share/tree/tool/right"));  // the push's task gains
  // Held, the push takes the belief and then the weights to 'right'; released, the hazard never lets a belief lock.
  loop.run(1.5);
  CHECK(loop.alpha("/tree/tool/right") > 0.9);
  CHECK(loop.alpha("/tree/tool/left") < 0.1);
  CHECK(channel(loop.channels(), "share/tree/tool/left") > 1e-4);
}

namespace {
// The planar arm's tool with three targets on a line (a, b, c): a push from a towards b also points at c, behind b.
std::string threeOnALine(const std::string& adapter_params) {
  return "robot:\n  urdf: " + test::sourcePath("robots/planar_3link/planar_3link.urdf") + "\n  q0: [0.0, 1.2, 1.0]\n"
         "tree:\n"
         "  tool:\n    type: map/link_point\n    params: {link: tool}\n    children:\n"
         "      a: {type: rmp/position_target, mission: true, weight: 1.0, params: {goal: [0.5, 0.8, 0], m: 5, k_p: 2, k_d: 4}}\n"
         "      b: {type: rmp/position_target, mission: true, weight: 0.01, params: {goal: [0.7, 0.5, 0], m: 5, k_p: 2, k_d: 4}}\n"
         "      c: {type: rmp/position_target, mission: true, weight: 0.01, params: {goal: [0.9, 0.2, 0], m: 5, k_p: 2, k_d: 4}}\n"
         "  calm: {type: rmp/damping, params: {eta: 2, metric: 0.1}}\n"
         "input_space: {nodes: [/tree/tool], select: [0, 1], scale: [0.3, 0.3]}\n"
         "adapter: {type: adapter/task_adaptation, params: " + adapter_params + "}\n"
         "simulation: {duration: 1.0, dt: 0.002}\n";
}

/// The largest α of c while the operator pushes from a towards b until `late` s after the tool reached b.
double captureByC(const std::string& adapter_params, double late) {
  Loop loop(threeOnALine(adapter_params));
  loop.run(2.0);  // settle at a
  const Eigen::Vector2d b(0.7, 0.5);
  double arrived = -1.0, capture = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector2d tool = loop.data().x(loop.id("/tree/tool")).head<2>();
    if (arrived < 0.0 && (tool - b).norm() < 0.03) arrived = loop.t;
    const bool pushing = arrived < 0.0 || loop.t < arrived + late;
    loop.u = pushing ? Eigen::Vector2d(Eigen::Vector2d(0.2, -0.3).normalized()) : Eigen::Vector2d::Zero();
    REQUIRE(loop.step());
    capture = std::max(capture, loop.alpha("/tree/tool/c"));
  }
  REQUIRE(arrived > 0.0);
  return capture;
}
}  // namespace

TEST_CASE("a late release at the goal: judged against what the operator saw, it is not a wish for the task behind",
          "[task_adaptation]") {
  const std::string recursive = "recursive: true, evidence_time: 0.1, hazard: 0.5, cosine: literal, settling: false";
  // The operator lets go 0.4 s after the tool is at b, as a person reacting late does.
  const double with_delay = captureByC("{" + recursive + ", operator_delay: 0.5}", 0.4);
  const double without = captureByC("{" + recursive + "}", 0.4);
  INFO("capture by c: " << with_delay << " with the operator's delay, " << without << " without");
  CHECK(with_delay < 0.5);
  CHECK(without > with_delay);
}

TEST_CASE("the prior's second part: policies of more importance get more prior, the rest keep theirs", "[task_adaptation]") {
  auto priors = [](double importance) {
    std::string yaml = twoTargets("{importance: " + std::to_string(importance) + "}");
    yaml.replace(yaml.find("m: 5, k_p: 2"), 12, "m: 20, k_p: 2");  // 'left' four times the metric of 'right'
    Loop loop(yaml);
    REQUIRE(loop.step());
    const auto names = loop.controller.adapterChannelNames();
    const Eigen::VectorXd values = loop.channels();
    std::pair<double, double> out;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == "P_prior/tree/tool/left") out.first = values[static_cast<Eigen::Index>(i)];
      if (names[i] == "P_prior/tree/tool/right") out.second = values[static_cast<Eigen::Index>(i)];
    }
    return out;
  };
  const auto off = priors(0.0), on = priors(1.0);
  CHECK(on.first == Approx(off.first).epsilon(1e-12));          // the most important keeps its prior
  CHECK(on.second == Approx(off.second * 5.0 / 20.0).epsilon(1e-9));  // λ_max ratio 5/20, to the power κ = 1
}
