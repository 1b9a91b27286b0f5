#include "campaign.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include "random_world.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/errors.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "support/allocation_counter.hpp"

namespace rmpkit::campaign {

namespace {

using namespace rmpkit::collision::test_helpers;
using rmpkit::collision::CollisionMap;

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;

/// FNV-1a of a byte range, continuing from hash.
std::uint64_t fnv1a(const void* bytes, std::size_t size, std::uint64_t hash) {
  const auto* p = static_cast<const unsigned char*>(bytes);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  return hash;
}

/// "[a, b, ...]" with every digit of a double (the configurations the loader reads back are the ones drawn).
std::string yamlList(const Eigen::VectorXd& values) {
  std::ostringstream text;
  text << std::setprecision(17) << "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) text << (i ? ", " : "") << values[i];
  text << "]";
  return text.str();
}

/// What every run shares: the robot, the maps of the floor alone (for the random start and target), the registry.
struct Fixture {
  std::shared_ptr<const RobotModel> robot = test::loadRobot("panda/panda.urdf");
  World floor = [] {
    World w;
    w.obstacles = loadObstacles({floorEntry()});
    return w;
  }();
  std::shared_ptr<const CollisionMap> floor_world_only = makeMap(robot, floor, "{self_collision: false}");
  std::shared_ptr<const CollisionMap> floor_all_pairs = makeMap(robot, floor, "{}");
};

const Fixture& fixture() {
  static const Fixture shared;
  return shared;
}

/// The smallest signed distance seen so far and the names of its two bodies (they live in the map's pair plan).
struct Clearance {
  double value = std::numeric_limits<double>::infinity();  ///< m
  const std::string* body_a = nullptr;
  const std::string* body_b = nullptr;
  /// "A ~ B", or "" if nothing was measured.
  std::string pair() const { return body_a != nullptr ? *body_a + " ~ " + *body_b : std::string(); }
};

/// Takes the map node's min_clearance_m of this step into clearance if it is smaller; true if it was. No allocation.
bool readClearance(const Controller& controller, NodeId node, Clearance& clearance) {
  StepMetric metrics[4];
  const TreeNode& map = controller.tree().node(node);
  const int n = map.reporting->stepMetrics(controller.data().workspace(node), metrics, 4);
  for (int k = 0; k < n; ++k)
    if (std::strcmp(metrics[k].key, "min_clearance_m") == 0 && metrics[k].value < clearance.value) {
      clearance = Clearance{metrics[k].value, metrics[k].label[0], metrics[k].label[1]};
      return true;
    }
  return false;
}

/// map/collision over the world's obstacles alone (no self pairs), evaluated beside the tree at each step's state:
/// the clearance to the obstacles, which the tree's own reading (all pairs) can hide behind a closer self pair.
class WorldProbe {
 public:
  explicit WorldProbe(const Configuration& configuration)
      : map_(makeMap(configuration.robot, configuration.world, "{self_collision: false, influence_radius: 0.3}")),
        workspace_(map_->createWorkspace(test::robotRoot(*configuration.robot))),
        x_(map_->dim()), xd_(map_->dim()), jd_(map_->dim()), J_(map_->dim(), configuration.robot->nv()) {}
  /// Takes the world clearance at the controller's last step (its kinematics, q, q̇ and t) into clearance if smaller;
  /// true if it was. No allocation.
  bool read(const Controller& controller, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Clearance& clearance) {
    TaskMapInput in{q, v, controller.data().kinematics(), controller.time()};
    TaskMapOutput out{x_, xd_, J_, jd_};
    map_->evaluate(in, out, workspace_.get());
    StepMetric metrics[4];
    const int n = map_->stepMetrics(workspace_.get(), metrics, 4);
    for (int k = 0; k < n; ++k)
      if (std::strcmp(metrics[k].key, "min_clearance_m") == 0 && metrics[k].value < clearance.value) {
        clearance = Clearance{metrics[k].value, metrics[k].label[0], metrics[k].label[1]};
        return true;
      }
    return false;
  }

