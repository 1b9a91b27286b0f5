// rmpkit::live: the hand-over, the timing histogram, the safety monitor's rules, and live sessions of real
// configurations: no allocation per tick, a recorded session replayed by `rmpkit run` bit for bit, a leaf that gets
// slow (overruns), a device whose faults are scripted by time (lost, stale, NaN, hold, re-arm), the brake, and the
// real-time set-up's one warning when the process may not.
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmpkit/configuration.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "rmpkit/live/handover.hpp"
#include "rmpkit/live/live_loop.hpp"
#include "rmpkit/live/timing.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;
using namespace rmpkit::live;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A point in the plane with a mission target, damping and the test plugins.
std::string pointConfig(const std::string& extra_leaves, const std::string& input, double dt) {
  return std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "/rmpkit_live_devices.so, " + RMPKIT_TEST_PLUGIN_DIR +
         "/rmpkit_test_kinds.so]\n"
         "space: {dim: 2, q0: [0, 0], qd0: [0.3, 0]}\n"
         "tree:\n  point:\n    type: map/identity\n    children:\n"
         "      reach: {type: rmp/position_target, mission: true, params: {goal: [1.0, 0.5], k_p: 4, k_d: 4, m: 1}}\n" +
         extra_leaves + "input: " + input + "\nsimulation: {duration: 10, dt: " + std::to_string(dt) + "}\n";
}

std::vector<std::string> eventTexts(const LiveResult& result) {
  std::vector<std::string> out;
  for (const auto& e : result.events) out.push_back(std::string(safetyEventName(e.kind)) + ":" + safetyCauseName(e.cause));
  return out;
}

}  // namespace

TEST_CASE("a SeqLock hands over whole samples between threads, never a torn one", "[live]") {
  struct Sample {
    long long a, b, c, d;
  };
  SeqLock<Sample> lock;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (long long k = 1; !stop.load(); ++k) {
      lock.store(Sample{k, k, k, k});
      std::this_thread::sleep_for(std::chrono::microseconds(20));  // a fast device: 50 kHz
    }
  });
  long long torn = 0, read = 0, last = 0;
  bool monotonic = true;
  for (int i = 0; i < 200000; ++i) {
    Sample s{};
    if (!lock.load(s)) continue;
    ++read;
    if (s.a != s.b || s.b != s.c || s.c != s.d) ++torn;
    monotonic = monotonic && s.a >= last;
    last = s.a;
  }
  stop = true;
  writer.join();
  CHECK(torn == 0);
  CHECK(read > 1000);
  CHECK(monotonic);
}

TEST_CASE("the duration histogram gives quantiles within 1.6 % and the exact maximum", "[live]") {
  DurationHistogram h;
  CHECK(h.quantile(0.5) == 0.0);
  for (std::int64_t v = 1; v <= 100000; ++v) h.add(v);
  h.add(-5);  // counts as 0
  CHECK(h.count() == 100001);
  CHECK(h.max() == 100000);
  CHECK(h.quantile(0.5) == Approx(50000).epsilon(0.016));
  CHECK(h.quantile(0.99) == Approx(99000).epsilon(0.016));
  CHECK(h.quantile(1.0) == Approx(100000).epsilon(0.016));
  DurationHistogram small;
  for (int i = 0; i < 10; ++i) small.add(40);
  CHECK(small.quantile(0.99) == 40.0);  // exact below 64 ns
}

