// `rmpkit study` and `rmpkit merge`: many runs of experiment variants over seeds, in parallel or in shards.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <tuple>
#include <iostream>
#include <thread>

#include "cli.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/experiments/study.hpp"

namespace rmpkit::cli {
namespace {

constexpr const char* kStudyUsage =
    "usage: rmpkit study FILE [--out DIR] [--jobs N] [--shard I/N] [--seeds N] [--package-path DIR]...\n"
    "       rmpkit study FILE --slurm [--array-size N] [--partition P] [--time T] [--cpus C] [--submit] [--out DIR] "
    "[--seeds N] [--package-path DIR]...\n"
    "       rmpkit merge CSV_OR_DIR... [--out DIR]";

/// A count option of rmpkit study: a whole number from lowest to highest.
int parseCount(const std::string& option, const std::string& text, int lowest, int highest) {
  return static_cast<int>(parseWholeNumber(option, text, static_cast<unsigned long long>(lowest),
                                           static_cast<unsigned long long>(highest), kStudyUsage));
}

/// Slurm's time limits: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (each part digits).
bool isSlurmTime(const std::string& text) {
  std::string rest = text;
  const std::size_t dash = rest.find('-');
  if (dash != std::string::npos) {
    const std::string days = rest.substr(0, dash);
    if (days.empty() || days.find_first_not_of("0123456789") != std::string::npos) return false;
    rest = rest.substr(dash + 1);
  }
  std::size_t parts = 0;
  for (std::size_t start = 0;;) {
    const std::size_t colon = rest.find(':', start);
    const std::string part = rest.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return false;
    ++parts;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return parts <= 3;
}

/// Array tasks of --slurm without --array-size: one per run, at most this many (each task loads the plugins once).
constexpr int kDefaultArraySize = 100;

/// study-shard-I-of-N.csv for a shard (also 1/1: the one task of a Slurm array of one), study.csv for the study.
std::string shardCsvName(int index, int count, bool shard) {
  return !shard ? "study.csv" : "study-shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".csv";
}

/// True if out_dir holds this shard's CSV, whole, of this study with these options: then it is not run again.
bool shardComplete(const std::string& csv, const StudySpec& spec, const StudyOptions& options,
                   const std::string& rerun_options) {
  if (!std::filesystem::exists(csv)) return false;
  StudyTable done;
  try {
    done = readStudyCsv(csv);
  } catch (const Error& problem) {
    std::cerr << problem.what() << "\nrunning the shard again\n";
    return false;
  }
  const long long study_runs = studyRunCount(spec);
  const bool same = done.shard.study == std::filesystem::absolute(spec.file).lexically_normal().string() &&
                    done.shard.options == rerun_options && done.shard.index == options.shard_index &&
                    done.shard.count == options.shard_count && done.shard.study_runs == study_runs &&
                    done.shard.runs == shardRunCount(study_runs, options.shard_index, options.shard_count);
  if (!same) std::cerr << csv << ": of another study or other options; running the shard again\n";
  return same;
}

/// Every shard of one study once, and every one of its shards there; else Error naming the missing shards and the
/// commands that run only those (rather than a smaller table that looks whole).
void checkShards(const std::vector<StudyTable>& parts, const std::vector<std::string>& files, const std::string& out) {
  const StudyShard& first = parts.front().shard;
  auto describe = [](const StudyShard& shard) {
    return "shard " + std::to_string(shard.index) + " of " + std::to_string(shard.count) + " of " + shard.study +
           (shard.options.empty() ? "" : " " + shard.options);
  };
  std::vector<bool> present(static_cast<std::size_t>(first.count) + 1, false);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const StudyShard& shard = parts[p].shard;
    if (shard.study != first.study || shard.options != first.options || shard.count != first.count ||
        shard.study_runs != first.study_runs)
      throw Error(files[p] + ": error: " + describe(shard) + ", where " + files.front() + " is " + describe(first) +
                  "; merge the shards of one study, split one way");
    if (present[static_cast<std::size_t>(shard.index)])
      throw Error(files[p] + ": error: " + describe(shard) + " is given twice");
    present[static_cast<std::size_t>(shard.index)] = true;
  }
  std::vector<int> missing;
  for (int index = 1; index <= first.count; ++index)
    if (!present[static_cast<std::size_t>(index)]) missing.push_back(index);
  if (missing.empty()) return;
  std::string list, array;
  for (int index : missing) {
    list += (list.empty() ? "" : ", ") + std::to_string(index);
    array += (array.empty() ? "" : ",") + std::to_string(index);
  }
  std::string message = out + ": error: " + std::to_string(missing.size()) + " of the " + std::to_string(first.count) +
                        " shards of " + first.study + " are missing: " + list + " (failed, timed out or not run yet; "
                        "nothing merged)\n  run only those:";
  for (int index : missing)
    message += "\n    rmpkit study " + shellQuoted(first.study) + (first.options.empty() ? "" : " " + first.options) +
               " --shard " + std::to_string(index) + "/" + std::to_string(first.count) + " --out " + shellQuoted(out);
  if (std::filesystem::is_regular_file(out + "/slurm/shards.sbatch"))
    message += "\n  or on Slurm, the merge after them:\n    array=$(sbatch --parsable --array=" + array + " " +
               shellQuoted(out + "/slurm/shards.sbatch") + ") && sbatch --dependency=afterok:${array%%;*} " +
               shellQuoted(out + "/slurm/merge.sbatch");
  throw Error(message);
}

/// The CSV and its markdown table beside it (study.md, or a shard's study-shard-I-of-N.md: shards running at once
/// never write the same file, and study.md is only ever the whole study's).
void writeOutputs(const std::string& dir, const std::string& csv_name, const StudyTable& rows) {
  std::filesystem::create_directories(dir);
  writeStudyCsv(dir + "/" + csv_name, rows);
  const std::string table = studyTable(rows);
  const std::string md_name = std::filesystem::path(csv_name).stem().string() + ".md";
  std::ofstream markdown(dir + "/" + md_name);
  markdown << "Median [25th, 75th percentile] per method, robot and transition; times in s from the operator's "
              "turn to the task.\n\n" << table;
  if (!markdown) throw Error(dir + "/" + md_name + ": error: cannot write the study table");
  std::cout << table << "wrote " << dir << "/" << csv_name << " and " << dir << "/" << md_name << "\n";
}

}  // namespace

/// What `rmpkit study` was asked.
struct StudyArguments {
  std::string file, out_dir;
  StudyOptions options;
  int seeds = 0;
  bool slurm = false, shard_given = false, jobs_given = false;
  SlurmStudyRequest request;
  std::vector<std::string> slurm_only;  // the options given that need --slurm
};

/// Applies the Slurm options (--array-size, --cpus, --partition, --time, --submit); false if arg is none of them.
bool slurmOption(StudyArguments& a, const std::string& arg, const std::function<std::string()>& value) {
  SlurmStudyRequest& request = a.request;
  if (arg == "--array-size") {
    request.array_size = parseCount("--array-size", value(), 1, 100000);
  } else if (arg == "--cpus") {
    request.cpus = parseCount("--cpus", value(), 1, 4096);
  } else if (arg == "--partition") {
    request.partition = value();
    if (request.partition.empty() ||
        request.partition.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.,") !=
            std::string::npos)
      throw UsageError("--partition expects Slurm partition names (letters, digits, '_', '-', '.', ',' between "
                       "several); got '" + request.partition + "'\n" + kStudyUsage);
  } else if (arg == "--time") {
    request.time = value();
    if (!isSlurmTime(request.time))
      throw UsageError("--time expects a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS); "
                       "got '" + request.time + "'\n" + kStudyUsage);
  } else if (arg == "--submit") {
    request.submit = true;
  } else {
    return false;
  }
  a.slurm_only.push_back(arg);
  return true;
}

/// --shard I/N into the options.
void shardOption(StudyArguments& a, const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw UsageError("--shard expects I/N (e.g. 2/8); got '" + text + "'\n" + kStudyUsage);
  a.options.shard_index = parseCount("--shard", text.substr(0, slash), 1, 1000000);
  a.options.shard_count = parseCount("--shard", text.substr(slash + 1), 1, 1000000);
  if (a.options.shard_index > a.options.shard_count)
    throw UsageError("--shard I/N needs I <= N; got '" + text + "'\n" + kStudyUsage);
  a.shard_given = true;
}

StudyArguments parseStudyArguments(const std::vector<std::string>& args) {
  StudyArguments a;
  a.options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const std::function<std::string()> value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kStudyUsage);
      return args[++i];
    };
    if (arg == "--out") {
      a.out_dir = value();
    } else if (arg == "--jobs") {
      a.options.jobs = parseCount("--jobs", value(), 1, 4096);
      a.jobs_given = true;
    } else if (arg == "--slurm") {
      a.slurm = true;
    } else if (slurmOption(a, arg, value)) {
    } else if (arg == "--seeds") {
      a.seeds = parseCount("--seeds", value(), 1, 100000);
    } else if (arg == "--shard") {
      shardOption(a, value());
    } else if (arg == "--package-path") {
      a.options.package_paths.push_back(std::filesystem::absolute(existingFolder(arg, value())).lexically_normal().string());
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'\n" + kStudyUsage);
    } else if (a.file.empty()) {
      a.file = arg;
    } else {
      throw UsageError("unexpected argument '" + arg + "'; one study file is taken\n" + kStudyUsage);
    }
  }
  if (a.file.empty()) throw UsageError("missing the study file\n" + std::string(kStudyUsage));
  if (!a.slurm && !a.slurm_only.empty())
    throw UsageError(a.slurm_only.front() + " applies only with --slurm\n" + kStudyUsage);
  if (a.slurm && a.shard_given)
    throw UsageError("--slurm runs every shard as an array task; it takes no --shard\n" + std::string(kStudyUsage));
  if (a.slurm && a.jobs_given)
    throw UsageError("--slurm: each array task runs --cpus runs at a time; it takes no --jobs\n" +
                     std::string(kStudyUsage));
  if (a.out_dir.empty()) a.out_dir = "out/" + std::filesystem::path(a.file).stem().string();
  return a;
}

