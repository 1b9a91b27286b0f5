// The campaigns in small (the full sizes: tools/run_campaigns.sh, docs/testing.md#campaigns): random worlds pass
// every check and reproduce per seed, the checks find penetrations when avoidance is off, the long run allocates
// nothing and does not drift; the random-world generator's placement; the command line's messages.
#include <algorithm>
#include <sstream>

#include <catch2/catch.hpp>

#include "campaign.hpp"
#include "random_world.hpp"

using namespace rmpkit;
using namespace rmpkit::campaign;
using namespace rmpkit::collision::test_helpers;

namespace {

/// What campaignMain printed and returned.
struct Outcome {
  int exit_code;
  std::string out, err;
};

Outcome runMain(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = campaignMain(args, "rmpkit_campaign", out, err);
  return {code, out.str(), err.str()};
}

/// Distance (m) of p to the segment from a to b.
double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + s * (b - a))).norm();
}

}  // namespace

TEST_CASE("random worlds: seeded runs pass every check, and a seed rerun alone gives its record", "[campaign]") {
  // Seed 6 penetrated (−0.38 mm) while map/collision kept only its 32 nearest pairs (docs/testing.md#campaigns);
  // with every pair kept, the default since, every seed must pass.
  RandomWorldsOptions options;
  options.seed = 1;
  options.runs = test::sampleCount(6, 1);  // the sanitizer pass: one world, its first 1.5 s (6 s take 80 s there)
  options.jobs = 2;
  if (test::sampleCount(1, 0) == 0) options.overrides = {"simulation.duration=1.5"};
  const std::vector<RunRecord> records = runRandomWorlds(options);
  REQUIRE(static_cast<int>(records.size()) == options.runs);
  for (const RunRecord& record : records) {
    INFO("seed " << record.seed << ": " << record.failures());
    CHECK_FALSE(record.failed());
    CHECK(record.obstacles >= 5);
    CHECK(record.min_world_clearance < 0.3);  // the obstacles are near the path: some come within the radius
  }
  // Records are in seed order whatever thread ran them, and one seed alone repeats its run bit for bit (the plain pass
  // only: a run takes about 50 s under the sanitizers, and the rerun adds no code path).
  if (test::sampleCount(1, 0) == 0) return;
  const RunRecord alone = runRandomWorld(records.back().seed, true);
  CHECK(alone.checksum == records.back().checksum);
  CHECK(alone.min_clearance == records.back().min_clearance);
  CHECK(alone.closest_pair == records.back().closest_pair);
}

TEST_CASE("random worlds without avoidance: penetrations are found, each with its seed and the command that reruns it",
          "[campaign]") {
  // The sanitizer pass: one run, its first 1.5 s (seed 3 penetrates at 1.26 s; 6 s take 45 s there).
  const bool quick = test::sampleCount(1, 0) == 0;
  std::vector<std::string> arguments = {"random-worlds", "--runs", quick ? "1" : "2", "--seed", "3", "--without-avoidance"};
  if (quick) arguments.insert(arguments.end(), {"--set", "simulation.duration=1.5"});
  const Outcome outcome = runMain(arguments);
  INFO(outcome.out << outcome.err);
  CHECK(outcome.exit_code == 1);
  CHECK_THAT(outcome.out, Catch::Contains("FAIL seed 3: penetration: -"));
  CHECK_THAT(outcome.out, Catch::Contains("\n  rerun: rmpkit_campaign random-worlds --runs 1 --seed 3 --without-avoidance" +
                                          std::string(quick ? " --set 'simulation.duration=1.5'" : "") + "\n"));
  CHECK_THAT(outcome.out, Catch::Contains("result:                   FAIL ("));
  // The same through --set, which reaches every run and its rerun command (the plain pass only: without avoidance
  // every step measures many overlapping pairs, about 45 s a run under the sanitizers).
  if (test::sampleCount(1, 0) == 0) return;
  const Outcome by_set = runMain({"random-worlds", "--runs", "1", "--seed", "3", "--set", "tree.collision.avoid.weight=0"});
  CHECK(by_set.exit_code == 1);
  CHECK_THAT(by_set.out, Catch::Contains("FAIL seed 3: penetration: -"));
  CHECK_THAT(by_set.out,
             Catch::Contains("\n  rerun: rmpkit_campaign random-worlds --runs 1 --seed 3 --set 'tree.collision.avoid.weight=0'\n"));
}

TEST_CASE("long run: moving obstacles, no allocation in the steps, flat memory, no drift at the same phase",
          "[campaign]") {
  // Settled for 20 periods of 2000 steps, then compared over two. Not fewer in the quick (sanitizer) pass: the
  // transient shrinks by about 0.3 per period and is at the tolerance after 16 (docs/testing.md#campaigns).
  LongRunOptions options;
  options.steps = 44000;
  options.settle_steps = options.steps - 4000;
  // Under AddressSanitizer the anonymous memory grows by 16-20 KiB between steps 4400 and 8800 with no allocation
  // (measured; the plain build's does not change from step 0): the shadow of stack and pages the transient first
  // reaches. Flat from the second sample there.
#if defined(__SANITIZE_ADDRESS__)
  options.memory_settle_samples = 2;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  options.memory_settle_samples = 2;
#endif
#endif
  const LongRunResult result = runLongRun(options);
  INFO(result.failures());
  CHECK(result.allocations == 0);
  CHECK(result.rss_kib.size() == 11);
  CHECK(result.rssFlat());
  CHECK(result.period_steps == 2000);
  CHECK(result.begin_step == options.settle_steps);
  CHECK(result.end_step == options.steps - 2000);
  CHECK(result.metric_drift < kDriftTolerance);
  CHECK(result.acceleration_drift < kDriftTolerance);
  CHECK(result.state_drift < kDriftTolerance);
  CHECK(result.min_clearance > 0.0);
  CHECK(result.min_clearance < 0.3);  // the obstacles come within the avoidance's radius
  CHECK_FALSE(result.failed());
  // The arm moves with the obstacles: the root metric at phase 0 changed from period 0 to period 1.
  REQUIRE_FALSE(result.period_changes.empty());
  CHECK(result.period_changes.front().second > 1e-6);
}

