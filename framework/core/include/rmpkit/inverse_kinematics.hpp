// Inverse kinematics of one frame on rmpkit's own kinematics (fixed and floating bases): Levenberg–Marquardt on
// the pose residual, the bounded joints kept inside their limits by projection with an active set, restarts from
// seeded random configurations, and of the solutions found the one nearest a reference posture.
//
//   IkSolver solver(robot, IkOptions{});
//   FrameGoal goal{robot.linkIndex("panda_hand_tcp"), Eigen::Vector3d::Zero(), position, orientation};
//   IkSolution best = solver.solve(goal, q_start, q_reference);   // allocates: set-up or a worker thread only
#pragma once

#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/kinematics.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// What one frame should reach: a point fixed on a link at a world position, the link's frame at a world
/// orientation, or both (at least one of them).
struct FrameGoal {
  int link = -1;                                          ///< link index in the RobotModel
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();       ///< the constrained point in the link's frame (m)
  std::optional<Eigen::Vector3d> position;                ///< world position of that point (m), or free
  std::optional<Eigen::Matrix3d> orientation;             ///< world orientation of the link's frame, or free
};

/// Settings of the solver; the defaults reach the Panda's hand poses to 1e-10 in a few milliseconds.
struct IkOptions {
  int restarts = 24;              ///< seeded random starts tried after the given start and the reference
  int max_iterations = 100;       ///< Levenberg–Marquardt iterations per start
  double tolerance = 1e-10;       ///< reached: position error (m) and rotation error (rad) both at most this
  double rotation_scale = 0.3;    ///< m per rad: weight of the rotation residual against the position residual
  double initial_damping = 1e-3;  ///< λ of the first step, relative to the diagonal of JᵀJ (Marquardt scaling)
  double limit_margin = 0.0;      ///< rad or m: solutions kept this far inside each bounded joint's limits
  unsigned long long seed = 0;    ///< seed of the random starts: the same seed gives the same solution
};

/// One answer of the solver: the configuration and how far its frame is from the goal there.
struct IkSolution {
  bool reached = false;                 ///< both errors at most IkOptions::tolerance
  Eigen::VectorXd q;                    ///< configuration (nq), inside the joint limits
  double position_error = 0.0;          ///< ‖p(q) − p*‖ (m); 0 if the position is free
  double rotation_error = 0.0;          ///< ‖log(R*ᵀ R(q))‖ (rad); 0 if the orientation is free
  double distance_to_reference = 0.0;   ///< configurationDistance(q, reference) (rad or m)
  int starts = 0;                       ///< descents run
  int solutions = 0;                    ///< descents that reached the goal
};

/// Distance between two configurations: √(Σ Δq² over 1-DoF joints + ‖Δt‖² + ‖log(R_aᵀR_b)‖² per floating joint).
double configurationDistance(const RobotModel& robot, const Eigen::VectorXd& a, const Eigen::VectorXd& b);

/// Damped least squares (Levenberg–Marquardt) IK with box limits; the robot must outlive it. Not real-time: it
/// allocates, so it runs when a tree is built or on a worker thread (AsyncIkSolver), never in a control step.
class IkSolver {
 public:
  /// Solver for robot; options as above.
  explicit IkSolver(const RobotModel& robot, IkOptions options = {});

  /// Descends from start, from reference and from options.restarts seeded samples inside the limits; returns the
  /// reached solution nearest reference, or, if none reached the goal, the one with the smallest residual.
  /// Throws Error if the goal names no link or constrains nothing, or a configuration has the wrong size.
  IkSolution solve(const FrameGoal& goal, const Eigen::VectorXd& start, const Eigen::VectorXd& reference) const;

  /// One Levenberg–Marquardt descent from start (projected into the limits); distance_to_reference left 0.
  IkSolution descend(const FrameGoal& goal, const Eigen::VectorXd& start) const;

  /// q with every bounded coordinate clamped into [lower + margin, upper − margin] (the middle if that is empty;
  /// floating and continuous joints kept).
  Eigen::VectorXd project(const Eigen::VectorXd& q) const;

  /// Throws Error if the goal names no link or constrains nothing, or a configuration is not nq finite values.
  void validate(const FrameGoal& goal, const Eigen::VectorXd& start, const Eigen::VectorXd& reference) const;

  /// r(q) = [p − p* (m); s·log(R*ᵀR) (s = rotation_scale, m/rad)] over the constrained parts and, if J is given,
  /// ∂r/∂v (rows × nv) with ė = J_r⁻¹(e) Rᵀ J_ω v; returns ½‖r‖². kinematics is the robot's scratch pass.
  double residual(const FrameGoal& goal, Kinematics& kinematics, const Eigen::VectorXd& q, Eigen::VectorXd& r,
                  Eigen::MatrixXd* J) const;

  const IkOptions& options() const { return options_; }  ///< the settings it was made with

 private:
  void checkGoal(const FrameGoal& goal) const;
  void checkConfiguration(const Eigen::VectorXd& q, const char* what) const;
  Eigen::VectorXd step(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::VectorXd& q,
                       double damping) const;
  IkSolution measure(const FrameGoal& goal, Kinematics& kinematics, const Eigen::VectorXd& q) const;
  Eigen::VectorXd randomStart(const Eigen::VectorXd& reference, std::mt19937_64& random) const;

  /// A bounded 1-DoF joint: its coordinate indices and limits less the margin (rad or m).
  struct Bound {
    int q_index, v_index;
    double lower, upper;
  };
  const RobotModel* robot_;
  IkOptions options_;
  std::vector<Bound> bounds_;
};

}  // namespace rmpkit