/// Prints every diagnostic of a study or configuration error and their count; returns the bad-input exit code.
int printDiagnostics(const ConfigError& error) {
  for (const auto& diagnostic : error.diagnostics()) std::cerr << diagnostic.format() << "\n";
  std::cerr << error.diagnostics().size() << (error.diagnostics().size() == 1 ? " error" : " errors") << "\n";
  return kExitBadInput;
}

/// `--slurm`: the job scripts for the whole study (and their submission with --submit).
int slurmStudy(StudyArguments& a, const StudySpec& spec, const std::string& rerun_options) {
  SlurmStudyRequest& request = a.request;
  const long long runs = studyRunCount(spec);
  if (request.array_size == 0) request.array_size = static_cast<int>(std::min<long long>(runs, kDefaultArraySize));
  if (request.array_size > runs)
    throw UsageError("--array-size " + std::to_string(request.array_size) + " is more than the study's " +
                     std::to_string(runs) + " runs; give at most " + std::to_string(runs) + "\n" + kStudyUsage);
  request.rmpkit = std::filesystem::canonical("/proc/self/exe").string();
  request.study = std::filesystem::absolute(a.file).lexically_normal().string();
  request.out_dir = std::filesystem::absolute(a.out_dir).lexically_normal().string();
  request.options = rerun_options;
  return runSlurmStudy(request);
}

