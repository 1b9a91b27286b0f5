// Campaigns (issue #21): the Panda's closed loop among obstacles run over many seeded random worlds, and once for a
// million steps among moving obstacles, counting what must never happen: a penetration, a joint limit left, a NaN,
// an allocation in the control step, memory that grows, a periodic run that drifts. rmpkit_campaign
// (campaign_main.cpp) runs them; tools/run_campaigns.sh runs them at the sizes; test_campaign.cpp runs a small
// version of each in ctest. Figures and definitions: docs/testing.md#campaigns.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace rmpkit::campaign {

/// A penetration is a measured signed distance below this (m): any overlap at all. The distances of the pairs that
/// occur (robot capsules and spheres against spheres, capsules, boxes and the floor) are exact (closed forms, or a
/// bisection to 2⁻⁶⁰); cylinder obstacles go through FCL's GJK, to its tolerance of 1e-6 m.
constexpr double kPenetration = 0.0;
/// Obstacle centres of a random world are within this distance (m) of the straight segment from the hand's start
/// position to its target.
constexpr double kNearPath = 0.15;
/// The hand has reached its target when it is within this distance (m) of it.
constexpr double kReachTolerance = 0.01;

/// The random-world campaign's settings.
struct RandomWorldsOptions {
  unsigned long long seed = 1;  ///< run i (from 0) uses seed + i for its world, start and target
  int runs = 10;                ///< how many runs
  int jobs = 1;                 ///< threads; the records do not depend on it
  bool avoidance = true;        ///< false: the avoidance leaf at weight 0, to show that the checks fire
  /// More overrides of tests/campaigns/panda_random_world.yaml for every run ("tree.collision.params.x_min=0.001"),
  /// applied after the run's own: to try a change of the tree on every seed
  std::vector<std::string> overrides;
};

/// What one run of the random-world campaign found.
struct RunRecord {
  unsigned long long seed = 0;
  int obstacles = 0;                     ///< obstacles besides the floor
  double path_length = 0.0;              ///< m: the hand's straight distance from start to target
  double min_clearance = std::numeric_limits<double>::infinity();  ///< m: smallest signed distance over the steps
  std::string closest_pair;              ///< the two bodies of min_clearance
  double min_clearance_t = 0.0;          ///< s: when it occurred
  double min_world_clearance = std::numeric_limits<double>::infinity();  ///< m: the same over the obstacles alone
  std::string closest_obstacle_pair;     ///< its body and obstacle
  long long position_violations = 0;     ///< (step, joint) pairs with q outside [lower, upper]
  double max_position_excess = 0.0;      ///< rad: the largest of them
  long long velocity_violations = 0;     ///< (step, joint) pairs with |q̇| above the URDF velocity limit
  double max_velocity_excess = 0.0;      ///< rad/s: the largest of them
  long long non_finite_steps = 0;        ///< steps with NaN or Inf in q, q̇ or q̈
  long long fault_steps = 0;             ///< steps in which the tree left a node out (NaN/Inf, failure, throw) or zeroed q̈
  bool reached = false;                  ///< hand within kReachTolerance of the target at the end
  double time_to_reach = std::numeric_limits<double>::quiet_NaN();  ///< s: first step within it; NaN if none
  double final_error = 0.0;              ///< m: hand to target at the end
  double wall_time_s = 0.0;              ///< s: world generation and closed loop
  std::uint64_t checksum = 0;            ///< FNV-1a of the final q, q̇ and min_clearance: equal runs, equal sums
  std::vector<std::string> overrides;    ///< of tests/campaigns/panda_random_world.yaml: `rmpkit run` repeats the run
  std::string error;                     ///< why the run could not be made (no clear start, a load error); empty: it ran
  /// Whether the run penetrated (min_clearance < kPenetration), left a limit, met a NaN or fault, or could not run.
  bool failed() const;
  /// The reasons it failed, one line ("penetration: -0.0012 m at A ~ B (t = 1.2 s); ...").
  std::string failures() const;
};

/// Runs options.runs random-world runs (seeds options.seed, options.seed + 1, ...); progress(done, total) is called
/// after each run (from the worker threads, one at a time). Records in seed order.
std::vector<RunRecord> runRandomWorlds(const RandomWorldsOptions& options,
                                       const std::function<void(int, int)>& progress = {});

/// One run of the random-world campaign for a seed (what runRandomWorlds() records for it), with extra overrides.
RunRecord runRandomWorld(unsigned long long seed, bool avoidance, const std::vector<std::string>& overrides = {});

