#include "rmpkit/live/live_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <memory>
#include <optional>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "rmpkit/live/status_line.hpp"
#include "live_files.hpp"
#include "session_files.hpp"

namespace rmpkit::live {
namespace {

/// The stop rules of a live session: the configuration's, less the "settled" rule (a robot at rest waits for its
/// operator; a live session does not end there).
SimulationSettings liveStopSettings(const SimulationSettings& settings) {
  SimulationSettings live = settings;
  live.stop_speed = 0.0;
  return live;
}

bool hasNonMissionLeaf(const RmpTree& tree) {
  for (const TreeNode& node : tree.nodes())
    if (node.kind == TreeNode::Kind::Leaf && !node.initial.mission && node.initial.enabled) return true;
  return false;
}

DurationSummary summaryOf(const DurationHistogram& h) {
  return DurationSummary{h.quantile(0.5) / 1e3, h.quantile(0.99) / 1e3, static_cast<double>(h.max()) / 1e3};
}

/// Everything one session holds; made (and allocated) once before the first tick.
class LiveSession {
 public:
  LiveSession(const Configuration& configuration, const LiveOptions& options, RobotInterface* robot)
      : configuration_(configuration), options_(options), controller_(configuration),
        recorder_(configuration, options.out_dir), stop_rules_(liveStopSettings(configuration.simulation)),
        monitor_(options.max_overruns),
        safe_state_(configuration.mission_nodes, options.safe, options.brake_time, static_cast<int>(configuration.qd0.size())),
        groups_(StatusGroups::of(configuration)),
        device_(dynamic_cast<const DeviceInput*>(configuration.input.get())),
        dt_(configuration.simulation.dt), period_ns_(static_cast<std::int64_t>(std::llround(dt_ * 1e9))) {
    if (robot == nullptr) {
      simulated_ = std::make_unique<SimulatedRobotInterface>(configuration, dt_);
      robot = simulated_.get();
    }
    robot_ = robot;
    if (robot_->nq() != configuration.q0.size() || robot_->nv() != configuration.qd0.size())
      throw Error("error: the robot interface has nq " + std::to_string(robot_->nq()) + ", nv " +
                  std::to_string(robot_->nv()) + "; the configuration's robot has nq " +
                  std::to_string(configuration.q0.size()) + ", nv " + std::to_string(configuration.qd0.size()));
    if (options.safe == SafeBehaviour::MissionsOff && options.warn && !hasNonMissionLeaf(*configuration.tree))
      options.warn("the safe state (missions_off) would leave no policy in the tree: every leaf is a mission policy, "
                   "so the robot would keep its velocity there; use --safe brake");
    if (device_ != nullptr)  // the controller hands its workspaces out const; starting the device is set-up's one change
      device_->start(const_cast<Workspace*>(controller_.inputWorkspace()));
    q_ = configuration.q0;
    v_ = configuration.qd0;
    zero_u_ = Eigen::VectorXd::Zero(controller_.inputDim());
    if (!options.out_dir.empty()) files_ = std::make_unique<SessionFiles>(options.out_dir, inputHeader(configuration));
    if (options.status_fd >= 0)
      status_ = std::make_unique<StatusPrinter>(snapshot_, groups_, options.status_fd, options.status_period);
    step_limit_ = options.duration > 0.0 ? std::llround(options.duration / dt_) : -1;
    if (options.frames != nullptr) setUpFrames();
  }

  LiveResult run();

 private:
  const char* stepTick(long long k, double t);
  void control(double t) noexcept;
  void afterTick(long long k, double t, std::int64_t wake, std::int64_t step_end, std::int64_t deadline, bool last);
  void publish(long long k, double t, std::int64_t wake) noexcept;
  void publishFrame(long long k, double t) noexcept;
  void setUpFrames();
  void finish(LiveResult& result, std::int64_t start);

