// The worker thread of AsyncIkSolver (async_ik.hpp).
#include "rmpkit/async_ik.hpp"

#include <utility>

namespace rmpkit {

namespace {

JointGoal jointGoal(const IkSolution& solution, std::uint64_t generation) {
  return JointGoal{solution.q, solution.reached, solution.position_error, solution.rotation_error, generation};
}

}  // namespace

IkGuided::~IkGuided() = default;

AsyncIkSolver::AsyncIkSolver(std::shared_ptr<const RobotModel> robot, IkOptions options, const IkSolution& first)
    : robot_(std::move(robot)), solver_(*robot_, options), buffer_(jointGoal(first, 0)) {}

AsyncIkSolver::~AsyncIkSolver() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

std::uint64_t AsyncIkSolver::request(const FrameGoal& goal, const Eigen::VectorXd& start,
                                     const Eigen::VectorXd& reference) {
  solver_.validate(goal, start, reference);  // in the caller's thread, so that a bad request throws there
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = Request{goal, start, reference, ++requested_};
  if (!worker_.joinable()) worker_ = std::thread([this] { run(); });
  changed_.notify_all();
  return requested_;
}

void AsyncIkSolver::waitFor(std::uint64_t generation) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return published_ >= generation || stop_; });
}

// Takes the newest request, solves it without holding the lock, publishes it through the buffer.
void AsyncIkSolver::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    Request request = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    const IkSolution solution = solver_.solve(request.goal, request.start, request.reference);
    buffer_.writeSlot() = jointGoal(solution, request.generation);
    buffer_.publish();
    lock.lock();
    published_ = request.generation;
    changed_.notify_all();
  }
}

}  // namespace rmpkit