TEST_CASE("the safety monitor latches a fault until the dead-man is released and pressed again", "[live]") {
  SafetyMonitor monitor(3);
  DeviceState d;
  auto tick = [&](long long k, bool failed = false, long long missed = 0) {
    return monitor.observe(TickObservation{k, 0.01 * k, failed, &d, missed});
  };
  CHECK(tick(0));  // no device yet
  CHECK(monitor.cause() == SafetyCause::NoDevice);
  d.connected = true;
  d.deadman = true;
  CHECK(tick(1));  // connected, but nobody pressed the dead-man since
  CHECK(monitor.waitingForArm());
  d.arm_presses = 1;
  CHECK_FALSE(tick(2));
  d.connected = false;
  CHECK(tick(3));
  CHECK(monitor.cause() == SafetyCause::DeviceLost);
  d.arm_presses = 2;  // a press while the device is gone does not count
  CHECK(tick(4));
  d.connected = true;
  CHECK(tick(5));
  d.deadman = false;
  d.arm_presses = 3;  // counted, but not held
  CHECK(tick(6));
  d.deadman = true;
  CHECK_FALSE(tick(7));
  d.stale = true;
  CHECK(tick(8));
  CHECK(monitor.cause() == SafetyCause::Stale);
  d.stale = false;
  d.non_finite = true;
  CHECK(tick(9));
  CHECK(monitor.cause() == SafetyCause::NonFinite);
  d.non_finite = false;
  d.arm_presses = 4;
  CHECK_FALSE(tick(10));
  CHECK_FALSE(tick(11, false, 2));
  CHECK(tick(12, false, 3));  // three missed deadlines in a row
  CHECK(monitor.cause() == SafetyCause::Overrun);
  d.arm_presses = 5;
  CHECK_FALSE(tick(13));
  d.hold = true;
  CHECK(tick(14));
  CHECK(monitor.cause() == SafetyCause::Hold);
  CHECK_FALSE(monitor.waitingForArm());
  d.hold = false;
  CHECK_FALSE(tick(15));  // the hold is no fault: released, it goes on
  std::vector<std::string> kinds;
  for (const auto& e : monitor.events()) kinds.push_back(std::string(safetyEventName(e.kind)) + ":" + safetyCauseName(e.cause));
  CHECK(kinds == std::vector<std::string>{"fault:no_device", "cleared:no_device", "resumed:no_device", "fault:device_lost",
                                          "cleared:device_lost", "resumed:device_lost", "fault:stale", "fault:non_finite",
                                          "cleared:non_finite", "resumed:non_finite", "fault:overrun", "cleared:overrun",
                                          "resumed:overrun", "hold_on:hold", "hold_off:hold"});
  // Without a device (a simulated operator) nothing re-arms: the safe state lasts.
  SafetyMonitor plain(0);
  CHECK(plain.observe(TickObservation{0, 0.0, true, nullptr, 100}));
  CHECK(plain.cause() == SafetyCause::InputFailed);
  CHECK(plain.observe(TickObservation{1, 0.01, false, nullptr, 100}));  // max_overruns 0: overruns never count
}

TEST_CASE("a live session of the free flyer's mission allocates nothing per tick, log and record written", "[live][allocation]") {
  LoadOptions load;
  load.overrides = {"simulation.stop_after_input=0"};
  const Configuration c = loadConfiguration(test::sourcePath("configs/inspection/free_flyer.yaml"), load);
  LiveOptions options;
  options.duration = test::sampleCount(2, 1) * 1.0;
  options.out_dir = test::scratchPath("live_allocation");
  std::size_t allocations = 0;
  long long counted = 0;
  // From the end of tick 0 (the log's header, the adapter's groups) to the end of the last tick, on the loop's
  // thread: other threads (the file writer) may allocate for themselves (under a heavy load the sanitizer pass once
  // counted 3 over all threads; this test alone counted 0).
  options.after_tick = [&](const LiveTick& tick) {
    if (tick.k > 0) allocations += test::stopCountingAllocations(), ++counted;
    test::startCountingAllocations(true);
  };
  const LiveResult result = runLive(c, options);
  test::stopCountingAllocations();
  REQUIRE(result.run.ok);
  CHECK(counted == result.ticks - 1);
  CHECK(allocations == 0);
  CHECK(result.ticks == std::llround(options.duration / 0.002) + 1);
  CHECK(result.run.stop_reason == "duration");
  CHECK(result.lateness.max_us >= result.lateness.p99_us);
  CHECK(result.lateness.p99_us >= result.lateness.median_us);
  const std::string summary = readFile(options.out_dir + "/summary.json");
  CHECK_THAT(summary, Catch::Contains("\"live\": {\"rate_hz\": 500") && Catch::Contains("\"missed_deadlines\": "));
  CHECK_THAT(summary, Catch::EndsWith("}}\n"));
  CHECK_THAT(readFile(options.out_dir + "/timing.csv"), Catch::StartsWith("tick,t,lateness_us,step_us,busy_us,missed,safe\n0,0,"));
  std::filesystem::remove_all(options.out_dir);
}