  const Configuration& configuration_;
  const LiveOptions& options_;
  Controller controller_;
  Recorder recorder_;
  StopRules stop_rules_;
  SafetyMonitor monitor_;
  SafeState safe_state_;
  StatusGroups groups_;
  const DeviceInput* device_;
  DeviceState device_state_;
  std::unique_ptr<SimulatedRobotInterface> simulated_;
  RobotInterface* robot_ = nullptr;
  std::unique_ptr<SessionFiles> files_;
  SeqLock<StatusSnapshot> snapshot_;
  std::unique_ptr<StatusPrinter> status_;
  Eigen::VectorXd q_, v_, zero_u_;
  double dt_;
  std::int64_t period_ns_, start_ns_ = 0;
  long long step_limit_ = -1, consecutive_missed_ = 0, safe_ticks_ = 0, safe_entries_ = 0;
  std::uint64_t missed_ = 0, skipped_ = 0;
  long long max_consecutive_ = 0;
  std::size_t events_written_ = 0;
  bool row_overflow_ = false;
  DurationHistogram lateness_, step_, busy_;
  RunResult run_;
  // The viewer's frame (options.frames): the mission nodes, each one's P channel (-1: none), the maps that report.
  std::vector<NodeId> frame_missions_, frame_maps_;
  std::vector<int> frame_p_channel_;
  LiveFrame frame_;
};

void LiveSession::setUpFrames() {
  const RmpTree& tree = *configuration_.tree;
  const auto& names = controller_.adapterChannelNames();
  for (NodeId id : configuration_.mission_nodes) {
    if (frame_missions_.size() == static_cast<std::size_t>(LiveFrame::kMaxMissions)) break;
    frame_missions_.push_back(id);
    const auto at = std::find(names.begin(), names.end(), "P" + tree.node(id).path);
    frame_p_channel_.push_back(at == names.end() ? -1 : static_cast<int>(at - names.begin()));
  }
  for (std::size_t i = 1; i < tree.nodes().size(); ++i)
    if (tree.nodes()[i].kind == TreeNode::Kind::TaskMap && tree.nodes()[i].reporting)
      frame_maps_.push_back(static_cast<NodeId>(i));
}

/// The tick's state for the viewer: q, the mission weights and P, u_H, the closest pair, the safe state.
void LiveSession::publishFrame(long long k, double t) noexcept {
  LiveFrame& f = frame_;
  const TreeData& data = controller_.data();
  f.tick = k;
  f.t = t;
  f.nq = static_cast<int>(std::min<Eigen::Index>(q_.size(), LiveFrame::kMaxQ));
  for (int i = 0; i < f.nq; ++i) f.q[i] = q_[i];
  const Eigen::VectorXd& channels = controller_.adapterChannels();
  f.missions = static_cast<int>(frame_missions_.size());
  for (int m = 0; m < f.missions; ++m) {
    f.w[m] = data.weight(frame_missions_[static_cast<std::size_t>(m)]);
    const int c = frame_p_channel_[static_cast<std::size_t>(m)];
    f.P[m] = c >= 0 && c < channels.size() ? channels[c] : std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::VectorXd& u = controller_.input();
  f.nu = static_cast<int>(std::min<Eigen::Index>(u.size(), LiveFrame::kMaxInput));
  for (int i = 0; i < f.nu; ++i) f.u[i] = u[i];
  f.clearance = std::numeric_limits<double>::quiet_NaN();
  f.has_witness = false;
  StepMetric metrics[8];
  for (NodeId id : frame_maps_) {
    if (data.status(id) != NodeStatus::Active && data.status(id) != NodeStatus::NoContribution) continue;
    const int n = configuration_.tree->node(id).reporting->stepMetrics(data.workspace(id), metrics, 8);
    for (int j = 0; j < n; ++j) {
      const StepMetric& m = metrics[j];
      if (m.key == nullptr || std::strcmp(m.key, "min_clearance_m") != 0) continue;
      if (!std::isnan(f.clearance) && m.value >= f.clearance) continue;
      f.clearance = m.value;
      f.has_witness = m.witness[0] != nullptr && m.witness[1] != nullptr;
      for (int i = 0; f.has_witness && i < 3; ++i) f.witness[i] = (*m.witness[0])[i], f.witness[3 + i] = (*m.witness[1])[i];
    }
  }
  f.safe = monitor_.safe();
  f.waiting_for_arm = monitor_.waitingForArm();
  f.cause = static_cast<int>(monitor_.cause());
  options_.frames->store(f);
}

void LiveSession::control(double t) noexcept {
  // The safe state is decided at the end of the previous tick and applied before the pushforward, which reads the
  // enabled flags.
  const bool safe = monitor_.safe();
  if (safe && !safe_state_.active()) {
    safe_state_.enter(controller_);
    ++safe_entries_;
  } else if (!safe && safe_state_.active()) {
    safe_state_.leave(controller_);
  }
  controller_.pushforward(q_, v_, t);
  controller_.readInput();  // the source updates every tick, also in the safe state: its device state stays fresh
  if (safe) {
    // u_H = 0 for the leaves and the record: the controller's own way to give it from outside, for this step only.
    controller_.setInput(zero_u_);
    controller_.readInput();
    controller_.useInputSource();
    ++safe_ticks_;
  }
  controller_.evaluateLeaves();
  if (!safe) controller_.adapt();  // paused in the safe state: its weights wait for the operator
  controller_.resolve();
}

/// One tick's control step and record; returns why the session ends after it, or null.
const char* LiveSession::stepTick(long long k, double t) {
  if (!robot_->read(q_, v_)) return "robot_read_failed";
  control(t);
  recorder_.record(k, t, q_, v_, controller_);
  if (files_) {
    RowBuilder row;
    row.number(t);
    const Eigen::VectorXd& u = controller_.input();
    for (Eigen::Index i = 0; i < u.size(); ++i) row.comma().number(u[i]);
    row_overflow_ = !row.end() || row_overflow_;
    files_->push(SessionFiles::kInput, row);
  }
  if (device_ != nullptr) {
    try {
      device_state_ = device_->deviceState(controller_.inputWorkspace());
    } catch (...) {
      device_state_ = DeviceState{};  // a device that cannot say how it is counts as gone
    }
  }
  const SimulationSettings& simulation = configuration_.simulation;
  if (simulation.max_faults >= 0 &&
      recorder_.partial().fault_events > static_cast<unsigned long long>(simulation.max_faults)) {
    run_.ok = false;
    return "too_many_faults";
  }
  if (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) return "stopped";
  if (step_limit_ >= 0 && k >= step_limit_) return "duration";
  if (const char* reason = stop_rules_.check(t, v_, controller_.inputFinished())) return reason;
  return nullptr;
}

void LiveSession::publish(long long k, double t, std::int64_t wake) noexcept {
  StatusSnapshot s;
  s.tick = k;
  s.t = t;
  s.wall_ns = wake - start_ns_;
  s.missed = missed_;
  s.safe = monitor_.safe();
  s.waiting_for_arm = monitor_.waitingForArm();
  s.cause = monitor_.cause();
  s.has_device = device_ != nullptr;
  s.connected = device_state_.connected;
  s.deadman = device_state_.deadman;
  groups_.fill(controller_.data(), s);
  snapshot_.store(s);
}

/// Timing, the safety monitor, the record of the tick and its events, the status and the test hook.
void LiveSession::afterTick(long long k, double t, std::int64_t wake, std::int64_t step_end, std::int64_t deadline,
                            bool last) {
  const std::int64_t end = monotonicNanoseconds();
  const bool missed = !last && end > deadline + period_ns_;
  if (missed) {
    ++missed_;
    max_consecutive_ = std::max(max_consecutive_, ++consecutive_missed_);
  } else {
    consecutive_missed_ = 0;
  }
  lateness_.add(wake - deadline);
  step_.add(step_end - wake);
  busy_.add(end - wake);
  TickObservation observation{k, t, controller_.faults().input_failed, device_ ? &device_state_ : nullptr,
                              consecutive_missed_};
  monitor_.observe(observation);
  if (files_) {
    RowBuilder row;
    row.integer(k).comma().number(t).comma().number(static_cast<double>(wake - deadline) / 1e3).comma();
    row.number(static_cast<double>(step_end - wake) / 1e3).comma().number(static_cast<double>(end - wake) / 1e3);
    row.comma().integer(missed ? 1 : 0).comma().integer(safe_state_.active() ? 1 : 0).end();
    files_->push(SessionFiles::kTiming, row);
    const auto& events = monitor_.events();
    for (; events_written_ < events.size(); ++events_written_) {
      const SafetyEvent& e = events[events_written_];
      RowBuilder event;
      event.number(e.t).comma().integer(e.tick).comma().text(safetyEventName(e.kind)).comma();
      event.text(safetyCauseName(e.cause)).end();
      files_->push(SessionFiles::kEvents, event);
    }
  }
  publish(k, t, wake);
  if (options_.frames != nullptr) publishFrame(k, t);
  if (options_.after_tick)
    options_.after_tick(LiveTick{k, t, monitor_.safe(), monitor_.cause(), controller_, *robot_});
}

LiveResult LiveSession::run() {
  LiveResult result;
  if (options_.realtime) {
    result.realtime = setUpRealTime(options_.priority);
    if (!result.realtime.warning.empty() && options_.warn) options_.warn(result.realtime.warning);
  }
  run_.stop_reason = "duration";
  // The first deadline a period ahead: the set-up's last page faults are not the first tick's lateness.
  start_ns_ = monotonicNanoseconds() + period_ns_;
  long long k = 0, grid = 0;
  for (;; ++k) {
    const std::int64_t deadline = start_ns_ + grid * period_ns_;
    sleepUntil(deadline, options_.stop);  // woken early by a stop request: the last tick runs at once
    const std::int64_t wake = monotonicNanoseconds();
    const double t = static_cast<double>(k) * dt_;
    const char* reason = stepTick(k, t);
    const std::int64_t step_end = monotonicNanoseconds();
    if (reason != nullptr) {
      // Like `rmpkit run`, the last step's command is not sent: the final state is the one it was computed at.
      run_.stop_reason = reason;
      afterTick(k, t, wake, step_end, deadline, true);
      break;
    }
    if (!robot_->write(safe_state_.command(controller_, v_))) {
      run_.ok = false;
      run_.stop_reason = simulated_ ? "non_finite_state" : "robot_write_failed";
      afterTick(k, t, wake, step_end, deadline, true);
      break;
    }
    afterTick(k, t, wake, step_end, deadline, false);
    const std::int64_t now = monotonicNanoseconds();
    const long long next = std::max<long long>(grid + 1, (now - start_ns_) / period_ns_ + 1);  // the next grid point ahead
    skipped_ += static_cast<std::uint64_t>(next - grid - 1);
    grid = next;
  }
  if (options_.realtime) tearDownRealTime(result.realtime);
  result.ticks = k + 1;
  finish(result, start_ns_);
  return result;
}

void LiveSession::finish(LiveResult& result, std::int64_t start) {
  status_.reset();
  RunResult& run = run_;
  run.steps = result.ticks - 1;
  run.t_end = static_cast<double>(result.ticks - 1) * dt_;
  run.wall_time_s = static_cast<double>(monotonicNanoseconds() - start) / 1e9;
  if (simulated_) {
    run.joint_limit_violations = simulated_->robot().limitViolations();
    run.max_limit_violation = simulated_->robot().maxLimitViolation();
  }
  run.final_q = q_;
  run.final_qd = v_;
  result.rate_hz = 1.0 / dt_;
  result.missed_deadlines = missed_;
  result.skipped_periods = skipped_;
  result.max_consecutive_missed = max_consecutive_;
  result.lateness = summaryOf(lateness_);
  result.step = summaryOf(step_);
  result.busy = summaryOf(busy_);
  result.safe_ticks = safe_ticks_;
  result.safe_entries = safe_entries_;
  result.events = monitor_.events();
  result.dropped_events = monitor_.droppedEvents();
  if (files_) {
    files_->close();
    result.record_complete = files_->dropped(SessionFiles::kInput) == 0 && !row_overflow_;
  }
  result.replay_exact = result.record_complete && safe_ticks_ == 0;
  recorder_.finish(controller_, run);
  result.run = run;
  if (!options_.out_dir.empty()) writeLiveFiles(options_.out_dir, result, options_);
}

}  // namespace

LiveResult runLive(const Configuration& configuration, const LiveOptions& options, RobotInterface* robot) {
  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);
  LiveSession session(configuration, options, robot);
  return session.run();
}

}  // namespace rmpkit::live