 private:
  std::shared_ptr<const CollisionMap> map_;
  std::unique_ptr<Workspace> workspace_;
  Eigen::VectorXd x_, xd_, jd_;
  Eigen::MatrixXd J_;
};

/// Counts (joint, step) pairs of v beyond the robot's velocity limits and the largest excess.
void checkVelocity(const RobotModel& robot, const Eigen::VectorXd& v, long long& count, double& max_excess) {
  for (const auto& joint : robot.joints()) {
    if (joint.nv != 1 || !std::isfinite(joint.limits.velocity)) continue;
    const double excess = std::abs(v[joint.v_index]) - joint.limits.velocity;
    if (excess > 0.0) {
      ++count;
      max_excess = std::max(max_excess, excess);
    }
  }
}

/// Whether the tree left a node out this step or had to zero q̈.
bool faulted(const Controller& controller) {
  return !controller.data().faultsThisStep().empty() || !controller.data().resolveReport().result_finite;
}

/// A random start and target configuration clear of the floor and of the robot itself, the hands 0.2 m apart at
/// least; false if 50 tries find none.
bool drawStartAndGoal(std::mt19937& rng, Eigen::VectorXd& start, Eigen::VectorXd& goal) {
  const Fixture& f = fixture();
  for (int attempt = 0; attempt < 50; ++attempt) {
    const auto a = randomClearConfiguration(rng, *f.robot, *f.floor_world_only, *f.floor_all_pairs);
    const auto b = randomClearConfiguration(rng, *f.robot, *f.floor_world_only, *f.floor_all_pairs);
    if (a && b && (handPosition(*f.robot, *a) - handPosition(*f.robot, *b)).norm() >= 0.2) {
      start = *a;
      goal = *b;
      return true;
    }
  }
  return false;
}

/// The overrides of tests/campaigns/panda_random_world.yaml that make a run: its start, world and target.
std::vector<std::string> runOverrides(const Eigen::VectorXd& start, const Eigen::Vector3d& target,
                                      const RandomWorld& world, bool avoidance, const std::vector<std::string>& extra) {
  std::string obstacles;
  for (const std::string& entry : world.entries) obstacles += (obstacles.empty() ? "" : ", ") + entry;
  std::vector<std::string> overrides = {"robot.q0=" + yamlList(start), "world.obstacles=[" + obstacles + "]",
                                        "tree.hand.reach.params.goal=" + yamlList(target),
                                        "tree.guide.params.ik_position=" + yamlList(target)};
  if (!avoidance) overrides.push_back("tree.collision.avoid.weight=0");
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return overrides;
}

Configuration randomWorldConfiguration(const std::vector<std::string>& overrides) {
  LoadOptions options;
  options.registry = test::pluginRegistry();
  options.overrides = overrides;
  return loadConfiguration(test::sourcePath("tests/campaigns/panda_random_world.yaml"), options);
}

/// The closed loop of one run, from the configuration's initial state for its duration, into record.
void closedLoop(const Configuration& configuration, const Eigen::Vector3d& target, RunRecord& record) {
  Controller controller(configuration);
  SimulatedRobot robot(configuration.robot, configuration.simulation.integrator, configuration.q0, configuration.qd0);
  const NodeId collision = *configuration.tree->findNode("/tree/collision");
  const NodeId hand = *configuration.tree->findNode("/tree/hand");
  const double dt = configuration.simulation.dt;
  const long long steps = std::llround(configuration.simulation.duration / dt);
  Clearance clearance, world_clearance;
  WorldProbe probe(configuration);
  for (long long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::VectorXd& qdd = controller.step(robot.q(), robot.v(), t);
    if (readClearance(controller, collision, clearance)) record.min_clearance_t = t;
    probe.read(controller, robot.q(), robot.v(), world_clearance);
    if (!qdd.allFinite() || !robot.q().allFinite() || !robot.v().allFinite()) ++record.non_finite_steps;
    if (faulted(controller)) ++record.fault_steps;
    checkVelocity(*configuration.robot, robot.v(), record.velocity_violations, record.max_velocity_excess);
    record.final_error = (controller.data().x(hand) - target).norm();
    if (std::isnan(record.time_to_reach) && record.final_error < kReachTolerance) record.time_to_reach = t;
    if (k == steps) break;
    if (!robot.integrate(qdd, dt)) {
      ++record.non_finite_steps;
      break;
    }
  }
  record.min_clearance = clearance.value;
  record.closest_pair = clearance.pair();
  record.min_world_clearance = world_clearance.value;
  record.closest_obstacle_pair = world_clearance.pair();
  record.reached = record.final_error < kReachTolerance;
  record.position_violations = robot.limitViolations();
  record.max_position_excess = robot.maxLimitViolation();
  std::uint64_t hash = fnv1a(robot.q().data(), sizeof(double) * robot.q().size(), kFnvOffset);
  hash = fnv1a(robot.v().data(), sizeof(double) * robot.v().size(), hash);
  record.checksum = fnv1a(&record.min_clearance, sizeof(double), hash);
}

std::string fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

}  // namespace

bool RunRecord::failed() const {
  return !error.empty() || min_clearance < kPenetration || position_violations > 0 || velocity_violations > 0 ||
         non_finite_steps > 0 || fault_steps > 0;
}

std::string RunRecord::failures() const {
  std::vector<std::string> reasons;
  if (!error.empty()) reasons.push_back("could not run: " + error);
  if (min_clearance < kPenetration)
    reasons.push_back("penetration: " + fixed(min_clearance, 6) + " m at " + closest_pair + " (t = " +
                      fixed(min_clearance_t, 3) + " s)");
  if (position_violations > 0)
    reasons.push_back("joint position limits left in " + std::to_string(position_violations) + " (step, joint) pairs, by up to " +
                      fixed(max_position_excess, 6) + " rad");
  if (velocity_violations > 0)
    reasons.push_back("joint velocity limits exceeded in " + std::to_string(velocity_violations) +
                      " (step, joint) pairs, by up to " + fixed(max_velocity_excess, 6) + " rad/s");
  if (non_finite_steps > 0) reasons.push_back("NaN or Inf in q, q̇ or q̈ in " + std::to_string(non_finite_steps) + " steps");
  if (fault_steps > 0)
    reasons.push_back("the tree left a node out (NaN/Inf, failure, throw) or zeroed q̈ in " + std::to_string(fault_steps) +
                      " steps");
  std::string text;
  for (const auto& reason : reasons) text += (text.empty() ? "" : "; ") + reason;
  return text;
}

RunRecord runRandomWorld(unsigned long long seed, bool avoidance, const std::vector<std::string>& overrides) {
  const auto start_time = std::chrono::steady_clock::now();
  RunRecord record;
  record.seed = seed;
  try {
    const Fixture& f = fixture();
    std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));
    RandomWorldSpec spec;
    spec.count = 5 + static_cast<int>(unitDraw(rng) * 16);
    Eigen::VectorXd start, goal;
    if (!drawStartAndGoal(rng, start, goal)) throw Error("no start and target clear of the floor and the arm in 50 draws");
    const Eigen::Vector3d from = handPosition(*f.robot, start), target = handPosition(*f.robot, goal);
    record.path_length = (target - from).norm();
    spec.centre = nearSegment(from, target, kNearPath);
    spec.keep_clear = {start, goal};
    spec.margin = 0.05;
    const RandomWorld world = randomWorld(rng, f.robot, spec);
    record.obstacles = static_cast<int>(world.entries.size()) - 1;
    record.overrides = runOverrides(start, target, world, avoidance, overrides);
    closedLoop(randomWorldConfiguration(record.overrides), target, record);
  } catch (const std::exception& problem) {
    record.error = problem.what();
  }
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return record;
}