TEST_CASE("a recorded live session replays with rmpkit run and input/csv_replay bit for bit", "[live][replay]") {
  const Configuration c = loadConfiguration(test::sourcePath("configs/inspection/free_flyer.yaml"));
  LiveOptions options;
  options.duration = 1.5;  // the simulated operator pushes from 0.3 s on
  options.out_dir = test::scratchPath("live_replay");
  const LiveResult live = runLive(c, options);
  REQUIRE(live.run.ok);
  CHECK(live.replay_exact);
  const std::string record = readFile(options.out_dir + "/input.csv");
  CHECK_THAT(record, Catch::StartsWith("t,/tree/chart[0],/tree/chart[1],/tree/facing[0],/tree/facing[1],/tree/facing[2]\n0,0,"));
  std::istringstream rows(record);
  std::string row;
  std::getline(rows, row);
  long long pushed = 0, count = 0;
  while (std::getline(rows, row)) ++count, pushed += row.find_first_of("123456789", row.find(',')) != std::string::npos;
  CHECK(count == live.ticks);
  CHECK(pushed > 100);
  LoadOptions replay;
  replay.overrides = {"input={type: input/csv_replay, params: {file: " + options.out_dir + "/input.csv}}",
                      "simulation.duration=1.5", "simulation.stop_speed=0"};
  const RunResult run = runExperiment(loadConfiguration(test::sourcePath("configs/inspection/free_flyer.yaml"), replay), RunOptions{});
  REQUIRE(run.ok);
  CHECK(run.steps == live.run.steps);
  CHECK(run.final_q == live.run.final_q);  // exactly
  CHECK(run.final_qd == live.run.final_qd);
  CHECK((run.final_q - c.q0).norm() > 1e-3);  // it moved
  std::filesystem::remove_all(options.out_dir);
}

TEST_CASE("a leaf that gets slow: missed deadlines counted, and after max_overruns in a row the safe state", "[live][overrun]") {
  const std::string leaves =
      "      calm: {type: rmp/damping, params: {eta: 2.0, metric: 0.5}}\n"
      "      slow: {type: test/slow_leaf, params: {sleep: 0.005, from: 0.3, until: 0.6}}\n";
  const Configuration c = loadConfigurationFromString(pointConfig(leaves, "{type: test/constant_input, params: {value: [0, 0]}}", 0.002),
                                                      "slow.yaml", "");
  const NodeId reach = *c.tree->findNode("/tree/point/reach");
  LiveOptions options;
  options.duration = 1.5;
  options.max_overruns = 5;
  double speed_at_fault = -1.0, speed_end = 0.0;
  bool previous_safe = false, disabled_while_safe = true;
  options.after_tick = [&](const LiveTick& tick) {
    const auto& sim = static_cast<const SimulatedRobotInterface&>(tick.robot).robot();
    if (tick.safe && speed_at_fault < 0) speed_at_fault = sim.v().norm();
    if (previous_safe) disabled_while_safe = disabled_while_safe && !tick.controller.data().enabled(reach);
    previous_safe = tick.safe;
    speed_end = sim.v().norm();
  };
  const LiveResult result = runLive(c, options);
  REQUIRE(result.run.ok);
  CHECK(result.run.stop_reason == "duration");  // the loop went on
  CHECK(result.missed_deadlines >= 5);
  CHECK(result.max_consecutive_missed >= 5);
  CHECK(result.skipped_periods >= result.missed_deadlines);  // 5 ms ticks skip at least one 2 ms period each
  REQUIRE_FALSE(result.events.empty());
  CHECK(eventTexts(result).front() == "fault:overrun");
  CHECK(result.events.front().t == Approx(0.3 + 4 * 0.002).margin(0.0021));  // the fifth slow tick
  CHECK(result.safe_ticks > 300);  // from then to the end: no dead-man to re-arm a constant input
  CHECK(disabled_while_safe);
  CHECK(result.step.max_us > 5000);
  CHECK(speed_end < 0.5 * speed_at_fault);  // the damping brings it to rest
  CHECK_FALSE(result.replay_exact);
}

