#include "rmpkit/kinematics.hpp"

namespace rmpkit {
namespace {

/// A one-coordinate joint's position: its coordinate, or m q_master + offset for a mimic joint (rad or m).
double jointPosition(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& q) {
  return joint.isMimic() ? joint.mimic_multiplier * q[joint.q_index] + joint.mimic_offset : q[joint.q_index];
}

/// A one-coordinate joint's rate: its velocity coordinate, times m for a mimic joint (rad/s or m/s).
double jointRate(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& v) {
  return joint.rateScale() * v[joint.v_index];
}

}  // namespace

Kinematics::Kinematics(const RobotModel& model)
    : model_(&model),
      q_(model.neutralConfiguration()),
      v_(Eigen::VectorXd::Zero(model.nv())),
      pose_(model.links().size()),
      omega_(model.links().size(), Eigen::Vector3d::Zero()),
      vel_(model.links().size(), Eigen::Vector3d::Zero()),
      alpha_(model.links().size(), Eigen::Vector3d::Zero()),
      acc_(model.links().size(), Eigen::Vector3d::Zero()),
      axis_(model.joints().size(), Eigen::Vector3d::Zero()) {
  update(q_, v_);
}

void Kinematics::update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  q_ = q;
  v_ = v;
  const auto& joints = model_->joints();
  pose_[0] = model_->rootPose();
  omega_[0].setZero();
  vel_[0].setZero();
  alpha_[0].setZero();
  acc_[0].setZero();
  // Joints are stored parents first, so one forward sweep suffices.
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const int P = joint.parent_link, C = joint.child_link;
    const Pose frame = pose_[P] * joint.origin;  // joint frame at q = 0
    const Eigen::Vector3d& wP = omega_[P];
    Eigen::Vector3d& wC = omega_[C];
    switch (joint.type) {
      case JointType::Fixed:
        pose_[C] = frame;
        wC = wP;
        alpha_[C] = alpha_[P];
        break;
      case JointType::Revolute:
      case JointType::Continuous: {
        const double angle = jointPosition(joint, q), rate = jointRate(joint, v);
        pose_[C].R = frame.R * Eigen::AngleAxisd(angle, joint.axis).toRotationMatrix();
        pose_[C].t = frame.t;
        axis_[j] = frame.R * joint.axis;
        wC = wP + axis_[j] * rate;
        alpha_[C] = alpha_[P] + wP.cross(axis_[j] * rate);
        break;
      }
      case JointType::Prismatic:
        axis_[j] = frame.R * joint.axis;
        pose_[C].R = frame.R;
        pose_[C].t = frame.t + axis_[j] * jointPosition(joint, q);
        wC = wP;
        alpha_[C] = alpha_[P];
        break;
      case JointType::Floating: {
        const int i = joint.q_index;
        const Eigen::Quaterniond rotation = Eigen::Quaterniond(q[i + 3], q[i + 4], q[i + 5], q[i + 6]).normalized();
        pose_[C] = frame * Pose{rotation.toRotationMatrix(), Eigen::Vector3d(q[i], q[i + 1], q[i + 2])};
        const Eigen::Vector3d w_rel = pose_[C].R * v.segment<3>(joint.v_index + 3);
        wC = wP + w_rel;
        alpha_[C] = alpha_[P] + wP.cross(w_rel);
        break;
      }
    }
    // Origin velocity and bias acceleration: rigid transport from the parent origin, plus the joint's own terms.
    const Eigen::Vector3d r = pose_[C].t - pose_[P].t;
    const Eigen::Vector3d wP_x_r = wP.cross(r);
    vel_[C] = vel_[P] + wP_x_r;
    acc_[C] = acc_[P] + alpha_[P].cross(r) + wP.cross(wP_x_r);
    if (joint.type == JointType::Prismatic) {
      const Eigen::Vector3d slide = axis_[j] * jointRate(joint, v);
      vel_[C] += slide;
      acc_[C] += 2.0 * wP.cross(slide);  // Coriolis term of a slide on a rotating parent
    } else if (joint.type == JointType::Floating) {
      const Eigen::Vector3d u = pose_[C].R * v.segment<3>(joint.v_index);
      vel_[C] += u;
      acc_[C] += wP.cross(u) + wC.cross(u);
    }
  }
}

