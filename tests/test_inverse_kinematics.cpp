// IkSolver: poses reached to 1e-9 inside the limits (fixed and floating bases), goals out of reach reported with
// their residual, the solution nearest the reference, determinism and the refusals by message.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>
#include <Eigen/Geometry>

#include "rmpkit/errors.hpp"
#include "rmpkit/inverse_kinematics.hpp"
#include "rmpkit/kinematics.hpp"
#include "rmpkit/lie.hpp"
#include "support/random_state.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

/// The goal of link's frame as it is at q: position and/or orientation.
FrameGoal goalAt(const RobotModel& robot, int link, const Eigen::VectorXd& q, bool position, bool orientation) {
  Kinematics kinematics(robot);
  kinematics.update(q, Eigen::VectorXd::Zero(robot.nv()));
  FrameGoal goal;
  goal.link = link;
  if (position) goal.position = kinematics.linkPose(link).t;
  if (orientation) goal.orientation = kinematics.linkPose(link).R;
  return goal;
}

/// Position and rotation error of link's frame at q from goal, measured here by forward kinematics.
std::pair<double, double> measuredErrors(const RobotModel& robot, const FrameGoal& goal, const Eigen::VectorXd& q) {
  Kinematics kinematics(robot);
  kinematics.update(q, Eigen::VectorXd::Zero(robot.nv()));
  const Pose& pose = kinematics.linkPose(goal.link);
  return {goal.position ? (pose.t - *goal.position).norm() : 0.0,
          goal.orientation ? so3Log(goal.orientation->transpose() * pose.R).norm() : 0.0};
}

bool insideLimits(const RobotModel& robot, const Eigen::VectorXd& q) {
  for (const Joint& joint : robot.joints())
    if (joint.nq == 1 && (q[joint.q_index] < joint.limits.lower || q[joint.q_index] > joint.limits.upper)) return false;
  return true;
}

}  // namespace

TEST_CASE("IkSolver reaches random Panda hand poses to 1e-9 from random starts, inside the limits", "[ik]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  const int tcp = robot->linkIndex("panda_hand_tcp");
  const IkSolver solver(*robot);
  std::mt19937 rng(7);
  const int trials = test::sampleCount(40, 6);
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd target = test::randomConfiguration(*robot, rng), start = test::randomConfiguration(*robot, rng);
    for (const auto& [position, orientation] : {std::pair{true, true}, {true, false}, {false, true}}) {
      const FrameGoal goal = goalAt(*robot, tcp, target, position, orientation);
      const IkSolution solution = solver.solve(goal, start, start);
      INFO("trial " << trial << " position " << position << " orientation " << orientation);
      REQUIRE(solution.reached);
      CHECK(insideLimits(*robot, solution.q));
      const auto [position_error, rotation_error] = measuredErrors(*robot, goal, solution.q);
      CHECK(position_error < 1e-9);
      CHECK(rotation_error < 1e-9);
      CHECK(solution.position_error == Approx(position_error).margin(1e-12));
      CHECK(solution.rotation_error == Approx(rotation_error).margin(1e-12));
    }
  }
}

TEST_CASE("IkSolver reaches poses of the free flyer's tool through its floating base", "[ik]") {
  const auto robot = test::loadRobot("free_flyer/inspection_drone.urdf");
  const int tool = robot->linkIndex("tool_tip");
  const IkSolver solver(*robot);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd target = test::randomConfiguration(*robot, rng);  // the base anywhere in a 2 m cube
    const Joint& base = robot->joints()[0];
    REQUIRE(base.type == JointType::Floating);
    const FrameGoal goal = goalAt(*robot, tool, target, true, true);
    const Eigen::VectorXd start = robot->neutralConfiguration();
    const IkSolution solution = solver.solve(goal, start, start);
    REQUIRE(solution.reached);
    const auto [position_error, rotation_error] = measuredErrors(*robot, goal, solution.q);
    CHECK(position_error < 1e-9);
    CHECK(rotation_error < 1e-9);
    CHECK(solution.q.segment<4>(base.q_index + 3).norm() == Approx(1.0).margin(1e-12));
  }
}

TEST_CASE("IkSolver reports a goal out of reach as unreachable with the residual of its closest configuration",
          "[ik]") {
  const auto robot = test::loadRobot("planar_3link/planar_3link.urdf");
  const int tool = robot->linkIndex("tool");
  const double reach = 0.5 + 0.4 + 0.3;  // the link lengths of robots/planar_3link: stretched out along the goal
  FrameGoal goal;
  goal.link = tool;
  goal.position = Eigen::Vector3d(2.0, 0.5, 0.0);
  const IkSolver solver(*robot);
  const IkSolution solution = solver.solve(goal, Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Vector3d::Zero());
  CHECK_FALSE(solution.reached);
  CHECK(solution.solutions == 0);
  CHECK(solution.position_error == Approx(goal.position->norm() - reach).margin(1e-6));
  CHECK(solution.position_error == Approx(measuredErrors(*robot, goal, solution.q).first).margin(1e-12));
  CHECK(insideLimits(*robot, solution.q));

  // In reach of the links but not of the limits: the tool at (0.2, 0) pointing along x puts joint 3 at (-0.1, 0),
  // 0.1 m from joint 1, which needs joint 2 folded to π; its limit of 2.5 rad keeps joint 3 at least 0.3 m away.
  FrameGoal folded = goal;
  folded.position = Eigen::Vector3d(0.2, 0.0, 0.0);
  folded.orientation = Eigen::Matrix3d::Identity();
  const IkSolution limited = solver.solve(folded, Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Vector3d::Zero());
  CHECK_FALSE(limited.reached);
  CHECK(limited.position_error > 1e-3);
  CHECK(limited.position_error == Approx(measuredErrors(*robot, folded, limited.q).first).margin(1e-12));
  CHECK(insideLimits(*robot, limited.q));
}