TEST_CASE("a device's faults scripted by time: lost, stale, NaN and hold each bring the safe state, logged with their times", "[live][device]") {
  const std::string input =
      "{type: test/scripted_device, params: {value: [0.5, -0.25], lost_from: 0.2, lost_until: 0.4, stale_from: 0.6, "
      "stale_until: 0.8, nan_from: 1.0, nan_until: 1.2, hold_from: 1.4, hold_until: 1.6, release_from: 1.7, "
      "release_until: 1.8}}";
  const Configuration c = loadConfigurationFromString(pointConfig("      calm: {type: rmp/damping}\n", input, 0.004), "device.yaml", "");
  LiveOptions options;
  options.duration = 2.0;
  options.out_dir = test::scratchPath("live_device");
  const LiveResult result = runLive(c, options);
  REQUIRE(result.run.ok);
  CHECK(eventTexts(result) == std::vector<std::string>{"fault:device_lost", "cleared:device_lost", "fault:stale",
                                                       "cleared:stale", "fault:non_finite", "cleared:non_finite",
                                                       "hold_on:hold", "hold_off:hold", "resumed:non_finite"});
  const double expected[] = {0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8};
  for (std::size_t i = 0; i < result.events.size() && i < 9; ++i)
    CHECK(result.events[i].t == Approx(expected[i]).margin(0.0041));  // seen at the tick the window opens or closes
  CHECK(result.safe_entries == 1);
  // u_H as recorded: the value, 0 from the first fault to the re-arm (a tick later: the state applies from the next
  // tick on), the value again after.
  std::istringstream rows(readFile(options.out_dir + "/input.csv"));
  std::string row;
  std::getline(rows, row);
  int wrong = 0;
  while (std::getline(rows, row)) {
    const double t = std::stod(row);
    const bool zero = row.substr(row.find(',')) == ",0,0";
    const bool safe_expected = t > 0.2 + 0.0041 && t <= 1.8 + 0.0041;
    const bool edge = std::fabs(t - 0.2) < 0.009 || std::fabs(t - 1.8) < 0.009;
    if (!edge && zero != safe_expected && !(t >= 1.7 && t < 1.8)) ++wrong;  // released dead-man: 0 as well
  }
  CHECK(wrong == 0);
  const std::string summary = readFile(options.out_dir + "/summary.json");
  CHECK_THAT(summary, Catch::Contains("{\"t\": 0.2") && Catch::Contains("\"event\": \"fault\", \"cause\": \"device_lost\"}"));
  CHECK_THAT(readFile(options.out_dir + "/events.csv"), Catch::StartsWith("t,tick,event,cause\n0.2"));
  std::filesystem::remove_all(options.out_dir);
}

TEST_CASE("the brake: q̈ = −v / brake_time in the safe state, for a tree that would otherwise coast", "[live][device]") {
  const Configuration c = loadConfigurationFromString(
      pointConfig("", "{type: test/scripted_device, params: {value: [0, 0], lost_from: 0.1, lost_until: 9}}", 0.004),
      "brake.yaml", "");
  std::vector<std::string> warnings;
  for (SafeBehaviour behaviour : {SafeBehaviour::MissionsOff, SafeBehaviour::Brake}) {
    LiveOptions options;
    options.duration = 1.0;
    options.safe = behaviour;
    options.brake_time = 0.2;
    options.warn = [&](const std::string& text) { warnings.push_back(text); };
    double speed_at_fault = -1.0;
    options.after_tick = [&](const LiveTick& tick) {
      if (tick.safe && speed_at_fault < 0) speed_at_fault = static_cast<const SimulatedRobotInterface&>(tick.robot).robot().v().norm();
    };
    const LiveResult result = runLive(c, options);
    REQUIRE(result.run.ok);
    const double speed = result.run.final_qd.norm();
    REQUIRE(speed_at_fault > 0.1);
    if (behaviour == SafeBehaviour::MissionsOff) {
      CHECK(speed == Approx(speed_at_fault).epsilon(1e-9));  // nothing left in the tree: it coasts
    } else {
      const double ticks = static_cast<double>(result.safe_ticks - 1);  // the last tick's command is not sent
      CHECK(speed == Approx(speed_at_fault * std::pow(1.0 - 0.004 / 0.2, ticks)).epsilon(1e-6));
    }
  }
  REQUIRE(warnings.size() >= 1);
  CHECK_THAT(warnings[0], Catch::Contains("the safe state (missions_off) would leave no policy in the tree") &&
                              Catch::Contains("use --safe brake"));
}

TEST_CASE("the real-time set-up: one warning naming what failed when the process may not, best effort", "[live][realtime]") {
  int pipe_fds[2];
  REQUIRE(pipe(pipe_fds) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // An ordinary user without an RLIMIT_RTPRIO and with a small RLIMIT_MEMLOCK (as root, the limits do not bind).
    const rlimit rtprio{0, 0}, memlock{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_RTPRIO, &rtprio);
    setrlimit(RLIMIT_MEMLOCK, &memlock);
    if (getuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(3);
    const RealTimeReport report = setUpRealTime(80);
    const std::string text = std::to_string(report.sched_fifo) + std::to_string(report.memory_locked) + report.warning;
    if (write(pipe_fds[1], text.data(), text.size()) < 0) _exit(4);
    _exit(0);
  }
  close(pipe_fds[1]);
  std::string text;
  char buffer[512];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof(buffer))) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK_THAT(text, Catch::StartsWith("00running without real-time guarantees, best effort: "));
  CHECK_THAT(text, Catch::Contains("SCHED_FIFO: Operation not permitted (needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at least 80"));
  CHECK_THAT(text, Catch::Contains("mlockall"));
  CHECK(std::count(text.begin(), text.end(), '\n') == 0);  // one line
}
