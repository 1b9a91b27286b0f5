// Inverse kinematics off the control thread: a worker thread solves the newest frame goal asked for and hands the
// joint-space goal to the control thread through a TripleBuffer (no lock, no allocation, no wait on that side).
//
//   AsyncIkSolver solver(robot, options, first);        // first: a solution computed when the tree was built
//   solver.request(goal, start, reference);             // any thread but the control thread; returns at once
//   const JointGoal& now = solver.latest();             // the control thread, every step
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <Eigen/Core>

#include "rmpkit/inverse_kinematics.hpp"
#include "rmpkit/triple_buffer.hpp"

namespace rmpkit {

/// A joint-space goal as the control thread reads it: the configuration and how well it reaches its frame goal.
struct JointGoal {
  Eigen::VectorXd q;              ///< configuration (nq)
  bool reached = false;           ///< whether the solver reached the frame goal to its tolerance
  double position_error = 0.0;    ///< residual of the position (m)
  double rotation_error = 0.0;    ///< residual of the orientation (rad)
  std::uint64_t generation = 0;   ///< 0: the solution it was made with; k: the k-th request's
};

/// Owns an IkSolver and, from the first request on, one worker thread; the robot is kept alive by the pointer.
/// One producer (the worker) and one consumer (the thread calling latest(), the control thread) of the buffer.
class AsyncIkSolver {
 public:
  /// Starts with first (q of size nq) as the goal latest() returns; no thread yet.
  AsyncIkSolver(std::shared_ptr<const RobotModel> robot, IkOptions options, const IkSolution& first);
  /// Stops the worker (a solve in progress finishes first) and joins it.
  ~AsyncIkSolver();
  AsyncIkSolver(const AsyncIkSolver&) = delete;
  AsyncIkSolver& operator=(const AsyncIkSolver&) = delete;

  /// Any thread but the control thread: solve goal from start, nearest reference (IkSolver::solve), publish it when
  /// done; a request not yet started is replaced by a newer one. Returns the request's generation (1, 2, ...).
  /// Throws Error at once if the goal or a configuration is malformed (IkSolver's checks).
  std::uint64_t request(const FrameGoal& goal, const Eigen::VectorXd& start, const Eigen::VectorXd& reference);
  /// Blocks until the request of generation `generation` or a newer one has been published (not the control thread).
  void waitFor(std::uint64_t generation);
  /// Control thread only: the newest published goal; wait-free, allocates nothing, throws nothing.
  const JointGoal& latest() noexcept { return buffer_.read(); }

 private:
  struct Request {
    FrameGoal goal;
    Eigen::VectorXd start, reference;
    std::uint64_t generation;
  };
  void run();

  std::shared_ptr<const RobotModel> robot_;
  IkSolver solver_;
  TripleBuffer<JointGoal> buffer_;
  std::mutex mutex_;                 // guards pending_, stop_, requested_, published_: requesters and the worker only
  std::condition_variable changed_;
  std::optional<Request> pending_;
  bool stop_ = false;
  std::uint64_t requested_ = 0, published_ = 0;
  std::thread worker_;               // started by the first request
};

/// Capability of a leaf whose joint-space goal comes from inverse kinematics of a frame goal (rmp/ik_posture): a
/// new frame goal is solved off the control thread and taken up by the leaf at the next step after it is solved.
class IkGuided {
 public:
  virtual ~IkGuided();
  /// Any thread but the control thread: a new world position (m) and/or orientation of the leaf's frame, solved from
  /// start (nq) nearest the leaf's reference posture; returns the request's generation at once.
  virtual std::uint64_t retarget(const std::optional<Eigen::Vector3d>& position,
                                 const std::optional<Eigen::Matrix3d>& orientation,
                                 const Eigen::VectorXd& start) const = 0;
  /// Blocks until the request `generation` (or a newer one) is solved and published (not the control thread).
  virtual void waitForGoal(std::uint64_t generation) const = 0;
};

}  // namespace rmpkit
