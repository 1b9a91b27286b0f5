// TripleBuffer and AsyncIkSolver: the hand-over's semantics, no torn and no out-of-order values between a concurrent
// producer and consumer (why there is no data race: triple_buffer.hpp), and joint-space goals solved on the worker
// thread while a control loop reads them.
#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include <catch2/catch.hpp>

#include "rmpkit/async_ik.hpp"
#include "rmpkit/kinematics.hpp"
#include "rmpkit/triple_buffer.hpp"
#include "support/allocation_counter.hpp"
#include "support/random_state.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

using Block = std::array<std::uint64_t, 32>;  // every entry the same counter: a torn copy would mix two

Block blockOf(std::uint64_t value) {
  Block block;
  block.fill(value);
  return block;
}

}  // namespace

TEST_CASE("TripleBuffer gives the initial value, then the newest published one, and says when it is new",
          "[triple_buffer]") {
  TripleBuffer<int> buffer(7);
  CHECK_FALSE(buffer.update());
  CHECK(buffer.read() == 7);
  buffer.writeSlot() = 8;
  buffer.publish();
  buffer.writeSlot() = 9;
  buffer.publish();  // replaces 8, which was never read
  CHECK(buffer.update());
  CHECK(buffer.current() == 9);
  CHECK_FALSE(buffer.update());
  CHECK(buffer.read() == 9);  // stays until the next publish
  for (int value = 10; value < 20; ++value) {
    buffer.writeSlot() = value;
    buffer.publish();
    CHECK(buffer.read() == value);
  }
}

TEST_CASE("TripleBuffer hands over whole values in order between two threads", "[triple_buffer][concurrent]") {
  TripleBuffer<Block> buffer(blockOf(0));
  const std::uint64_t last = static_cast<std::uint64_t>(test::sampleCount(200000, 20000));
  std::thread producer([&] {
    for (std::uint64_t value = 1; value <= last; ++value) {
      buffer.writeSlot() = blockOf(value);
      buffer.publish();
    }
  });
  std::uint64_t seen = 0, torn = 0, backwards = 0, reads = 0;
  while (seen < last) {
    const Block& block = buffer.read();
    ++reads;
    for (std::uint64_t entry : block) torn += entry != block[0];
    backwards += block[0] < seen;
    seen = block[0];
  }
  producer.join();
  CHECK(torn == 0);
  CHECK(backwards == 0);
  CHECK(seen == last);
  CHECK(reads > 0);
}

TEST_CASE("AsyncIkSolver solves new goals on its worker while the control thread reads them without allocating",
          "[triple_buffer][ik][concurrent]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  const int tcp = robot->linkIndex("panda_hand_tcp");
  std::mt19937 rng(31);
  const Eigen::VectorXd home = test::randomConfiguration(*robot, rng);
  IkSolution first;
  first.q = home;
  AsyncIkSolver solver(robot, IkOptions{}, first);
  CHECK(solver.latest().generation == 0);
  CHECK(solver.latest().q == home);

  const int goals = test::sampleCount(12, 3);
  std::vector<FrameGoal> asked;
  Kinematics kinematics(*robot);
  for (int k = 0; k < goals; ++k) {
    kinematics.update(test::randomConfiguration(*robot, rng), Eigen::VectorXd::Zero(7));
    asked.push_back(FrameGoal{tcp, Eigen::Vector3d::Zero(), kinematics.linkPose(tcp).t, kinematics.linkPose(tcp).R});
  }
  std::atomic<bool> done{false};
  std::thread requester([&] {  // an operator's thread: a new goal every few milliseconds
    std::uint64_t generation = 0;
    for (const FrameGoal& goal : asked) generation = solver.request(goal, home, home);
    solver.waitFor(generation);
    done = true;
  });
  // The control loop: reads every step; each goal it sees is a whole solution of the goal of its generation.
  std::uint64_t previous = 0, wrong = 0, backwards = 0;
  Kinematics check(*robot);
  while (!done.load()) {
    const JointGoal& goal = solver.latest();
    const std::uint64_t generation = goal.generation;
    if (generation == previous) continue;
    backwards += generation < previous;
    previous = generation;
    check.update(goal.q, Eigen::VectorXd::Zero(7));
    const FrameGoal& target = asked[generation - 1];
    wrong += !goal.reached || (check.linkPose(tcp).t - *target.position).norm() > 1e-9;
  }
  requester.join();
  CHECK(wrong == 0);
  CHECK(backwards == 0);
  CHECK(solver.latest().generation == static_cast<std::uint64_t>(goals));  // the last request is never dropped
  // The worker is idle now, so the process's allocations are latest()'s: none, also when it takes a fresh slot.
  const std::uint64_t again = solver.request(asked.front(), home, home);
  solver.waitFor(again);
  test::startCountingAllocations();
  const std::uint64_t taken = solver.latest().generation;
  for (int k = 0; k < 100; ++k) solver.latest();
  CHECK(test::stopCountingAllocations() == 0);
  CHECK(taken == again);
}