// A 3R planar arm has two configurations per tool pose (elbow up and elbow down), written here in closed form.
TEST_CASE("IkSolver picks the solution nearest the reference posture", "[ik]") {
  const auto robot = test::loadRobot("planar_3link/planar_3link.urdf");
  const int tool = robot->linkIndex("tool");
  const double l1 = 0.5, l2 = 0.4;
  const Eigen::Vector3d up(0.4, 0.9, -0.6);
  const double phi = up.sum();
  const Eigen::Vector2d wrist(l1 * std::cos(up[0]) + l2 * std::cos(up[0] + up[1]),
                              l1 * std::sin(up[0]) + l2 * std::sin(up[0] + up[1]));
  Eigen::Vector3d down;
  down[1] = -up[1];
  down[0] = std::atan2(wrist.y(), wrist.x()) - std::atan2(l2 * std::sin(down[1]), l1 + l2 * std::cos(down[1]));
  down[2] = phi - down[0] - down[1];
  REQUIRE(insideLimits(*robot, down));
  const FrameGoal goal = goalAt(*robot, tool, up, true, true);
  REQUIRE(measuredErrors(*robot, goal, down).first < 1e-12);  // the closed form is the other solution
  const IkSolver solver(*robot);
  const Eigen::Vector3d start(-1.0, 0.0, 1.0);  // neither
  for (const Eigen::Vector3d& expected : {up, down}) {
    const Eigen::Vector3d reference = expected + Eigen::Vector3d(0.3, -0.25, 0.2);
    const IkSolution solution = solver.solve(goal, start, reference);
    REQUIRE(solution.reached);
    CHECK((solution.q - expected).norm() < 1e-8);
    CHECK(solution.distance_to_reference == Approx((expected - reference).norm()).epsilon(1e-8));
    CHECK(solution.starts == 2 + solver.options().restarts);
  }
}

TEST_CASE("IkSolver gives the same solution for the same seed", "[ik]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  std::mt19937 rng(3);
  const Eigen::VectorXd target = test::randomConfiguration(*robot, rng), start = test::randomConfiguration(*robot, rng);
  const FrameGoal goal = goalAt(*robot, robot->linkIndex("panda_hand_tcp"), target, true, false);
  IkOptions options;
  options.seed = 5;
  const IkSolution first = IkSolver(*robot, options).solve(goal, start, start);
  const IkSolution second = IkSolver(*robot, options).solve(goal, start, start);
  CHECK(first.q == second.q);  // bit for bit
}

TEST_CASE("IkSolver refuses malformed goals and configurations by message", "[ik]") {
  const auto robot = test::loadRobot("planar_3link/planar_3link.urdf");
  const IkSolver solver(*robot);
  FrameGoal goal;
  goal.link = robot->linkIndex("tool");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  REQUIRE_THROWS_WITH(solver.solve(goal, q, q),
                      "inverse kinematics: the goal constrains neither a position nor an orientation");
  goal.position = Eigen::Vector3d(0.5, 0.5, 0.0);
  REQUIRE_THROWS_WITH(solver.solve(goal, Eigen::VectorXd::Zero(2), q),
                      "inverse kinematics: the start has 2 values, expected 3 finite ones (nq)");
  REQUIRE_THROWS_WITH(solver.solve(goal, q, Eigen::Vector3d(0, NAN, 0)),
                      "inverse kinematics: the reference has 3 values, expected 3 finite ones (nq)");
  goal.link = 99;
  REQUIRE_THROWS_WITH(solver.solve(goal, q, q),
                      "inverse kinematics: link index 99 is not a link of robot '" + robot->name() + "'");
}

// The descent relies on ∂r/∂v; checked here by central differences along each velocity coordinate, q ⊕ ±ε eᵢ.
TEST_CASE("IkSolver's residual Jacobian matches finite differences on fixed and floating bases", "[ik]") {
  for (const auto& [file, link] : {std::pair{"panda/panda.urdf", "panda_hand_tcp"},
                                   {"free_flyer/inspection_drone.urdf", "tool_tip"}}) {
    const auto robot = test::loadRobot(file);
    const IkSolver solver(*robot);
    Kinematics kinematics(*robot);
    std::mt19937 rng(17);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(*robot, rng);
      const FrameGoal goal = goalAt(*robot, robot->linkIndex(link), test::randomConfiguration(*robot, rng), true, true);
      Eigen::VectorXd r, r_plus, r_minus, q_plus(q.size()), q_minus(q.size());
      Eigen::MatrixXd J;
      solver.residual(goal, kinematics, q, r, &J);
      if (so3Log(goal.orientation->transpose() * kinematics.linkPose(goal.link).R).norm() > 3.0) continue;  // log's cut
      const double epsilon = 1e-6;
      Eigen::MatrixXd numeric(r.size(), robot->nv());
      for (int i = 0; i < robot->nv(); ++i) {
        const Eigen::VectorXd direction = Eigen::VectorXd::Unit(robot->nv(), i);
        robot->integrate(q, direction, epsilon, q_plus);
        robot->integrate(q, direction, -epsilon, q_minus);
        solver.residual(goal, kinematics, q_plus, r_plus, nullptr);
        solver.residual(goal, kinematics, q_minus, r_minus, nullptr);
        numeric.col(i) = (r_plus - r_minus) / (2 * epsilon);
      }
      INFO(file << " trial " << trial);
      CHECK(test::relativelyClose(J, numeric, 1e-6));
    }
  }
}