int runStudyCommand(const std::vector<std::string>& args) {
  StudyArguments a = parseStudyArguments(args);
  StudySpec spec;
  try {
    spec = loadStudy(a.file);
  } catch (const ConfigError& error) {
    return printDiagnostics(error);
  }
  if (a.seeds > 0) {
    spec.seeds.clear();
    for (int s = 1; s <= a.seeds; ++s) spec.seeds.push_back(static_cast<unsigned long long>(s));
  }
  // The options a shard is run again with (its commands, Slurm's tasks) and that make it the same study.
  std::string rerun_options = a.seeds > 0 ? "--seeds " + std::to_string(a.seeds) : "";
  for (const auto& folder : a.options.package_paths)
    rerun_options += (rerun_options.empty() ? "" : " ") + std::string("--package-path ") + shellQuoted(folder);
  prepareOutputDirectory("--out", a.out_dir);
  if (a.slurm) return slurmStudy(a, spec, rerun_options);
  StudyOptions& options = a.options;
  const std::string csv = shardCsvName(options.shard_index, options.shard_count, a.shard_given);
  if (a.shard_given && shardComplete(a.out_dir + "/" + csv, spec, options, rerun_options)) {
    std::cout << "shard " << options.shard_index << "/" << options.shard_count << ": " << a.out_dir << "/" << csv
              << " is complete already; not run again (delete it to run the shard again)\n";
    return kExitOk;
  }
  options.out_dir = a.out_dir;
  options.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  options.warn = [](const std::string& line) { std::cerr << "rmpkit study: warning: " << line << "\n"; };
  StudyTable rows;
  try {
    rows = runStudy(spec, options);
  } catch (const ConfigError& error) {
    return printDiagnostics(error);
  }
  rows.shard.options = rerun_options;
  writeOutputs(a.out_dir, csv, rows);
  return kExitOk;
}

