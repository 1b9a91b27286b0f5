// Levenberg–Marquardt IK with projected box limits and seeded restarts (inverse_kinematics.hpp).
#include "rmpkit/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "rmpkit/errors.hpp"
#include "rmpkit/lie.hpp"

namespace rmpkit {

namespace {

constexpr double kAtLimit = 1e-12;     // rad or m: a coordinate this close to a limit is on it
constexpr double kMinDamping = 1e-9;   // λ never falls below this (relative), so A stays positive definite
constexpr double kMaxDamping = 1e8;    // λ above this: no step lowers the cost any more (a local minimum)

Eigen::Matrix3d floatingRotation(const Eigen::VectorXd& q, int q_index) {
  return Eigen::Quaterniond(q[q_index + 3], q[q_index + 4], q[q_index + 5], q[q_index + 6]).normalized()
      .toRotationMatrix();
}

}  // namespace

double configurationDistance(const RobotModel& robot, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double squared = 0.0;
  for (const Joint& joint : robot.joints()) {
    if (joint.nq == 1) {
      squared += (a[joint.q_index] - b[joint.q_index]) * (a[joint.q_index] - b[joint.q_index]);
    } else if (joint.type == JointType::Floating) {
      squared += (a.segment<3>(joint.q_index) - b.segment<3>(joint.q_index)).squaredNorm();
      squared += so3Log(floatingRotation(a, joint.q_index).transpose() * floatingRotation(b, joint.q_index))
                     .squaredNorm();
    }
  }
  return std::sqrt(squared);
}

IkSolver::IkSolver(const RobotModel& robot, IkOptions options) : robot_(&robot), options_(options) {
  const double margin = std::max(0.0, options.limit_margin);
  for (const Joint& joint : robot.joints())
    if (joint.nv == 1 && (std::isfinite(joint.limits.lower) || std::isfinite(joint.limits.upper))) {
      Bound bound{joint.q_index, joint.v_index, joint.limits.lower + margin, joint.limits.upper - margin};
      if (bound.lower > bound.upper) bound.lower = bound.upper = 0.5 * (joint.limits.lower + joint.limits.upper);
      bounds_.push_back(bound);
    }
}

void IkSolver::checkGoal(const FrameGoal& goal) const {
  if (goal.link < 0 || goal.link >= static_cast<int>(robot_->links().size()))
    throw Error("inverse kinematics: link index " + std::to_string(goal.link) + " is not a link of robot '" +
                robot_->name() + "'");
  if (!goal.position && !goal.orientation)
    throw Error("inverse kinematics: the goal constrains neither a position nor an orientation");
}

void IkSolver::checkConfiguration(const Eigen::VectorXd& q, const char* what) const {
  if (q.size() != robot_->nq() || !q.allFinite())
    throw Error(std::string("inverse kinematics: the ") + what + " has " + std::to_string(q.size()) +
                " values, expected " + std::to_string(robot_->nq()) + " finite ones (nq)");
}

void IkSolver::validate(const FrameGoal& goal, const Eigen::VectorXd& start, const Eigen::VectorXd& reference) const {
  checkGoal(goal);
  checkConfiguration(start, "start");
  checkConfiguration(reference, "reference");
}

Eigen::VectorXd IkSolver::project(const Eigen::VectorXd& q) const {
  Eigen::VectorXd projected = q;
  for (const Bound& bound : bounds_)
    projected[bound.q_index] = std::clamp(projected[bound.q_index], bound.lower, bound.upper);
  return projected;
}

// r = [p − p*; s·log(R*ᵀR)] over the constrained parts; J = ∂r/∂v with ė = J_r⁻¹(e) Rᵀ J_ω v. Returns ½‖r‖².
double IkSolver::residual(const FrameGoal& goal, Kinematics& kinematics, const Eigen::VectorXd& q,
                          Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
  const int nv = robot_->nv();
  kinematics.update(q, Eigen::VectorXd::Zero(nv));
  const int rows = (goal.position ? 3 : 0) + (goal.orientation ? 3 : 0);
  r.resize(rows);
  if (J) J->resize(rows, nv);
  int row = 0;
  if (goal.position) {
    r.head<3>() = kinematics.pointPosition(goal.link, goal.offset) - *goal.position;
    if (J) kinematics.pointJacobian(goal.link, goal.offset, J->topRows(3));
    row = 3;
  }
  if (goal.orientation) {
    const Eigen::Matrix3d& R = kinematics.linkPose(goal.link).R;
    const Eigen::Vector3d error = so3Log(goal.orientation->transpose() * R);
    r.segment<3>(row) = options_.rotation_scale * error;
    if (J) {
      Eigen::MatrixXd angular(3, nv);
      kinematics.angularJacobian(goal.link, angular);
      J->middleRows(row, 3) = options_.rotation_scale * so3RightJacobianInverse(error) * R.transpose() * angular;
    }
  }
  return 0.5 * r.squaredNorm();
}

// The damped Gauss–Newton step (JᵀJ + λ diag(JᵀJ)) Δ = −Jᵀr, with the coordinates on a limit that the step would
// push outwards held at 0 (an active set, grown until no held coordinate is left that wants out).
Eigen::VectorXd IkSolver::step(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::VectorXd& q,
                               double damping) const {
  const int nv = static_cast<int>(J.cols());
  Eigen::VectorXd held = Eigen::VectorXd::Zero(nv);  // 1: held at its limit
  Eigen::VectorXd dv(nv);
  for (int pass = 0; pass <= nv; ++pass) {
    Eigen::MatrixXd free_J = J;
    for (int i = 0; i < nv; ++i)
      if (held[i] != 0.0) free_J.col(i).setZero();
    Eigen::MatrixXd A = free_J.transpose() * free_J;
    for (int i = 0; i < nv; ++i) A(i, i) += damping * std::max(A(i, i), 1e-6);
    dv = -A.ldlt().solve(free_J.transpose() * r);
    bool grown = false;
    for (const Bound& bound : bounds_) {
      const double value = q[bound.q_index], change = dv[bound.v_index];
      const bool outwards = (value <= bound.lower + kAtLimit && change < 0) ||
                            (value >= bound.upper - kAtLimit && change > 0);
      if (outwards && held[bound.v_index] == 0.0) held[bound.v_index] = 1.0, grown = true;
    }
    if (!grown) break;
  }
  return dv;
}

IkSolution IkSolver::descend(const FrameGoal& goal, const Eigen::VectorXd& start) const {
  checkGoal(goal);
  checkConfiguration(start, "start");
  Kinematics kinematics(*robot_);
  Eigen::VectorXd q = project(start), r, trial_r, trial_q(q.size());
  Eigen::MatrixXd J;
  double cost = residual(goal, kinematics, q, r, &J);
  double damping = options_.initial_damping;
  const double tolerance2 = 0.5 * options_.tolerance * options_.tolerance * std::min(1.0, options_.rotation_scale) *
                            std::min(1.0, options_.rotation_scale);
  for (int iteration = 0; iteration < options_.max_iterations && cost > tolerance2 && damping < kMaxDamping;) {
    const Eigen::VectorXd dv = step(J, r, q, damping);
    robot_->integrate(q, dv, 1.0, trial_q);
    trial_q = project(trial_q);
    const double trial_cost = residual(goal, kinematics, trial_q, trial_r, nullptr);
    if (trial_cost < cost) {
      q = trial_q;
      cost = residual(goal, kinematics, q, r, &J);
      damping = std::max(damping / 3.0, kMinDamping);
      ++iteration;
    } else {
      damping *= 4.0;
    }
  }
  return measure(goal, kinematics, q);
}

IkSolution IkSolver::measure(const FrameGoal& goal, Kinematics& kinematics, const Eigen::VectorXd& q) const {
  Eigen::VectorXd r;
  residual(goal, kinematics, q, r, nullptr);
  IkSolution solution;
  solution.q = q;
  solution.starts = 1;
  solution.position_error = goal.position ? r.head<3>().norm() : 0.0;
  solution.rotation_error = goal.orientation ? r.tail<3>().norm() / options_.rotation_scale : 0.0;
  solution.reached = solution.position_error <= options_.tolerance && solution.rotation_error <= options_.tolerance;
  solution.solutions = solution.reached ? 1 : 0;
  return solution;
}

// Inside the bounds; an unbounded side of a joint within π of the reference; a floating base as the reference.
Eigen::VectorXd IkSolver::randomStart(const Eigen::VectorXd& reference, std::mt19937_64& random) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q = reference;
  for (const Joint& joint : robot_->joints())
    if (joint.nq == 1) q[joint.q_index] += M_PI * (2.0 * unit(random) - 1.0);
  for (const Bound& bound : bounds_) {
    const double low = std::isfinite(bound.lower) ? bound.lower : reference[bound.q_index] - M_PI;
    const double high = std::isfinite(bound.upper) ? bound.upper : reference[bound.q_index] + M_PI;
    q[bound.q_index] = low + (high - low) * unit(random);
  }
  return q;
}