std::vector<RunRecord> runRandomWorlds(const RandomWorldsOptions& options, const std::function<void(int, int)>& progress) {
  fixture();  // made once, before the threads
  std::vector<RunRecord> records(static_cast<std::size_t>(options.runs));
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (int i = next++; i < options.runs; i = next++) {
      records[static_cast<std::size_t>(i)] =
          runRandomWorld(options.seed + static_cast<unsigned long long>(i), options.avoidance, options.overrides);
      const int finished = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(finished, options.runs);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(options.jobs, options.runs); ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  return records;
}

std::uint64_t combinedChecksum(const std::vector<RunRecord>& records) {
  std::uint64_t hash = kFnvOffset;
  for (const RunRecord& record : records) hash = fnv1a(&record.checksum, sizeof(record.checksum), hash);
  return hash;
}

// ---------------------------------------------------------------------------------------------------------------
// The long run.

namespace {

/// Anonymous resident memory (KiB): RssAnon of /proc/self/status, read with open/read into a stack buffer (no
/// allocation). Not the whole resident set: code and file pages run or read for the first time late in a run (a
/// sanitizer build's larger code reaches new ones after thousands of steps) are mapped files, not memory the run holds.
long long residentKib() {
  char buffer[4096] = {};
  const int fd = ::open("/proc/self/status", O_RDONLY);
  if (fd < 0) return -1;
  const ssize_t n = ::read(fd, buffer, sizeof(buffer) - 1);
  ::close(fd);
  if (n <= 0) return -1;
  const char* line = std::strstr(buffer, "\nRssAnon:");
  if (line == nullptr) return -1;
  const char* digits = line + std::strlen("\nRssAnon:");
  while (*digits == ' ' || *digits == '\t') ++digits;
  long long kib = -1;
  std::from_chars(digits, buffer + n, kib);
  return kib;
}

/// The world's period: the longest obstacle period, which every other one must divide; throws Error otherwise.
double worldPeriod(const World& world) {
  double period = 0.0;
  for (const ObstacleConfig& obstacle : world.obstacles)
    if (obstacle.motion.type != ObstacleMotion::Type::Static) period = std::max(period, obstacle.motion.period);
  if (period <= 0.0) throw Error("tests/campaigns/panda_orbits.yaml: no obstacle moves");
  for (const ObstacleConfig& obstacle : world.obstacles) {
    if (obstacle.motion.type == ObstacleMotion::Type::Static) continue;
    const double ratio = period / obstacle.motion.period;
    if (std::abs(ratio - std::round(ratio)) > 1e-9)
      throw Error("obstacle '" + obstacle.name + "': its period does not divide the world's " + std::to_string(period) + " s");
  }
  return period;
}

/// The state compared at phase 0: the root's metric and force, q̈, q and q̇.
struct PhaseSample {
  Eigen::MatrixXd M;
  Eigen::VectorXd f, qdd, state;
  /// Sizes the buffers for a root of dimension n and nq coordinates (before the steps: this allocates).
  void resize(int n, int nq) {
    M.setZero(n, n);
    f.setZero(n);
    qdd.setZero(n);
    state.setZero(nq + n);
  }
  /// Copies the last step's values into the buffers (no allocation).
  void take(const Controller& controller, const SimulatedRobot& robot) {
    M = controller.data().M(0);
    f = controller.data().f(0);
    qdd = controller.acceleration();
    state.head(robot.q().size()) = robot.q();
    state.tail(robot.v().size()) = robot.v();
  }
};

/// ‖now − before‖ / max(‖before‖, 1) (Frobenius), of matrices or vectors (no allocation): relative, but absolute
/// for a value near 0 (the root force at rest is ~1e-3, its rounding ~1e-13).
template <typename Now, typename Before>
double relativeChange(const Eigen::MatrixBase<Now>& now, const Eigen::MatrixBase<Before>& before) {
  return (now - before).norm() / std::max(before.norm(), 1.0);
}

}  // namespace

std::size_t LongRunResult::rssCheckedFrom() const {
  return std::min(rss_from_sample, rss_kib.empty() ? 0 : rss_kib.size() - 1);
}

bool LongRunResult::rssFlat() const {
  const std::size_t from = rssCheckedFrom();
  for (std::size_t i = from; i < rss_kib.size(); ++i)
    if (rss_kib[i].second != rss_kib[from].second) return false;
  return true;
}

bool LongRunResult::failed() const { return !failures().empty(); }

std::string LongRunResult::failures() const {
  std::string text;
  auto add = [&](const std::string& line) { text += line + "\n"; };
  if (allocations > 0) add(std::to_string(allocations) + " heap allocations during the steps");
  if (!rssFlat()) {
    std::string samples;
    for (const auto& [step, kib] : rss_kib) samples += " " + std::to_string(kib) + " (" + std::to_string(step) + ")";
    add("resident memory changed after the sample at step " +
        std::to_string(rss_kib.empty() ? 0LL : rss_kib[rssCheckedFrom()].first) + ": KiB (step)" + samples);
  }
  if (metric_drift > kDriftTolerance || force_drift > kDriftTolerance || acceleration_drift > kDriftTolerance ||
      state_drift > kDriftTolerance)
    add("drift between steps " + std::to_string(begin_step) + " and " + std::to_string(end_step) + " above " +
        fixed(kDriftTolerance, 12));
  if (min_clearance < kPenetration) add("penetration: " + fixed(min_clearance, 6) + " m at " + closest_pair);
  if (position_violations > 0 || velocity_violations > 0)
    add("joint limits left in " + std::to_string(position_violations) + " (position) and " +
        std::to_string(velocity_violations) + " (velocity) (step, joint) pairs");
  if (non_finite_steps > 0) add("NaN or Inf in " + std::to_string(non_finite_steps) + " steps");
  if (fault_steps > 0) add("the tree left a node out or zeroed q̈ in " + std::to_string(fault_steps) + " steps");
  return text;
}

LongRunResult runLongRun(const LongRunOptions& options, const std::function<void(long long)>& progress) {
  LoadOptions load;
  load.registry = test::pluginRegistry();
  const Configuration configuration = loadConfiguration(test::sourcePath("tests/campaigns/panda_orbits.yaml"), load);
  LongRunResult result;
  result.steps = options.steps;
  result.dt = configuration.simulation.dt;
  result.period = worldPeriod(configuration.world);
  result.period_steps = std::llround(result.period / result.dt);
  if (std::abs(static_cast<double>(result.period_steps) * result.dt - result.period) > 1e-12)
    throw Error("the world's period is not a whole number of steps");
  const long long last = options.steps - 1;
  result.begin_step = (options.settle_steps + result.period_steps - 1) / result.period_steps * result.period_steps;
  result.end_step = last / result.period_steps * result.period_steps;
  if (result.end_step <= result.begin_step)
    throw Error("--steps " + std::to_string(options.steps) + ": too few to compare two periods after " +
                std::to_string(options.settle_steps) + " steps of settling (--settle)");

  Controller controller(configuration);
  SimulatedRobot robot(configuration.robot, configuration.simulation.integrator, configuration.q0, configuration.qd0);
  const NodeId collision = *configuration.tree->findNode("/tree/collision");
  const int n = controller.tree().rootDim(), nq = static_cast<int>(robot.q().size());
  PhaseSample begin, samples[2];  // samples: this period's phase-0 state and the one before, by period parity
  for (PhaseSample* s : {&begin, &samples[0], &samples[1]}) s->resize(n, nq);
  const long long segment = std::max<long long>(1, options.steps / 10);
  Clearance clearance, world_clearance;
  WorldProbe probe(configuration);
  double max_velocity_excess = 0.0;
  long long next_change_period = 1;
  result.period_changes.reserve(64);  // periods 1, 2, 4, ...: at most 63 below 2⁶³ steps
  result.rss_kib.reserve(12);
  result.rss_from_sample = options.memory_settle_samples;
  result.rss_kib.emplace_back(0, residentKib());
  const auto start_time = std::chrono::steady_clock::now();
  for (long long from = 0; from < options.steps; from += segment) {
    const long long to = std::min(options.steps, from + segment);
    test::startCountingAllocations();
    for (long long k = from; k < to; ++k) {
      const double t = static_cast<double>(k) * result.dt;
      const Eigen::VectorXd& qdd = controller.step(robot.q(), robot.v(), t);
      readClearance(controller, collision, clearance);
      probe.read(controller, robot.q(), robot.v(), world_clearance);
      if (!qdd.allFinite() || !robot.q().allFinite() || !robot.v().allFinite()) ++result.non_finite_steps;
      if (faulted(controller)) ++result.fault_steps;
      checkVelocity(*configuration.robot, robot.v(), result.velocity_violations, max_velocity_excess);
      if (k % result.period_steps == 0) {
        const long long period = k / result.period_steps;
        PhaseSample& now = samples[period % 2];
        const PhaseSample& before = samples[(period + 1) % 2];
        now.take(controller, robot);
        if (period == next_change_period) {
          result.period_changes.emplace_back(period, relativeChange(now.M, before.M));
          next_change_period *= 2;
        }
        if (k == result.begin_step) begin.take(controller, robot);
        if (k == result.end_step) {
          result.metric_norm = begin.M.norm();
          result.force_norm = begin.f.norm();
          result.metric_drift = relativeChange(now.M, begin.M);
          result.force_drift = relativeChange(now.f, begin.f);
          result.acceleration_drift = (now.qdd - begin.qdd).norm();
          result.state_drift = (now.state - begin.state).norm();
        }
      }
      if (!robot.integrate(qdd, result.dt)) ++result.non_finite_steps;
    }
    result.allocations += test::stopCountingAllocations();
    result.rss_kib.emplace_back(to, residentKib());
    if (progress) progress(to);
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  result.position_violations = robot.limitViolations();
  result.min_clearance = clearance.value;
  result.closest_pair = clearance.pair();
  result.min_world_clearance = world_clearance.value;
  result.closest_obstacle_pair = world_clearance.pair();
  return result;
}

}  // namespace rmpkit::campaign

// ---------------------------------------------------------------------------------------------------------------
// The program.

namespace rmpkit::campaign {

namespace {

const char* const kUsage =
    "usage: rmpkit_campaign random-worlds [--runs N] [--seed S] [--jobs J] [--csv FILE] [--without-avoidance]\n"
    "                                     [--set PATH=VALUE]...\n"
    "       rmpkit_campaign long-run [--steps N] [--settle N]";

/// A bad command line: the message, then the usage.
struct UsageProblem {
  std::string message;
};

/// The whole text as a whole number in [low, high], or a UsageProblem naming the option.
unsigned long long wholeNumber(const std::string& option, const std::string& text, unsigned long long low,
                               unsigned long long high) {
  unsigned long long value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value, 10);
  if (text.empty() || text[0] < '0' || text[0] > '9' || stop != end || error != std::errc() || value < low ||
      value > high)
    throw UsageProblem{option + ": expected a whole number from " + std::to_string(low) + " to " +
                       std::to_string(high) + "; got '" + text + "'"};
  return value;
}

/// Reads the options after the mode: each name in `takes_value` with its value, each name in `flags` alone.
std::vector<std::pair<std::string, std::string>> readOptions(const std::vector<std::string>& args,
                                                             const std::vector<std::string>& takes_value,
                                                             const std::vector<std::string>& flags) {
  std::vector<std::pair<std::string, std::string>> options;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& name = args[i];
    if (std::find(flags.begin(), flags.end(), name) != flags.end()) {
      options.emplace_back(name, "");
    } else if (std::find(takes_value.begin(), takes_value.end(), name) != takes_value.end()) {
      if (i + 1 == args.size()) throw UsageProblem{name + ": expected a value after it"};
      options.emplace_back(name, args[++i]);
    } else {
      throw UsageProblem{args[0] + ": unknown option '" + name + "'"};
    }
  }
  return options;
}

std::string percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return "-";
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(values.size()))) - 1;
  return fixed(values[std::min(index, values.size() - 1)], 3);
}