int runMergeCommand(const std::vector<std::string>& args) {
  std::vector<std::string> inputs;
  std::string out_dir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out") {
      if (i + 1 >= args.size()) throw UsageError("--out needs a value\n" + std::string(kStudyUsage));
      out_dir = args[++i];
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw UsageError("unknown option '" + args[i] + "'\n" + kStudyUsage);
    } else {
      inputs.push_back(args[i]);
    }
  }
  if (inputs.empty()) throw UsageError("missing the shards to merge\n" + std::string(kStudyUsage));
  std::vector<std::string> files;
  for (const auto& input : inputs) {
    if (std::filesystem::is_directory(input)) {
      std::vector<std::string> found;
      for (const auto& entry : std::filesystem::directory_iterator(input)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("study-shard-", 0) == 0 && entry.path().extension() == ".csv" && entry.is_regular_file())
          found.push_back(entry.path().string());
      }
      if (found.empty()) throw UsageError("'" + input + "' holds no study-shard-*.csv\n" + kStudyUsage);
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(input);
    }
  }
  StudyTable rows;
  std::vector<StudyTable> parts;
  for (const auto& f : files) parts.push_back(readStudyCsv(f));
  const std::string shard_dir = std::filesystem::is_directory(inputs[0])
                                    ? inputs[0]
                                    : std::filesystem::path(files.front()).parent_path().string();
  checkShards(parts, files, shard_dir.empty() ? "." : shard_dir);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::string& f = files[p];
    StudyTable& part = parts[p];
    if (rows.columns.empty()) {
      rows.item = part.item;
      rows.columns = part.columns;
      rows.axes = part.axes;
      rows.pooled = part.pooled;
    } else if (part.columns.size() != rows.columns.size() || part.item != rows.item || part.axes != rows.axes) {
      throw Error(f + ": error: other axes or result columns than " + files.front() + "; shards of one study have the same");
    }
    rows.rows.insert(rows.rows.end(), part.rows.begin(), part.rows.end());
  }
  rows.shard = parts.front().shard;
  rows.shard.index = rows.shard.count = 1;
  rows.shard.runs = rows.shard.study_runs;
  // Shards interleave the runs: back to run order (the single-machine order), items in their own order.
  std::stable_sort(rows.rows.begin(), rows.rows.end(), [](const StudyRow& a, const StudyRow& b) { return a.run < b.run; });
  if (out_dir.empty()) out_dir = std::filesystem::is_directory(inputs[0]) ? inputs[0] : std::filesystem::path(inputs[0]).parent_path().string();
  if (out_dir.empty()) out_dir = ".";
  prepareOutputDirectory("--out", out_dir);
  writeOutputs(out_dir, "study.csv", rows);
  return kExitOk;
}

}  // namespace rmpkit::cli
