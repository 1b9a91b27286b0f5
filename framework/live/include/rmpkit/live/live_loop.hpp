// The live loop: a configuration's controller paced by the wall clock at its control rate, driving a robot (the
// simulated one by default) until a stop request (Ctrl-C), a duration, or the input source is done; with the safe
// state of rmpkit/live/safety.hpp and every session recorded (log.csv and summary.json as for `rmpkit run`, the
// operator's input per tick as input/csv_replay reads it, the timing of every tick, the safety events).
//
//   rmpkit::Configuration config = rmpkit::loadConfiguration("configs/inspection/free_flyer.yaml");
//   rmpkit::live::LiveOptions options;
//   options.out_dir = "out/live";
//   rmpkit::live::LiveResult result = rmpkit::live::runLive(config, options);
//
// Per tick k (deadline start + j·dt on CLOCK_MONOTONIC, slept to with clock_nanosleep(TIMER_ABSTIME)): read the robot,
// the controller's step at t = k·dt (in the safe state: mission nodes off, u_H = 0, the adapter paused), the recorder,
// the stop rules, the command, the safety monitor. A tick that ends after the next deadline misses it; the loop then
// goes on at the next grid point still ahead (the periods skipped are counted), so session time t = k·dt falls behind
// the wall clock by them. Nothing in a tick allocates or throws.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rmpkit/configuration.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/experiments/recorder.hpp"
#include "rmpkit/live/live_frame.hpp"
#include "rmpkit/live/robot_interface.hpp"
#include "rmpkit/live/safety.hpp"
#include "rmpkit/live/timing.hpp"

namespace rmpkit::live {

/// What a test sees after every tick (on the control thread).
struct LiveTick {
  long long k;                 ///< tick index
  double t;                    ///< s, k · dt
  bool safe;                   ///< the next tick runs in the safe state
  SafetyCause cause;           ///< why
  const Controller& controller;
  const RobotInterface& robot;
};

/// How to run a live session.
struct LiveOptions {
  double duration = 0.0;        ///< s of session time (ticks · dt); 0: until stopped or the input source is done
  SafeBehaviour safe = SafeBehaviour::MissionsOff;
  double brake_time = 0.5;      ///< s: time constant of SafeBehaviour::Brake
  long long max_overruns = 10;  ///< deadlines missed in a row that bring the safe state (0: never)
  bool realtime = true;         ///< try SCHED_FIFO and mlockall (otherwise one warning, best effort)
  int priority = 80;            ///< SCHED_FIFO priority, 1–99
  std::string out_dir;          ///< created if missing; empty: write nothing
  const std::atomic<bool>* stop = nullptr;  ///< set (by a signal handler) to end the session after the tick under way
  int status_fd = -1;           ///< a terminal to redraw the status line on every status_period s (-1: none)
  double status_period = 0.25;  ///< s
  /// The command that replays the session of length t_end (s) offline (summary.json, replay.sh); empty: none.
  std::function<std::string(double t_end)> replay_command;
  std::function<void(const std::string&)> warn;   ///< one-line warnings at set-up (default: none)
  std::function<void(const LiveTick&)> after_tick;  ///< called after every tick, or empty (tests)
  SeqLock<LiveFrame>* frames = nullptr;  ///< a frame stored after every tick for a viewer (the live page), or null
};

/// Median, 99th percentile and maximum of a per-tick duration (µs).
struct DurationSummary {
  double median_us = 0.0, p99_us = 0.0, max_us = 0.0;
};

/// How a live session went.
struct LiveResult {
  RunResult run;                     ///< as `rmpkit run` reports it (final_q: the state at the last step)
  RealTimeReport realtime;
  double rate_hz = 0.0;              ///< 1 / dt
  long long ticks = 0;               ///< control steps taken (run.steps + 1: the last one is not integrated)
  std::uint64_t missed_deadlines = 0;    ///< ticks that ended after the next deadline
  std::uint64_t skipped_periods = 0;     ///< grid points left out after missed deadlines
  long long max_consecutive_missed = 0;
  DurationSummary lateness;          ///< wake-up time − deadline
  DurationSummary step;              ///< the controller's step (with the safe state's work)
  DurationSummary busy;              ///< the whole tick: read, step, record, command, bookkeeping
  long long safe_ticks = 0;          ///< ticks run in the safe state
  long long safe_entries = 0;        ///< times the safe state began
  std::vector<SafetyEvent> events;
  std::uint64_t dropped_events = 0;  ///< events past the monitor's capacity
  bool record_complete = true;       ///< input.csv holds every tick (no row was dropped)
  bool replay_exact = true;          ///< complete and no safe tick: the replay reproduces the trajectory bit for bit
};

/// Runs a live session of the configuration on robot (null: the simulated robot at q0, qd0). Throws Error for set-up
/// problems (an output file that cannot be written); a failure during the session ends it with run.ok = false.
LiveResult runLive(const Configuration& configuration, const LiveOptions& options, RobotInterface* robot = nullptr);

/// The live section of summary.json as a JSON object's text (replay_command: empty for none).
std::string liveSummaryJson(const LiveResult& result, const LiveOptions& options, const std::string& replay_command);

}  // namespace rmpkit::live
