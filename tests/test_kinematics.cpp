// Point and frame Jacobians and J̇v of every link of every robot, against central finite differences.
#include <random>

#include <catch2/catch.hpp>

#include "rmpkit/kinematics.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

constexpr double kStep = 1e-6;       // finite-difference step (rad, m)
constexpr double kTolerance = 1e-6;  // relative

struct Sample {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
  Eigen::MatrixXd J;  // 6 x nv
};

Sample sampleAt(const RobotModel& model, const Eigen::VectorXd& q, int link, const Eigen::Vector3d& offset) {
  Kinematics kinematics(model);
  kinematics.update(q, Eigen::VectorXd::Zero(model.nv()));
  Sample sample{kinematics.pointPosition(link, offset), kinematics.linkPose(link).R,
                Eigen::MatrixXd(6, model.nv())};
  kinematics.frameJacobian(link, offset, sample.J);
  return sample;
}

Eigen::VectorXd moved(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt) {
  Eigen::VectorXd out = q;
  model.integrate(q, v, dt, out);
  return out;
}

void checkRobot(const RobotModel& model, int states, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-0.3, 0.3);
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    const Eigen::VectorXd v = test::randomVelocity(model, rng, 1.5);
    Kinematics kinematics(model);
    kinematics.update(q, v);
    for (int link = 0; link < static_cast<int>(model.links().size()); ++link) {
      const Eigen::Vector3d offset(unit(rng), unit(rng), unit(rng));
      INFO("robot " << model.name() << ", state " << s << ", link " << model.links()[link].name);
      Eigen::MatrixXd J(6, model.nv());
      kinematics.frameJacobian(link, offset, J);
      Eigen::MatrixXd J_point(3, model.nv());
      kinematics.pointJacobian(link, offset, J_point);
      CHECK(J_point == J.topRows(3));

      // Columns: move along each velocity coordinate and differentiate position and rotation.
      Eigen::MatrixXd numeric(6, model.nv());
      for (int k = 0; k < model.nv(); ++k) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), k);
        const Sample plus = sampleAt(model, moved(model, q, e, kStep), link, offset);
        const Sample minus = sampleAt(model, moved(model, q, e, -kStep), link, offset);
        numeric.block(0, k, 3, 1) = (plus.position - minus.position) / (2 * kStep);
        numeric.block(3, k, 3, 1) = so3Log(plus.rotation * minus.rotation.transpose()) / (2 * kStep);
      }
      CHECK(test::relativelyClose(J, numeric, kTolerance));

      // Velocity of the point is J v; J̇v is the derivative of J v along the flow with v held constant.
      CHECK(test::relativelyClose(kinematics.pointVelocity(link, offset), J.topRows(3) * v, 1e-12));
      CHECK(test::relativelyClose(kinematics.angularVelocity(link), J.bottomRows(3) * v, 1e-12));
      const Sample plus = sampleAt(model, moved(model, q, v, kStep), link, offset);
      const Sample minus = sampleAt(model, moved(model, q, v, -kStep), link, offset);
      const Eigen::VectorXd jdot_numeric = (plus.J * v - minus.J * v) / (2 * kStep);
      const Eigen::Matrix<double, 6, 1> jdot = kinematics.frameJdotV(link, offset);
      CHECK(test::relativelyClose(jdot, jdot_numeric, kTolerance));
      CHECK(kinematics.pointJdotV(link, offset) == jdot.head<3>());
    }
  }
}

}  // namespace

TEST_CASE("kinematics of the planar 3-link arm against finite differences", "[kinematics]") {
  checkRobot(*test::loadRobot("planar_3link/planar_3link.urdf"), 10, 11);
}

TEST_CASE("kinematics of the Panda against finite differences", "[kinematics]") {
  checkRobot(*test::loadRobot("panda/panda.urdf"), 10, 12);
}

TEST_CASE("kinematics of the free-flying robot against finite differences", "[kinematics][floating]") {
  checkRobot(*test::loadRobot("free_flyer/inspection_drone.urdf"), 10, 13);
}

TEST_CASE("kinematics with every joint type, a mid-chain floating joint and tilted axes", "[kinematics]") {
  const RobotModel model = RobotModel::fromUrdfString(test::allJointTypesUrdf(), "all_joint_types.urdf");
  CHECK(model.nq() == 1 + 1 + 1 + 7 + 1 + 1);
  CHECK(model.nv() == 1 + 1 + 1 + 6 + 1 + 1);
  checkRobot(model, 10, 14);
}

TEST_CASE("a fixed-base robot placed by root_pose moves rigidly with it", "[kinematics]") {
  RobotLoadOptions options;
  options.root_pose.R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.3, -0.2, 1).normalized()).toRotationMatrix();
  options.root_pose.t = Eigen::Vector3d(1.0, -2.0, 0.5);
  const auto placed = test::loadRobot("panda/panda.urdf", options);
  const auto origin = test::loadRobot("panda/panda.urdf");
  std::mt19937 rng(15);
  const Eigen::VectorXd q = test::randomConfiguration(*origin, rng);
  const Eigen::VectorXd v = test::randomVelocity(*origin, rng);
  Kinematics a(*placed), b(*origin);
  a.update(q, v);
  b.update(q, v);
  const int tcp = origin->linkIndex("panda_hand_tcp");
  CHECK((a.linkPose(tcp).t - options.root_pose.transformPoint(b.linkPose(tcp).t)).norm() < 1e-12);
  CHECK((a.frameJdotV(tcp, Eigen::Vector3d::Zero()).head<3>() -
         options.root_pose.R * b.frameJdotV(tcp, Eigen::Vector3d::Zero()).head<3>()).norm() < 1e-12);
  checkRobot(*placed, 3, 16);
}

TEST_CASE("the floating-base option turns a fixed-base URDF into a free-flying robot", "[kinematics][floating]") {
  RobotLoadOptions options;
  options.floating_base = true;
  const auto model = test::loadRobot("planar_3link/planar_3link.urdf", options);
  CHECK(model->nq() == 7 + 3);
  CHECK(model->nv() == 6 + 3);
  CHECK(model->joints()[0].type == JointType::Floating);
  CHECK(model->configurationNames()[3] == "floating_base/qw");
  checkRobot(*model, 5, 17);
}

TEST_CASE("kinematics with mimic joints against finite differences", "[kinematics][mimic]") {
  const RobotModel chain = RobotModel::fromUrdfFile(test::sourcePath("tests/robots/mimic_chain.urdf"));
  checkRobot(chain, 10, 15);
  checkRobot(*test::loadRobot("mimic_gripper/mimic_gripper.urdf"), 10, 16);
}