void writeCsv(const std::string& file, const std::vector<RunRecord>& records) {
  std::ofstream csv(file);
  csv << "seed,obstacles,path_length_m,min_clearance_m,closest_pair,min_clearance_t_s,min_obstacle_clearance_m,"
         "closest_obstacle_pair,position_violations,"
         "max_position_excess_rad,velocity_violations,max_velocity_excess_rad_s,non_finite_steps,fault_steps,reached,"
         "time_to_reach_s,final_error_m,wall_time_s,checksum,error\n";
  csv << std::setprecision(9);
  for (const RunRecord& r : records)
    csv << r.seed << "," << r.obstacles << "," << r.path_length << "," << r.min_clearance << "," << r.closest_pair << ","
        << r.min_clearance_t << "," << r.min_world_clearance << "," << r.closest_obstacle_pair << ","
        << r.position_violations << "," << r.max_position_excess << ","
        << r.velocity_violations << "," << r.max_velocity_excess << "," << r.non_finite_steps << "," << r.fault_steps
        << "," << (r.reached ? 1 : 0) << "," << r.time_to_reach << "," << r.final_error << "," << r.wall_time_s << ","
        << std::hex << r.checksum << std::dec << ",\"" << r.error << "\"\n";
  if (!csv) throw UsageProblem{"--csv: cannot write '" + file + "'"};
}