/// The campaign's checksum: FNV-1a over the runs' checksums in seed order.
std::uint64_t combinedChecksum(const std::vector<RunRecord>& records);

/// The long run's settings.
struct LongRunOptions {
  long long steps = 1000000;        ///< control steps (dt of tests/campaigns/panda_orbits.yaml, 2 ms)
  long long settle_steps = 100000;  ///< the phase-0 state compared with the last is the first at or after this step
  /// Resident memory must stay the same from this sample on (sample k is after k·steps/10 steps).
  std::size_t memory_settle_samples = 1;
};

/// What the long run measured.
struct LongRunResult {
  long long steps = 0;
  double dt = 0.0;                                   ///< s
  double period = 0.0;                               ///< s: the world's period (the longest obstacle period)
  long long period_steps = 0;                        ///< steps per period
  std::size_t allocations = 0;                       ///< heap allocations during all steps (must be 0)
  /// (step, anonymous resident memory (RssAnon) in KiB): before the first step, then after every steps/10 steps
  std::vector<std::pair<long long, long long>> rss_kib;
  std::size_t rss_from_sample = 1;                   ///< the sample from which rss_kib must not change
  long long begin_step = 0, end_step = 0;            ///< the two steps at phase 0 whose states are compared
  double metric_drift = 0.0;        ///< ‖M(end) − M(begin)‖_F / max(‖M(begin)‖_F, 1), M the root metric (pulled back)
  double force_drift = 0.0;         ///< ‖f(end) − f(begin)‖ / max(‖f(begin)‖, 1), f the root force
  double acceleration_drift = 0.0;  ///< ‖q̈(end) − q̈(begin)‖ (rad/s²)
  double state_drift = 0.0;         ///< ‖(q, q̇)(end) − (q, q̇)(begin)‖ (rad, rad/s)
  /// (period index, ‖M − M of the period before‖_F / max(‖M‖_F, 1)) at phase 0, for periods 1, 2, 4, 8, ...
  std::vector<std::pair<long long, double>> period_changes;
  double min_clearance = std::numeric_limits<double>::infinity();  ///< m: all checked pairs, self pairs too
  std::string closest_pair;
  double min_world_clearance = std::numeric_limits<double>::infinity();  ///< m: to the obstacles alone
  std::string closest_obstacle_pair;
  double metric_norm = 0.0, force_norm = 0.0;  ///< ‖M(begin)‖_F and ‖f(begin)‖ of the root
  long long position_violations = 0, velocity_violations = 0, non_finite_steps = 0, fault_steps = 0;
  double wall_time_s = 0.0;
  /// Whether anonymous resident memory stayed the same from sample rssCheckedFrom() on.
  bool rssFlat() const;
  /// The first sample rssFlat() compares: rss_from_sample, or the last one if there are fewer.
  std::size_t rssCheckedFrom() const;
  /// Whether anything was counted that must not be, or the drift exceeds kDriftTolerance.
  bool failed() const;
  /// The reasons it failed, one per line.
  std::string failures() const;
};

/// Largest drift allowed between the two phase-0 states, of the root metric and force (relative, to at least 1) and of
/// (q, q̇) and q̈ in their units. Once the arm has settled into the world's period the run repeats, and what remains is
/// rounding (1e-16 to 1e-13 measured; the obstacles' positions at t and t + kT differ by about t·ε ≈ 1e-13 m at
/// t = 2000 s). The transient shrinks by about 0.3 per period: 1e-11 after 20 periods (the smoke test's settling),
/// far below rounding after 50 (the default). A drift that grows with the run (state accumulating somewhere) would
/// pass this bound over 10⁶ steps only if it grew by less than 1e-15 per step.
constexpr double kDriftTolerance = 1e-9;

/// The long run: tests/campaigns/panda_orbits.yaml for options.steps steps, progress(step) every steps/10 steps.
LongRunResult runLongRun(const LongRunOptions& options, const std::function<void(long long)>& progress = {});

/// The program: `random-worlds [--runs N] [--seed S] [--jobs J] [--csv FILE] [--without-avoidance] [--set P=V]...` or
/// `long-run [--steps N] [--settle N]`; program names it in the rerun commands it prints. Returns the exit code: 0 all checks
/// passed, 1 a check failed, 2 bad arguments.
int campaignMain(const std::vector<std::string>& args, const std::string& program, std::ostream& out,
                 std::ostream& err);

}  // namespace rmpkit::campaign