IkSolution IkSolver::solve(const FrameGoal& goal, const Eigen::VectorXd& start,
                           const Eigen::VectorXd& reference) const {
  validate(goal, start, reference);
  std::mt19937_64 random(options_.seed);
  IkSolution best;
  int solutions = 0, descents = 0;
  double best_residual = std::numeric_limits<double>::infinity();
  const int starts = 2 + std::max(0, options_.restarts);
  for (int k = 0; k < starts; ++k) {
    if (k == 1 && start == reference) continue;  // the same descent again
    Eigen::VectorXd from = k == 0 ? start : reference;
    if (k >= 2) from = randomStart(reference, random);
    IkSolution candidate = descend(goal, from);
    ++descents;
    candidate.distance_to_reference = configurationDistance(*robot_, candidate.q, reference);
    solutions += candidate.solutions;
    const double candidate_residual = candidate.position_error + options_.rotation_scale * candidate.rotation_error;
    const bool better = candidate.reached
                            ? (!best.reached || candidate.distance_to_reference < best.distance_to_reference)
                            : (!best.reached && candidate_residual < best_residual);
    if (k == 0 || better) {
      best = candidate;
      if (!candidate.reached) best_residual = candidate_residual;
    }
  }
  best.starts = descents;
  best.solutions = solutions;
  return best;
}

}  // namespace rmpkit