/// The summary of a random-world campaign; returns how many runs failed.
int reportRandomWorlds(const std::vector<RunRecord>& records, const RandomWorldsOptions& options, double wall_time,
                       const std::string& program, std::ostream& out) {
  int failed = 0, penetrations = 0, position = 0, velocity = 0, non_finite = 0, faults = 0, errors = 0, reached = 0;
  const RunRecord* worst = nullptr;
  const RunRecord* worst_world = nullptr;
  std::vector<double> reach_times;
  for (const RunRecord& r : records) {
    if (r.failed()) {
      ++failed;
      out << "FAIL seed " << r.seed << ": " << r.failures() << "\n  rerun: " << program << " random-worlds --runs 1 --seed "
          << r.seed << (options.avoidance ? "" : " --without-avoidance");
      for (const std::string& o : options.overrides) out << " --set '" << o << "'";
      out << "\n";
      if (!r.overrides.empty()) {
        out << "  inspect: rmpkit run tests/campaigns/panda_random_world.yaml";
        for (const std::string& o : r.overrides) out << " --set '" << o << "'";
        out << "\n";
      }
    }
    penetrations += r.min_clearance < kPenetration;
    position += r.position_violations > 0;
    velocity += r.velocity_violations > 0;
    non_finite += r.non_finite_steps > 0;
    faults += r.fault_steps > 0;
    errors += !r.error.empty();
    reached += r.reached;
    if (r.reached) reach_times.push_back(r.time_to_reach);
    if (r.error.empty() && (worst == nullptr || r.min_clearance < worst->min_clearance)) worst = &r;
    if (r.error.empty() && (worst_world == nullptr || r.min_world_clearance < worst_world->min_world_clearance))
      worst_world = &r;
  }
  const int runs = static_cast<int>(records.size());
  out << "runs:                     " << runs << " (seeds " << options.seed << " to " << options.seed + runs - 1
      << "; 5 to 20 obstacles wanted, each within " << kNearPath
      << " m of the hand's straight path)\n";
  out << "penetrations:             " << penetrations << " runs (a signed distance below " << kPenetration << " m)\n";
  if (worst != nullptr)
    out << "worst clearance:          " << fixed(worst->min_clearance, 6) << " m, seed " << worst->seed << ", "
        << worst->closest_pair << " at t = " << fixed(worst->min_clearance_t, 3) << " s\n";
  if (worst_world != nullptr)
    out << "worst obstacle clearance: " << fixed(worst_world->min_world_clearance, 6) << " m, seed " << worst_world->seed
        << ", " << worst_world->closest_obstacle_pair << "\n";
  out << "joint position limits:    " << position << " runs left them\n";
  out << "joint velocity limits:    " << velocity << " runs exceeded them\n";
  out << "NaN/Inf in q, q̇, q̈:       " << non_finite << " runs\n";
  out << "tree faults:              " << faults << " runs\n";
  out << "could not run:            " << errors << " runs\n";
  out << "reached:                  " << reached << " of " << runs << " (" << fixed(100.0 * reached / std::max(runs, 1), 1)
      << " %) within " << kReachTolerance << " m at the end; time to reach: median " << percentile(reach_times, 0.5)
      << " s, 95th percentile " << percentile(reach_times, 0.95) << " s, longest " << percentile(reach_times, 1.0)
      << " s\n";
  std::ostringstream sum;
  sum << std::hex << std::setw(16) << std::setfill('0') << combinedChecksum(records);
  out << "checksum:                 " << sum.str() << "\n";
  out << "wall time:                " << fixed(wall_time, 1) << " s with " << options.jobs << " jobs\n";
  out << "result:                   " << (failed == 0 ? "PASS" : "FAIL (" + std::to_string(failed) + " runs)") << "\n";
  return failed;
}

