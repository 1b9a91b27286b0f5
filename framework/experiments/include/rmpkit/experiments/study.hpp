// Studies: many runs of experiment variants (methods, robots) over seeds, in parallel or in shards, gathered
// into one table of per-transition figures (study.csv) with medians and spreads (study.md).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rmpkit/experiments/reporting.hpp"

namespace rmpkit {

/// One variant of a study: a configuration file and overrides, labelled by method and robot.
struct StudyVariant {
  std::string method;                  ///< e.g. "ours", "sota"
  std::string robot;                   ///< e.g. "free_flyer"
  std::string config;                  ///< configuration file (relative paths resolve against the study file)
  std::vector<std::string> overrides;  ///< "--set" expressions applied to it
  std::vector<std::string> override_places;  ///< "study.yaml:line:col" of each override (messages point there)
  std::string place;                   ///< "study.yaml:line:col" of the variant's entry
};

/// One value of a sweep axis: its label (in study.csv and run names) and the overrides it applies.
struct StudyAxisValue {
  std::string label;                   ///< e.g. "0.5", "2x", "2-3"
  std::vector<std::string> overrides;  ///< "--set" expressions, after the variant's own
  std::vector<std::string> override_places;  ///< "study.yaml:line:col" of each override
};

/// A sweep axis of a study: every run is made at each of its values (operator noise, skill, the task pair).
struct StudyAxis {
  std::string name;                    ///< the study.csv column, e.g. "noise"
  std::vector<StudyAxisValue> values;
  bool pooled = false;                 ///< study.md pools its values into one line (every ordered task pair)
};

/// A study file: its variants, sweep axes and the seeds each runs with; the runs are every variant × every
/// combination of axis values × every seed.
struct StudySpec {
  std::string file;                    ///< as given
  std::vector<StudyVariant> variants;
  std::vector<StudyAxis> axes;            ///< in file order; none: every variant runs once per seed
  std::vector<unsigned long long> seeds;  ///< 1..N by default
};

/// Reads and checks a study file; throws ConfigError with every problem (file:line:col).
StudySpec loadStudy(const std::string& file);
/// The number of runs of the whole study: variants × the values of every axis × seeds.
long long studyRunCount(const StudySpec& spec);

/// One row of study.csv: one item (a transition) of one run.
struct StudyRow {
  long long run = 0;                   ///< the run's index in the whole study (variant, axis values, seed order)
  std::string method, robot;
  std::vector<std::string> axes;       ///< the label of each axis' value, in StudyTable::axes order
  unsigned long long seed = 0;
  std::vector<double> values;  ///< one per column of the study's result table, NaN where a value does not exist
};

/// Which part of a study a table holds, so that a merge tells a complete shard from a missing or cut-short one and
/// can name the command that reruns it.
struct StudyShard {
  std::string study;         ///< the study file as an absolute path (empty: unknown)
  std::string options;       ///< the options the study ran with that change its runs (e.g. "--seeds 2"), for reruns
  int index = 1, count = 1;  ///< this shard (from 1) of count; 1 of 1: the whole study
  long long runs = 0;        ///< the runs this shard holds
  long long study_runs = 0;  ///< the runs of the whole study
};

/// The number of runs shard `index` (from 1) of `count` holds when the whole study has `study_runs` (every count-th).
long long shardRunCount(long long study_runs, int index, int count);

/// A study's results: its axes, the columns of its runs' result tables (RunReporting::resultTable) and every row.
struct StudyTable {
  std::vector<std::string> axes;      ///< the sweep axes' names (study.csv columns after robot)
  std::vector<std::string> pooled;    ///< the axes study.md pools (every value in one line)
  std::string item;                   ///< what a row is, e.g. "transition"
  std::vector<ResultColumn> columns;  ///< the same for every run
  std::vector<StudyRow> rows;         ///< in run order, then item order
  StudyShard shard;                   ///< the part of the study the rows come from
};

/// How to run a study: parallel jobs, the shard (index from 1 of count), where runs write their outputs.
struct StudyOptions {
  int jobs = 1;
  int shard_index = 1, shard_count = 1;
  std::string out_dir;                 ///< each run writes out_dir/runs/<method>-<robot>-<seed>/
  std::vector<std::string> package_paths;  ///< folders of ROS packages for every variant's package:// meshes
  std::function<void(const std::string&)> progress;  ///< one line per finished run, or empty
  std::function<void(const std::string&)> warn;      ///< a problem that does not stop the study; empty: stderr
};

/// Runs this shard's share of the study's runs (every Nth, by run index), jobs at a time; rows in run order.
/// Throws ConfigError if a variant's configuration does not load, Error if a run cannot write its outputs or its
/// input source reports no results (or other columns than the first run's).
StudyTable runStudy(const StudySpec& spec, const StudyOptions& options);

/// Writes the table as CSV (run, method, robot, the axes, seed, then its columns; empty cells where a value does not
/// exist) and its description beside it (<path without .csv>.columns.json: axes, pooled axes, item, columns, and the
/// shard with its run and row counts). Each is written to a temporary file and renamed into place, the CSV last, so a
/// CSV under its own name is always whole. Throws Error if it cannot.
void writeStudyCsv(const std::string& path, const StudyTable& table);
/// Reads a CSV written by writeStudyCsv, with its column descriptions (for merging shards). Throws Error naming the
/// file and line, also when it holds other than the rows its description counts.
StudyTable readStudyCsv(const std::string& path);
/// Per method, robot, value of every axis that is not pooled, and item (pooled axes pool their items): runs, the count
/// of every flag column (how many converged) and median [25th, 75th percentile] of every figure column, as markdown.
std::string studyTable(const StudyTable& table);

}  // namespace rmpkit
