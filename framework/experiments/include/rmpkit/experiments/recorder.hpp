// The recorder of a run: what a controller's steps did, written as log.csv (one row every outputs.log_every steps)
// and summarised (targets reached, the task maps' figures such as the smallest clearance, faults) for summary.json.
// It reads the controller after each step and never changes it.
#pragma once

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/experiments/reporting.hpp"

namespace rmpkit {

/// How close a target leaf (a leaf with a GoalPolicy) got to its goal.
struct TargetResult {
  std::string path;                     ///< tree path of the leaf
  double final_error = 0.0;             ///< goal error at the last step (m, rad or the space's units)
  double tolerance = 0.0;               ///< the leaf's reach tolerance (same units)
  std::optional<double> reach_time_s;   ///< s: from then on the error stayed within tolerance; empty if it never settled
  std::vector<double> goal;             ///< the goal x + d in the parent's coordinates at the last step; empty if unknown
};

/// A figure task maps report every step (MapReporting::stepMetrics), combined over the run.
struct RunMetric {
  std::string key;                 ///< summary key, e.g. "min_clearance_m"
  double value = 0.0;              ///< min, max or mean over the steps that reported it (the key's unit)
  long long steps = 0;             ///< steps that reported it
  std::string label_key;           ///< e.g. "closest_pair", or empty
  std::vector<std::string> label;  ///< the names kept with the extreme value (empty without label_key)
};

/// How a run ended.
struct RunResult {
  bool ok = true;                        ///< false: the run failed (the outputs still hold what it had)
  std::string stop_reason;               ///< "duration", "settled", "input_done", "non_finite_state", "too_many_faults"
  long long steps = 0;                   ///< control steps taken
  double t_end = 0.0;                    ///< s
  double wall_time_s = 0.0;              ///< s
  unsigned long long fault_events = 0;   ///< leaf/map faults summed over steps (NaN, Inf, failure, exception)
  long long joint_limit_violations = 0;  ///< (step, joint) pairs outside the URDF limits
  double max_limit_violation = 0.0;      ///< largest excursion beyond a limit (rad or m)
  long long pseudo_inverse_steps = 0;    ///< steps resolved by the pseudo-inverse
  double max_condition_number = 1.0;     ///< largest condition estimate seen
  Eigen::VectorXd final_q, final_qd;
  std::vector<TargetResult> targets;     ///< one per target leaf, in tree order
  std::vector<RunMetric> metrics;        ///< figures reported by task maps, in the order first reported
  std::string input_report;              ///< the input source's text table of its results (RunReporting::report)
  /// One line per node that had faults: "/tree/x (type): N faults, the last one threw 'text'" (or its status).
  std::vector<std::string> fault_notes;
  ResultTable input_results;             ///< the same as numbers (RunReporting::resultTable)
};

/// Records a run's steps: log.csv as it goes (if out_dir is set and outputs.log is on), the figures for
/// summary.json at the end. record() allocates nothing; the constructor and finish() do.
class Recorder {
 public:
  /// For runs of the configuration's controller; writes into out_dir (created if missing; empty: nothing).
  /// Throws Error if log.csv cannot be written.
  Recorder(const Configuration& configuration, const std::string& out_dir);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// After step k (at time t, state q, v before integration): goal errors, the maps' figures, the fault and
  /// resolve counters, and a log row every outputs.log_every steps. No allocation.
  void record(long long k, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Controller& controller);
  /// After the last step: the targets' reach times and goals, the figures, the input source's results into result;
  /// then summary.json (if out_dir is set). Throws Error if it cannot be written.
  void finish(const Controller& controller, RunResult& result);
  /// What has been recorded so far (faults, pseudo-inverse steps, condition).
  const RunResult& partial() const { return result_; }

 private:
  struct State;
  const Configuration& configuration_;
  std::string out_dir_;
  std::unique_ptr<State> state_;
  RunResult result_;
};

}  // namespace rmpkit