int randomWorldsCommand(const std::vector<std::string>& args, const std::string& program, std::ostream& out,
                        std::ostream& err) {
  RandomWorldsOptions options;
  std::string csv;
  for (const auto& [name, value] :
       readOptions(args, {"--runs", "--seed", "--jobs", "--csv", "--set"}, {"--without-avoidance"})) {
    if (name == "--set") options.overrides.push_back(value);
    if (name == "--runs") options.runs = static_cast<int>(wholeNumber(name, value, 1, 1000000));
    if (name == "--seed") options.seed = wholeNumber(name, value, 0, 4294967295ull);
    if (name == "--jobs") options.jobs = static_cast<int>(wholeNumber(name, value, 1, 256));
    if (name == "--csv") csv = value;
    if (name == "--without-avoidance") options.avoidance = false;
  }
  // The generator takes 32-bit seeds: the last run's must fit too.
  if (options.seed + static_cast<unsigned long long>(options.runs) - 1 > 4294967295ull)
    throw UsageProblem{"--seed " + std::to_string(options.seed) + " with --runs " + std::to_string(options.runs) +
                       ": the last seed would pass 4294967295"};
  if (!options.overrides.empty()) {  // a bad --set stops the campaign before any run, with the loader's message
    LoadOptions load;
    load.registry = test::pluginRegistry();
    load.overrides = options.overrides;
    loadConfiguration(test::sourcePath("tests/campaigns/panda_random_world.yaml"), load);
  }
  const auto start = std::chrono::steady_clock::now();
  const int every = std::max(1, options.runs / 10);
  const auto records = runRandomWorlds(options, [&](int done, int total) {
    if (done % every == 0 || done == total) err << "random-worlds: " << done << " of " << total << " runs\n";
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!csv.empty()) writeCsv(csv, records);
  return reportRandomWorlds(records, options, wall, program, out) == 0 ? 0 : 1;
}

int longRunCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  LongRunOptions options;
  for (const auto& [name, value] : readOptions(args, {"--steps", "--settle"}, {})) {
    if (name == "--steps") options.steps = static_cast<long long>(wholeNumber(name, value, 1, 10000000000ull));
    if (name == "--settle") options.settle_steps = static_cast<long long>(wholeNumber(name, value, 0, 10000000000ull));
  }
  const LongRunResult r = runLongRun(options, [&](long long step) { err << "long-run: " << step << " steps\n"; });
  out << "steps:                    " << r.steps << " of tests/campaigns/panda_orbits.yaml (dt " << r.dt
      << " s; the world repeats every " << r.period << " s = " << r.period_steps << " steps)\n";
  out << "allocations in the steps: " << r.allocations << "\n";
  out << "anonymous resident (KiB): ";
  for (const auto& [step, kib] : r.rss_kib) out << " " << kib << " (" << step << ")";
  out << (r.rssFlat() ? "; flat" : "; NOT flat") << "\n";
  out << std::scientific << std::setprecision(2);
  out << "drift at phase 0:         steps " << r.begin_step << " to " << r.end_step << ": root metric "
      << r.metric_drift << ", root force " << r.force_drift << " (relative, to at least 1), q̈ " << r.acceleration_drift
      << " rad/s², (q, q̇) " << r.state_drift << "; tolerance " << kDriftTolerance << " (‖M‖ = " << r.metric_norm
      << ", ‖f‖ = " << r.force_norm << ")\n";
  out << "period-to-period change:  root metric at phase 0, relative:";
  for (const auto& [period, change] : r.period_changes) out << " " << period << ": " << change;
  out << "\n" << std::defaultfloat << std::setprecision(6);
  out << "min clearance:            " << fixed(r.min_clearance, 6) << " m (" << r.closest_pair << "); to the obstacles "
      << fixed(r.min_world_clearance, 6) << " m (" << r.closest_obstacle_pair << ")\n";
  out << "joint limits left:        " << r.position_violations << " position, " << r.velocity_violations
      << " velocity (step, joint) pairs\n";
  out << "NaN/Inf steps:            " << r.non_finite_steps << "; tree faults: " << r.fault_steps << " steps\n";
  out << "wall time:                " << fixed(r.wall_time_s, 1) << " s ("
      << fixed(1e6 * r.wall_time_s / static_cast<double>(std::max(r.steps, 1LL)), 2) << " µs per step)\n";
  const std::string failures = r.failures();
  out << failures << "result:                   " << (failures.empty() ? "PASS" : "FAIL") << "\n";
  return failures.empty() ? 0 : 1;
}

}  // namespace

int campaignMain(const std::vector<std::string>& args, const std::string& program, std::ostream& out,
                 std::ostream& err) {
  try {
    if (args.empty()) throw UsageProblem{"expected a mode, random-worlds or long-run"};
    if (args[0] == "random-worlds") return randomWorldsCommand(args, program, out, err);
    if (args[0] == "long-run") return longRunCommand(args, out, err);
    throw UsageProblem{"unknown mode '" + args[0] + "'; expected random-worlds or long-run"};
  } catch (const UsageProblem& problem) {
    err << "rmpkit_campaign: " << problem.message << "\n" << kUsage << "\n";
    return 2;
  } catch (const std::exception& problem) {
    err << "rmpkit_campaign: " << problem.what() << "\n";
    return 2;
  }
}

}  // namespace rmpkit::campaign