Eigen::Vector3d Kinematics::pointPosition(int link, const Eigen::Vector3d& offset) const {
  return pose_[link].transformPoint(offset);
}

namespace {
/// Sets a 3 x n block to zero column by column (Eigen's setZero() on a strided dynamic Ref is an out-of-line loop
/// that costs as much as the Jacobian's columns themselves on a 7-DoF arm).
void zeroThreeRows(Eigen::Ref<Eigen::MatrixXd>& J) {
  double* column = J.data();
  for (Eigen::Index c = 0; c < J.cols(); ++c, column += J.outerStride()) column[0] = column[1] = column[2] = 0.0;
}
}  // namespace

void Kinematics::pointJacobian(int link, const Eigen::Vector3d& offset, Eigen::Ref<Eigen::MatrixXd> J) const {
  if (J.rows() == 3)
    zeroThreeRows(J);
  else
    J.setZero();
  const Eigen::Vector3d p = pointPosition(link, offset);
  const auto& joints = model_->joints();
  for (int j : model_->links()[link].support_joints) {
    const Joint& joint = joints[j];
    const int c = joint.v_index;
    switch (joint.type) {
      case JointType::Revolute:
      case JointType::Continuous:  // += : a mimic joint adds m times its column to its master's
        J.col(c) += joint.rateScale() * axis_[j].cross(p - pose_[joint.child_link].t);
        break;
      case JointType::Prismatic:
        J.col(c) += joint.rateScale() * axis_[j];
        break;
      case JointType::Floating: {
        const Pose& child = pose_[joint.child_link];
        const Eigen::Vector3d r = p - child.t;
        J.middleCols<3>(c) = child.R;
        for (int k = 0; k < 3; ++k) J.col(c + 3 + k) = child.R.col(k).cross(r);
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
}

void Kinematics::frameJacobian(int link, const Eigen::Vector3d& offset, Eigen::Ref<Eigen::MatrixXd> J) const {
  pointJacobian(link, offset, J.topRows<3>());
  angularJacobian(link, J.bottomRows<3>());
}

void Kinematics::angularJacobian(int link, Eigen::Ref<Eigen::MatrixXd> J) const {
  J.setZero();
  const auto& joints = model_->joints();
  for (int j : model_->links()[link].support_joints) {
    const Joint& joint = joints[j];
    const int c = joint.v_index;
    if (joint.type == JointType::Revolute || joint.type == JointType::Continuous) {
      J.col(c) += joint.rateScale() * axis_[j];
    } else if (joint.type == JointType::Floating) {
      J.middleCols<3>(c + 3) = pose_[joint.child_link].R;
    }
  }
}

Eigen::Vector3d Kinematics::pointJdotV(int link, const Eigen::Vector3d& offset) const {
  const Eigen::Vector3d r = pose_[link].R * offset;
  return acc_[link] + alpha_[link].cross(r) + omega_[link].cross(omega_[link].cross(r));
}

Eigen::Matrix<double, 6, 1> Kinematics::frameJdotV(int link, const Eigen::Vector3d& offset) const {
  Eigen::Matrix<double, 6, 1> result;
  result.head<3>() = pointJdotV(link, offset);
  result.tail<3>() = alpha_[link];
  return result;
}

Eigen::Vector3d Kinematics::pointVelocity(int link, const Eigen::Vector3d& offset) const {
  const Eigen::Vector3d r = pose_[link].R * offset;
  return vel_[link] + omega_[link].cross(r);
}

}  // namespace rmpkit