TEST_CASE("long run: memory is flat only when no sample from the settled one on differs, and the failure lists them",
          "[campaign]") {
  LongRunResult result;
  result.rss_kib = {{0, 100}, {10, 104}, {20, 108}, {30, 108}};
  result.rss_from_sample = 1;
  CHECK_FALSE(result.rssFlat());
  CHECK_THAT(result.failures(), Catch::Contains("resident memory changed after the sample at step 10: KiB (step) "
                                                "100 (0) 104 (10) 108 (20) 108 (30)"));
  result.rss_from_sample = 2;
  CHECK(result.rssFlat());
  CHECK_THAT(result.failures(), !Catch::Contains("resident memory"));
  result.rss_kib.back().second = 107;  // a fall is a change too
  CHECK_FALSE(result.rssFlat());
}

TEST_CASE("random worlds: obstacle centres lie within the distance of the hand's path, clear of start and target",
          "[campaign]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  const Eigen::Vector3d a(0.3, -0.3, 0.4), b(0.5, 0.3, 0.6);
  std::mt19937 rng(7);
  const auto centre = nearSegment(a, b, kNearPath);
  double farthest = 0.0;
  for (int i = 0; i < 2000; ++i) farthest = std::max(farthest, distanceToSegment(centre(rng), a, b));
  CHECK(farthest <= kNearPath);
  CHECK(farthest > 0.9 * kNearPath);  // they fill the whole tube
  Eigen::VectorXd start = readyPose(), goal = readyPose();
  goal[0] += 0.8;
  RandomWorldSpec spec;
  spec.count = 12;
  spec.centre = nearSegment(handPosition(*robot, start), handPosition(*robot, goal), kNearPath);
  spec.keep_clear = {start, goal};
  spec.margin = 0.05;
  const RandomWorld world = randomWorld(rng, robot, spec);
  CHECK(world.entries.size() == world.world.obstacles.size());
  CHECK(world.world.obstacles.size() == 13);  // the floor and 12
  const auto map = makeMap(robot, world.world, "{self_collision: false}");
  CHECK(clearanceAt(*map, *robot, start) > spec.margin);
  CHECK(clearanceAt(*map, *robot, goal) > spec.margin);
}

TEST_CASE("the campaign's command line: bad arguments by their message, exit code 2", "[campaign]") {
  const std::string usage =
      "usage: rmpkit_campaign random-worlds [--runs N] [--seed S] [--jobs J] [--csv FILE] [--without-avoidance]\n"
      "                                     [--set PATH=VALUE]...\n"
      "       rmpkit_campaign long-run [--steps N] [--settle N]\n";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "expected a mode, random-worlds or long-run"},
      {{"walk"}, "unknown mode 'walk'; expected random-worlds or long-run"},
      {{"random-worlds", "--runs", "0"}, "--runs: expected a whole number from 1 to 1000000; got '0'"},
      {{"random-worlds", "--runs", "12x"}, "--runs: expected a whole number from 1 to 1000000; got '12x'"},
      {{"random-worlds", "--seed", "-1"}, "--seed: expected a whole number from 0 to 4294967295; got '-1'"},
      {{"random-worlds", "--jobs", "1000"}, "--jobs: expected a whole number from 1 to 256; got '1000'"},
      {{"random-worlds", "--seed", "4294967295", "--runs", "2"},
       "--seed 4294967295 with --runs 2: the last seed would pass 4294967295"},
      {{"random-worlds", "--runs"}, "--runs: expected a value after it"},
      {{"random-worlds", "--steps", "3"}, "random-worlds: unknown option '--steps'"},
      {{"long-run", "--steps", ""}, "--steps: expected a whole number from 1 to 10000000000; got ''"},
      {{"long-run", "--without-avoidance"}, "long-run: unknown option '--without-avoidance'"},
  };
  for (const auto& [args, message] : cases) {
    const Outcome outcome = runMain(args);
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK(outcome.err == "rmpkit_campaign: " + message + "\n" + usage);
    CHECK(outcome.out.empty());
  }
  const Outcome bad_set = runMain({"random-worlds", "--set", "tree.collision.params.nope=1"});
  CHECK(bad_set.exit_code == 2);
  CHECK_THAT(bad_set.err, Catch::StartsWith("rmpkit_campaign: --set tree.collision.params.nope=1: error: "
                                            "/tree/collision (map/collision): unknown parameter 'nope'\n"));
  CHECK(bad_set.out.empty());
  const Outcome short_run = runMain({"long-run", "--steps", "5000", "--settle", "3000"});
  CHECK(short_run.exit_code == 2);
  CHECK(short_run.err ==
        "rmpkit_campaign: --steps 5000: too few to compare two periods after 3000 steps of settling (--settle)\n");
}
