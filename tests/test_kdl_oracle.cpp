// Forward kinematics, Jacobians and J̇q̇ of serial arms against orocos KDL, an independent implementation, and the
// inverse kinematics' answers checked by KDL's forward kinematics.
#include <random>

#include <catch2/catch.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include "rmpkit/inverse_kinematics.hpp"
#include "rmpkit/kinematics.hpp"
#include "rmpkit/lie.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

KDL::Frame toKdl(const urdf::Pose& pose) {
  return KDL::Frame(KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

// The segment of a link: its parent joint (axis through the joint origin, in the parent frame) and the origin.
void addChildren(const urdf::LinkConstSharedPtr& link, KDL::Tree& tree) {
  for (const auto& child : link->child_links) {
    const auto& joint = child->parent_joint;
    const KDL::Frame origin = toKdl(joint->parent_to_joint_origin_transform);
    const KDL::Vector axis(joint->axis.x, joint->axis.y, joint->axis.z);
    KDL::Joint kdl_joint(joint->name, KDL::Joint::Fixed);
    if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS)
      kdl_joint = KDL::Joint(joint->name, origin.p, origin.M * axis, KDL::Joint::RotAxis);
    else if (joint->type == urdf::Joint::PRISMATIC)
      kdl_joint = KDL::Joint(joint->name, origin.p, origin.M * axis, KDL::Joint::TransAxis);
    tree.addSegment(KDL::Segment(child->name, kdl_joint, origin), link->name);
    addChildren(child, tree);
  }
}

KDL::Chain kdlChain(const std::string& urdf_path, const std::string& tip) {
  const auto model = urdf::parseURDFFile(urdf_path);
  REQUIRE(model);
  KDL::Tree tree(model->getRoot()->name);
  addChildren(model->getRoot(), tree);
  KDL::Chain chain;
  REQUIRE(tree.getChain(model->getRoot()->name, tip, chain));
  return chain;
}

void compareWithKdl(const std::string& robot_file, const std::string& tip, unsigned seed) {
  const std::string path = test::sourcePath("robots/" + robot_file);
  const RobotModel model = RobotModel::fromUrdfFile(path);
  const KDL::Chain chain = kdlChain(path, tip);
  // Serial arms: the chain's joints are the first velocity coordinates of the model.
  const int nj = static_cast<int>(chain.getNrOfJoints());
  REQUIRE(nj <= model.nv());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jacobian_solver(chain);
  KDL::ChainJntToJacDotSolver jdot_solver(chain);
  jdot_solver.setHybridRepresentation();
  const int link = model.linkIndex(tip);
  Kinematics kinematics(model);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    const Eigen::VectorXd v = test::randomVelocity(model, rng, 2.0);
    kinematics.update(q, v);
    KDL::JntArray q_kdl(nj);
    q_kdl.data = q.head(nj);
    KDL::JntArrayVel qv_kdl(nj);
    qv_kdl.q.data = q.head(nj);
    qv_kdl.qdot.data = v.head(nj);
    KDL::Frame frame;
    REQUIRE(fk.JntToCart(q_kdl, frame) >= 0);
    KDL::Jacobian J_kdl(nj);
    REQUIRE(jacobian_solver.JntToJac(q_kdl, J_kdl) >= 0);
    KDL::Twist jdot_kdl;
    REQUIRE(jdot_solver.JntToJacDot(qv_kdl, jdot_kdl) >= 0);

    const Pose& pose = kinematics.linkPose(link);
    Eigen::Matrix3d R_kdl;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R_kdl(r, c) = frame.M(r, c);
    INFO(robot_file << " trial " << trial);
    CHECK((pose.t - Eigen::Vector3d(frame.p.x(), frame.p.y(), frame.p.z())).norm() < 1e-12);
    CHECK((pose.R - R_kdl).norm() < 1e-12);
    Eigen::MatrixXd J(6, model.nv());
    kinematics.frameJacobian(link, Eigen::Vector3d::Zero(), J);
    CHECK((J.leftCols(nj) - J_kdl.data).norm() < 1e-12);
    CHECK(J.rightCols(model.nv() - nj).isZero(0.0));
    Eigen::Matrix<double, 6, 1> jdot_expected;
    jdot_expected << jdot_kdl.vel.x(), jdot_kdl.vel.y(), jdot_kdl.vel.z(), jdot_kdl.rot.x(), jdot_kdl.rot.y(),
        jdot_kdl.rot.z();
    CHECK((kinematics.frameJdotV(link, Eigen::Vector3d::Zero()) - jdot_expected).norm() <
          1e-10 * std::max(1.0, jdot_expected.norm()));
  }
}

}  // namespace

TEST_CASE("Panda kinematics agree with orocos KDL", "[kinematics][kdl]") {
  compareWithKdl("panda/panda.urdf", "panda_hand_tcp", 21);
  compareWithKdl("panda/panda.urdf", "panda_link4", 22);
}

TEST_CASE("planar arm kinematics agree with orocos KDL", "[kinematics][kdl]") {
  compareWithKdl("planar_3link/planar_3link.urdf", "tool", 23);
}

// The goal pose and the check of the answer both come from KDL's forward kinematics, not from rmpkit's.
TEST_CASE("IkSolver's Panda solutions put KDL's hand on the goal pose to 1e-9", "[ik][kdl]") {
  const std::string path = test::sourcePath("robots/panda/panda.urdf");
  const RobotModel model = RobotModel::fromUrdfFile(path);
  const KDL::Chain chain = kdlChain(path, "panda_hand_tcp");
  const int nj = static_cast<int>(chain.getNrOfJoints());
  KDL::ChainFkSolverPos_recursive fk(chain);
  const auto kdlPose = [&](const Eigen::VectorXd& q) {
    KDL::JntArray q_kdl(nj);
    q_kdl.data = q.head(nj);
    KDL::Frame frame;
    REQUIRE(fk.JntToCart(q_kdl, frame) >= 0);
    Pose pose;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) pose.R(r, c) = frame.M(r, c);
    pose.t = Eigen::Vector3d(frame.p.x(), frame.p.y(), frame.p.z());
    return pose;
  };
  const IkSolver solver(model);
  std::mt19937 rng(24);
  for (int trial = 0; trial < test::sampleCount(10, 3); ++trial) {
    const Eigen::VectorXd target = test::randomConfiguration(model, rng), start = test::randomConfiguration(model, rng);
    const Pose goal_pose = kdlPose(target);
    const FrameGoal goal{model.linkIndex("panda_hand_tcp"), Eigen::Vector3d::Zero(), goal_pose.t, goal_pose.R};
    const IkSolution solution = solver.solve(goal, start, start);
    INFO("trial " << trial);
    REQUIRE(solution.reached);
    const Pose reached = kdlPose(solution.q);
    CHECK((reached.t - goal_pose.t).norm() < 1e-9);
    CHECK(so3Log(goal_pose.R.transpose() * reached.R).norm() < 1e-9);
  }
}
