// Shared pieces of the rmpkit command-line tool.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rmpkit {
class PluginRegistry;
}

namespace rmpkit::cli {

/// Exit codes of every subcommand: success, internal failure, bad input.
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2 };

/// Bad command-line input: printed as "rmpkit: error: ..." and exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `rmpkit robot ...`; args exclude the subcommand name.
int runRobotCommand(const std::vector<std::string>& args);
/// `rmpkit check FILE...`: ok, or every error and exit code 2.
int runCheckCommand(const std::vector<std::string>& args);
/// `rmpkit describe FILE`: the tree as built.
int runDescribeCommand(const std::vector<std::string>& args);
/// `rmpkit run FILE`: the closed-loop simulation with log.csv and summary.json.
int runRunCommand(const std::vector<std::string>& args);
/// `rmpkit step FILE [--q Q] [--qd QD] [--t T] [--u U] [--json]`: one control step of the configuration's controller;
/// prints q̈ (nv values, 17 significant digits) and with --json every leaf's status and weight, u_H, the resolve report.
int runStepCommand(const std::vector<std::string>& args);
/// `rmpkit plugins`: every plugin id with its kind, library and schema.
int runPluginsCommand(const std::vector<std::string>& args);
/// `rmpkit study FILE`: every variant over every seed (in parallel, or one shard); study.csv and study.md.
int runStudyCommand(const std::vector<std::string>& args);
/// `rmpkit merge SHARDS...`: the shards' study tables as one study.csv and study.md.
int runMergeCommand(const std::vector<std::string>& args);

/// What `rmpkit study FILE --slurm` was asked for: the study, its shards and each array task's resources.
struct SlurmStudyRequest {
  std::string rmpkit;     ///< this binary, absolute: the jobs run it
  std::string study;      ///< the study file, absolute
  std::string out_dir;    ///< absolute; the scripts go to out_dir/slurm/
  std::string options;    ///< further `rmpkit study` options for every shard (e.g. "--seeds 2"), shell-quoted
  int array_size = 0;     ///< array tasks, one shard each; 0: one per run, at most 100
  int cpus = 1;           ///< CPUs per task; the shard runs that many runs at a time (--jobs)
  std::string partition;  ///< empty: the cluster's default
  std::string time;       ///< time limit per job in Slurm's format; empty: the partition's default
  bool submit = false;    ///< submit with sbatch rather than only print the command
};
/// The files --slurm writes and the shell command that submits them.
struct SlurmScripts {
  std::string shards;  ///< the array's job script
  std::string merge;   ///< the merge job's script
  std::string submit;  ///< the command that submits both, the merge after the array (afterok)
};
/// Writes out_dir/slurm/shards.sbatch and merge.sbatch; throws Error if it cannot.
SlurmScripts writeSlurmScripts(const SlurmStudyRequest& request);
/// Writes the scripts and prints the command that submits them, or with request.submit submits them with sbatch.
int runSlurmStudy(const SlurmStudyRequest& request);
/// text as one word of a POSIX shell command: as it is if it has no special characters, else in single quotes.
std::string shellQuoted(const std::string& text);

/// `rmpkit plot DIR`: PNG figures of a run or a study, drawn by rmpkit_plot.py with python3 and matplotlib.
int runPlotCommand(const std::vector<std::string>& args);
/// `rmpkit new-plugin NAME [--kind leaf|map|adapter|input] [--dir DIR]`: a plugin folder of that kind that builds
/// against the installed rmpkit, passes its tests and runs as created.
int runNewPluginCommand(const std::vector<std::string>& args);

/// Prints to stderr, once per process and problem, each plugin library the registry skipped (loadProblems()).
void warnSkippedPlugins(const PluginRegistry& registry);

/// Parses "v1,v2,..." (decimal numbers, spaces around entries allowed) into finite numbers; throws UsageError naming
/// the option on an empty entry, any other text, NaN, Inf or a value out of the double range.
std::vector<double> parseNumberList(const std::string& option, const std::string& text);
/// A whole number in [low, high] written in decimal digits only (no sign, no spaces); throws UsageError naming the
/// option, the range and what was given (then usage, if not empty) for anything else, also past 2^64 − 1.
unsigned long long parseWholeNumber(const std::string& option, const std::string& text, unsigned long long low,
                                    unsigned long long high, const std::string& usage = "");
/// A finite decimal number in [low, high] (the whole text); throws UsageError as parseWholeNumber does.
double parseRealNumber(const std::string& option, const std::string& text, double low, double high,
                       const std::string& usage = "");
/// Creates dir (and its parents) for a command's outputs; throws UsageError naming the option, the directory and
/// why when it cannot be one (a file in its place or above it, no permission): an argument problem, exit 2.
void prepareOutputDirectory(const std::string& option, const std::string& dir);

/// A folder given to --package-path (or another option naming one): returned as given if it is an existing folder,
/// else UsageError naming the option and what the text is instead (empty, missing, a file).
std::string existingFolder(const std::string& option, const std::string& text);

/// The largest seed: a seed is any 64-bit unsigned number.
constexpr unsigned long long kMaxSeed = ~0ULL;

}  // namespace rmpkit::cli
