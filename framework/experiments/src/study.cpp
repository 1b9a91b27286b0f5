#include "rmpkit/experiments/study.hpp"

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "config/yaml_reader.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/errors.hpp"
#include "rmpkit/experiments/simulation.hpp"

namespace rmpkit {

namespace {

using config::child;
using config::YamlReader;

/// The seeds: 1..N for a number N, or a list of seeds; 1..10 if absent.
void readSeeds(YamlReader& reader, const YAML::Node& study, StudySpec& spec) {
  const YAML::Node seeds = child(study, "seeds");
  auto fail = [&](const YAML::Node& at, const std::string& message) { reader.error(at, "", "/study", "", message); };
  if (!seeds.IsDefined()) {
    for (unsigned long long s = 1; s <= 10; ++s) spec.seeds.push_back(s);
  } else if (seeds.IsScalar()) {
    long long count = 0;
    if (!config::decimalInteger(seeds.Scalar()) || !YAML::convert<long long>::decode(seeds, count) || count < 1 ||
        count > 100000)
      fail(seeds, "key 'seeds' must be a whole number from 1 to 100000 (seeds 1..N) or a list of seeds, in decimal; "
                  "got " + quotedExcerpt(seeds.Scalar()));
    for (long long s = 1; s <= count; ++s) spec.seeds.push_back(static_cast<unsigned long long>(s));
  } else if (seeds.IsSequence()) {
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      unsigned long long seed = 0;
      const bool whole = seeds[i].IsScalar() && config::decimalInteger(seeds[i].Scalar()) &&
                         seeds[i].Scalar()[0] != '-' && YAML::convert<unsigned long long>::decode(seeds[i], seed);
      if (!whole) {
        fail(seeds[i], "seeds entry " + std::to_string(i) + " is not a whole number from 0 to 18446744073709551615 in "
                       "decimal; got " + config::describeFound(seeds[i]));
        continue;
      }
      const auto earlier = std::find(spec.seeds.begin(), spec.seeds.end(), seed);
      if (earlier != spec.seeds.end())  // a run twice would be pooled twice
        fail(seeds[i], "seeds entry " + std::to_string(i) + " repeats seed " + seeds[i].Scalar() +
                           "; each seed is run once (a repeated one would be pooled twice)");
      spec.seeds.push_back(seed);
    }
  } else {
    fail(seeds, "key 'seeds' must be a number or a list of seeds");
  }
}

/// A variant's set: list of PATH=VALUE overrides; false after reporting a problem.
bool readOverrides(YamlReader& reader, const YAML::Node& v, const std::string& path, StudyVariant& variant) {
  const YAML::Node set = child(v, "set");
  if (!set.IsDefined()) return true;
  if (!set.IsSequence()) {
    reader.error(set, "", path, "", "key 'set' must be a list of PATH=VALUE overrides");
    return false;
  }
  bool ok = true;
  for (std::size_t k = 0; k < set.size(); ++k) {
    if (!set[k].IsScalar() || set[k].Scalar().find('=') == std::string::npos) {
      reader.error(set[k], "", path, "", "set entry " + std::to_string(k) + " is not PATH=VALUE");
      ok = false;
    } else {
      variant.overrides.push_back(set[k].Scalar());
      variant.override_places.push_back(reader.locate(set[k], ""));
    }
  }
  return ok;
}

/// Why a method, robot or axis name cannot be one ("" if it can): it names run folders and fills CSV cells, so it
/// is letters, digits and . _ + - only, and does not start with '.' or '-'.
std::string studyNameProblem(const std::string& name) {
  const auto bad = std::find_if(name.begin(), name.end(), [](char c) {
    return !(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-');
  });
  if (bad != name.end())
    return "holds " + (std::isprint(static_cast<unsigned char>(*bad)) ? "'" + std::string(1, *bad) + "'"
                                                                       : std::string("a control or non-ASCII byte")) +
           " in " + quotedExcerpt(name) + "; expected letters, digits and . _ + - (it names run folders and CSV cells)";
  if (name[0] == '.' || name[0] == '-')
    return "starts with '" + std::string(1, name[0]) + "' in " + quotedExcerpt(name) +
           "; expected a letter, digit, _ or + first (it names run folders)";
  return "";
}

/// One entry of variants: {method, robot, config, set}; false after reporting a problem.
bool readVariant(YamlReader& reader, const YAML::Node& v, const std::string& path,
                 const std::filesystem::path& base, StudyVariant& variant) {
  if (!v.IsMap()) {
    reader.error(v, "", path, "", "expected a mapping {method, robot, config, set}");
    return false;
  }
  reader.checkKeys(v, {"method", "robot", "config", "set"}, "", path, "", "key", "keys");
  variant.place = reader.locate(v, "");
  bool ok = true;
  for (const char* key : {"method", "robot", "config"}) {
    const YAML::Node value = child(v, key);
    if (!value.IsScalar() || value.Scalar().empty()) {
      reader.error(value.IsDefined() ? value : v, "", path, "",
                   std::string(value.IsDefined() ? "key '" : "missing required key '") + key +
                       (value.IsDefined() ? "' must be a non-empty text" : "'"));
      ok = false;
      continue;
    }
    if (key[0] != 'c')
      if (const std::string problem = studyNameProblem(value.Scalar()); !problem.empty()) {
        reader.error(value, "", path, "", "key '" + std::string(key) + "' " + problem);
        ok = false;
        continue;
      }
    (key[0] == 'm' ? variant.method : key[0] == 'r' ? variant.robot : variant.config) = value.Scalar();
  }
  if (!variant.config.empty()) {
    const std::filesystem::path config = base / variant.config;
    if (!std::filesystem::is_regular_file(config)) {
      reader.error(child(v, "config"), "", path, "",
                   "the configuration '" + config.string() +
                       (std::filesystem::is_directory(config) ? "' is a folder, not a file" : "' does not exist"));
      ok = false;
    }
    variant.config = config.string();
  }
  return readOverrides(reader, v, path, variant) && ok;
}

void readVariants(YamlReader& reader, const YAML::Node& study, const std::filesystem::path& base, StudySpec& spec) {
  const YAML::Node variants = child(study, "variants");
  if (!variants.IsSequence() || variants.size() == 0) {
    reader.error(variants.IsDefined() ? variants : study, "", "/study", "",
                 "key 'variants' must be a non-empty list of {method, robot, config, set}");
    return;
  }
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string path = "/study/variants/" + std::to_string(i);
    StudyVariant variant;
    bool ok = readVariant(reader, variants[i], path, base, variant);
    for (const auto& other : spec.variants)
      if (ok && other.method == variant.method && other.robot == variant.robot) {
        reader.error(variants[i], "", path, "", "method '" + variant.method + "' on robot '" + variant.robot +
                                                "' is listed twice");
        ok = false;
      }
    if (ok) spec.variants.push_back(variant);
  }
}

/// The values of an axis from `values` (scalars with `path`, or {label, set} mappings) or `ordered_pairs: N`.
bool readAxisValues(YamlReader& reader, const YAML::Node& entry, const std::string& path, StudyAxis& axis) {
  const YAML::Node target = child(entry, "path"), values = child(entry, "values"), pairs = child(entry, "ordered_pairs");
  const std::string target_path = target.IsScalar() ? target.Scalar() : "";
  if (values.IsDefined() == pairs.IsDefined()) {
    reader.error(entry, "", path, "", "give the axis either 'values' (a list) or 'ordered_pairs' (a number of tasks)");
    return false;
  }
  if (pairs.IsDefined()) {
    long long tasks = 0;
    if (!pairs.IsScalar() || !config::decimalInteger(pairs.Scalar()) || !YAML::convert<long long>::decode(pairs, tasks) ||
        tasks < 2 || tasks > 100 ||
        target_path.empty()) {
      reader.error(pairs, "", path, "", "'ordered_pairs' must be a whole number of tasks from 2 to 100, with 'path' "
                   "naming the sequence it sets (e.g. input.params.sequence)");
      return false;
    }
    for (long long i = 0; i < tasks; ++i)
      for (long long j = 0; j < tasks; ++j)
        if (i != j)
          axis.values.push_back(StudyAxisValue{std::to_string(i) + "-" + std::to_string(j),
                                               {target_path + "=[" + std::to_string(i) + ", " + std::to_string(j) + "]"},
                                               {reader.locate(pairs, "")}});
    return true;
  }
  if (!values.IsSequence() || values.size() == 0) {
    reader.error(values, "", path, "", "'values' must be a non-empty list of values (with 'path') or of {label, set}");
    return false;
  }
  bool ok = true;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const YAML::Node value = values[k];
    StudyAxisValue out;
    if (value.IsScalar() && !target_path.empty()) {
      out.label = value.Scalar();
      out.overrides.push_back(target_path + "=" + value.Scalar());
      out.override_places.push_back(reader.locate(value, ""));
    } else if (value.IsMap() && child(value, "label").IsScalar()) {
      reader.checkKeys(value, {"label", "set"}, "", path, "", "key", "keys");
      out.label = child(value, "label").Scalar();
      StudyVariant holder;
      ok = readOverrides(reader, value, path, holder) && ok;
      out.overrides = holder.overrides;
      out.override_places = holder.override_places;
    } else {
      reader.error(value, "", path, "", "values entry " + std::to_string(k) + " must be a scalar (with the axis' "
                   "'path') or a mapping {label, set}");
      ok = false;
      continue;
    }
    for (const auto& other : axis.values)
      if (other.label == out.label) {
        reader.error(value, "", path, "", "the label '" + out.label + "' is used twice");
        ok = false;
      }
    axis.values.push_back(out);
  }
  return ok;
}

/// One entry of sweep: {axis, path, values | ordered_pairs, set, pooled}; false after reporting a problem.
bool readAxis(YamlReader& reader, const YAML::Node& entry, const std::string& path, StudyAxis& axis) {
  if (!entry.IsMap()) {
    reader.error(entry, "", path, "", "expected a mapping {axis, path, values | ordered_pairs, set, pooled}");
    return false;
  }
  reader.checkKeys(entry, {"axis", "path", "values", "ordered_pairs", "set", "pooled"}, "", path, "", "key", "keys");
  const YAML::Node name = child(entry, "axis");
  bool ok = true;
  if (!name.IsScalar() || name.Scalar().empty() ||
      name.Scalar().find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
    reader.error(name.IsDefined() ? name : entry, "", path, "", "key 'axis' must name the axis in lower case, digits "
                 "and '_' (a study.csv column)");
    ok = false;
  } else {
    axis.name = name.Scalar();
  }
  if (const YAML::Node pooled = child(entry, "pooled"); pooled.IsDefined() && !YAML::convert<bool>::decode(pooled, axis.pooled)) {
    reader.error(pooled, "", path, "", "key 'pooled' must be true or false");
    ok = false;
  }
  StudyVariant common;  // overrides applied with every value of the axis
  ok = readOverrides(reader, entry, path, common) && ok;
  ok = readAxisValues(reader, entry, path, axis) && ok;
  for (auto& value : axis.values) {
    value.overrides.insert(value.overrides.begin(), common.overrides.begin(), common.overrides.end());
    value.override_places.insert(value.override_places.begin(), common.override_places.begin(),
                                 common.override_places.end());
  }
  return ok;
}

void readSweep(YamlReader& reader, const YAML::Node& study, StudySpec& spec) {
  const YAML::Node sweep = child(study, "sweep");
  if (!sweep.IsDefined()) return;
  if (!sweep.IsSequence()) {
    reader.error(sweep, "", "/study", "", "key 'sweep' must be a list of axes {axis, path, values | ordered_pairs}");
    return;
  }
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    StudyAxis axis;
    const std::string path = "/study/sweep/" + std::to_string(i);
    const bool ok = readAxis(reader, sweep[i], path, axis);
    bool taken = axis.name == "method" || axis.name == "robot" || axis.name == "seed" || axis.name == "run";
    for (const auto& other : spec.axes) taken = taken || other.name == axis.name;
    if (taken)
      reader.error(child(sweep[i], "axis"), "", path, "", "the axis name '" + axis.name + "' is taken (by another axis, "
                   "or a column of every study: run, method, robot, seed)");
    if (ok && !taken) spec.axes.push_back(axis);
  }
}

}  // namespace

StudySpec loadStudy(const std::string& file) {
  StudySpec spec;
  spec.file = file;
  if (!std::filesystem::is_regular_file(file))
    throw ConfigError({Diagnostic{file, "", "",
                                  std::filesystem::is_directory(file)
                                      ? "cannot read the study: it is a folder, not a file"
                                      : "cannot read the study: the file does not exist",
                                  {}}});
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (const std::string problem = config::documentSizeProblem(error ? 0 : size, "a study file"); !problem.empty())
    throw ConfigError({Diagnostic{file, "", "", problem, {}}});
  std::ifstream stream(file, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  const YAML::Node root = config::parseDocument(text.str(), file);
  YamlReader reader(file, "");
  const YAML::Node study = child(root, "study");
  if (!root.IsMap() || !study.IsMap())
    throw ConfigError({Diagnostic{reader.locate(root, ""), "", "", "expected a mapping with a 'study' section "
                                                                     "(seeds, variants)", {}}});
  reader.checkKeys(root, {"study"}, "", "", "", "key", "keys");
  reader.checkKeys(study, {"seeds", "variants", "sweep"}, "", "/study", "", "key", "keys");
  readSeeds(reader, study, spec);
  readSweep(reader, study, spec);
  readVariants(reader, study, std::filesystem::path(file).parent_path(), spec);
  if (!reader.diagnostics.empty()) throw ConfigError(reader.sorted({}));
  return spec;
}

long long studyRunCount(const StudySpec& spec) {
  long long runs = static_cast<long long>(spec.variants.size() * spec.seeds.size());
  for (const auto& axis : spec.axes) runs *= static_cast<long long>(axis.values.size());
  return runs;
}

long long shardRunCount(long long study_runs, int index, int count) {
  return index > study_runs ? 0 : (study_runs - index) / count + 1;
}

namespace {

/// One run of a study: a variant at one value of each axis and one seed, and the rows it gave.
struct StudyJob {
  long long run;                     // index in the whole study
  const StudyVariant* variant;
  std::vector<const StudyAxisValue*> values;  // one per axis
  unsigned long long seed;
  ResultTable results;
  std::string error;
};

/// A label as a file name part: letters, digits, '.', '-' and '_' kept, anything else '_'.
std::string fileSafe(const std::string& label) {
  std::string safe = label;
  for (char& c : safe)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  return safe;
}

/// method-robot[-axis_label...]-seed: the run's folder below runs/.
std::string runName(const StudyJob& job, const std::vector<StudyAxis>& axes) {
  std::string name = job.variant->method + "-" + job.variant->robot;
  for (std::size_t a = 0; a < axes.size(); ++a) name += "-" + axes[a].name + "_" + fileSafe(job.values[a]->label);
  return name + "-" + std::to_string(job.seed);
}

/// "6/6 transitions converged": the first flag column's ones among the rows.
std::string runLine(const StudyJob& job, const std::string& name) {
  const ResultTable& table = job.results;
  std::string line = name + ": ";
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c].kind != ResultColumn::Kind::Flag) continue;
    int ones = 0;
    for (const auto& row : table.rows) ones += row[c] != 0.0 ? 1 : 0;
    return line + std::to_string(ones) + "/" + std::to_string(table.rows.size()) + " " + table.item + "s " +
           table.columns[c].name;
  }
  return line + std::to_string(table.rows.size()) + " " + table.item + "s";
}

void runJob(StudyJob& job, const Configuration& configuration, const std::string& out_dir, const std::string& name) {
  const RunResult result = runExperiment(configuration, RunOptions{out_dir.empty() ? "" : out_dir + "/runs/" + name, {}, {}});
  job.results = result.input_results;
  if (job.results.columns.empty())
    throw Error(name + ": the input source reports no results (a result table); a study needs an input "
                "source such as input/simulated_operator");
}

bool sameColumns(const std::vector<ResultColumn>& a, const std::vector<ResultColumn>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].kind != b[i].kind || a[i].heading != b[i].heading || a[i].missing != b[i].missing)
      return false;
  return true;
}

/// Every run of the study in order (variants, then axis values with the last axis fastest, then seeds); this shard's.
std::vector<StudyJob> enumerateJobs(const StudySpec& spec, const StudyOptions& options) {
  std::vector<StudyJob> jobs;
  long long run = 0;
  std::vector<std::size_t> at(spec.axes.size(), 0);
  for (const auto& variant : spec.variants) {
    std::fill(at.begin(), at.end(), 0);
    for (bool more = true; more;) {
      std::vector<const StudyAxisValue*> values;
      for (std::size_t a = 0; a < spec.axes.size(); ++a) values.push_back(&spec.axes[a].values[at[a]]);
      for (unsigned long long seed : spec.seeds) {
        if (run % options.shard_count == options.shard_index - 1) jobs.push_back(StudyJob{run, &variant, values, seed, {}, {}});
        ++run;
      }
      more = false;  // the odometer over the axes' values
      for (std::size_t a = spec.axes.size(); a-- > 0 && !more;) {
        if (++at[a] < spec.axes[a].values.size()) more = true;
        else at[a] = 0;
      }
    }
  }
  return jobs;
}

/// The jobs' rows in run order; throws the first job's error, or Error if two runs' columns differ.
StudyTable gather(const std::vector<StudyJob>& jobs, const StudySpec& spec, const StudyOptions& options) {
  StudyTable table;
  table.shard.study = std::filesystem::absolute(spec.file).lexically_normal().string();
  table.shard.index = options.shard_index;
  table.shard.count = options.shard_count;
  table.shard.runs = static_cast<long long>(jobs.size());
  table.shard.study_runs = studyRunCount(spec);
  for (const auto& axis : spec.axes) {
    table.axes.push_back(axis.name);
    if (axis.pooled) table.pooled.push_back(axis.name);
  }
  for (const StudyJob& job : jobs) {
    if (!job.error.empty()) throw Error(job.error);
    if (table.columns.empty()) {
      table.item = job.results.item;
      table.columns = job.results.columns;
    } else if (!sameColumns(table.columns, job.results.columns) || table.item != job.results.item) {
      throw Error(runName(job, spec.axes) + ": its input source reports other result columns than " +
                  runName(jobs.front(), spec.axes) + "'s; a study's runs must report the same table");
    }
    std::vector<std::string> labels;
    for (const auto* value : job.values) labels.push_back(value->label);
    for (const auto& values : job.results.rows)
      table.rows.push_back(StudyRow{job.run, job.variant->method, job.variant->robot, labels, job.seed, values});
  }
  return table;
}

}  // namespace

namespace {

LoadOptions loadOptions(const StudyJob& job, const std::shared_ptr<PluginRegistry>& registry,
                        const std::vector<std::string>& package_paths) {
  LoadOptions load;
  load.package_paths = package_paths;
  load.seed = job.seed;
  load.registry = registry;
  load.overrides = job.variant->overrides;
  for (const auto* value : job.values) load.overrides.insert(load.overrides.end(), value->overrides.begin(), value->overrides.end());
  return load;
}

/// A configuration's problems as the study file shows them: a problem of a set: entry at that entry's line in the
/// study file, any other with a note naming the variant that loaded the configuration.
void studyDiagnostics(const ConfigError& error, const StudyJob& job, std::vector<Diagnostic>& out) {
  std::vector<std::string> overrides = job.variant->overrides, places = job.variant->override_places;
  for (const auto* value : job.values) {
    overrides.insert(overrides.end(), value->overrides.begin(), value->overrides.end());
    places.insert(places.end(), value->override_places.begin(), value->override_places.end());
  }
  const std::string variant = "variant '" + job.variant->method + "' (" + job.variant->robot + ") at " + job.variant->place;
  for (Diagnostic d : error.diagnostics()) {
    const auto it = d.location.rfind("--set ", 0) == 0
                        ? std::find(overrides.begin(), overrides.end(), d.location.substr(6))
                        : overrides.end();
    const auto k = static_cast<std::size_t>(it - overrides.begin());
    if (it != overrides.end() && k < places.size()) {
      d.notes.push_back("in the set: entry '" + *it + "' of the " + variant + ", applied to " + job.variant->config);
      d.location = places[k];
    } else {
      d.notes.push_back("in " + job.variant->config + ", loaded for the " + variant);
    }
    if (std::find_if(out.begin(), out.end(), [&](const Diagnostic& o) {
          return o.location == d.location && o.message == d.message;
        }) == out.end())
      out.push_back(std::move(d));
  }
}

/// Loads each distinct (variant, axis values) of the jobs once, in this thread, so that bad input stops the study
/// before anything runs (and every plugin library the files name is loaded into the shared registry). Throws one
/// ConfigError with the problems of every variant.
void checkConfigurations(const std::vector<StudyJob>& jobs, const std::shared_ptr<PluginRegistry>& registry,
                         const StudyOptions& options) {
  std::vector<std::pair<const StudyVariant*, std::vector<const StudyAxisValue*>>> seen;
  std::vector<Diagnostic> problems;
  for (const StudyJob& job : jobs) {
    const auto key = std::make_pair(job.variant, job.values);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    try {
      const Configuration configuration =
          loadConfiguration(job.variant->config, loadOptions(job, registry, options.package_paths));
      if (dynamic_cast<const RunReporting*>(configuration.input.get()) == nullptr)
        problems.push_back(Diagnostic{job.variant->place, "", configuration.input_id,
                                      "variant '" + job.variant->method + "' (" + job.variant->robot + "): " +
                                          (configuration.input ? "its input source '" + configuration.input_id +
                                                                     "' measures nothing a study can tabulate"
                                                               : std::string("its configuration has no input source")) +
                                          "; a study needs one that measures transitions, such as "
                                          "input/simulated_operator",
                                      {"configuration: " + job.variant->config}});
    } catch (const ConfigError& error) {
      studyDiagnostics(error, job, problems);
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
}

}  // namespace

StudyTable runStudy(const StudySpec& spec, const StudyOptions& options) {
  std::vector<StudyJob> jobs = enumerateJobs(spec, options);
  auto registry = std::make_shared<PluginRegistry>();
  registry->loadDefaults();
  for (const auto& problem : registry->loadProblems()) {
    const std::string line = "skipped a plugin library that does not load: " + problem;
    if (options.warn) options.warn(line);
    else std::cerr << "warning: " << line << "\n";
  }
  checkConfigurations(jobs, registry, options);
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (std::size_t j = next++; j < jobs.size(); j = next++) {
      const std::string name = runName(jobs[j], spec.axes);
      try {
        const Configuration configuration =
            loadConfiguration(jobs[j].variant->config, loadOptions(jobs[j], registry, options.package_paths));
        runJob(jobs[j], configuration, options.out_dir, name);
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(runLine(jobs[j], name));
        }
      } catch (const std::exception& problem) {
        jobs[j].error = problem.what();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(options.jobs, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  return gather(jobs, spec, options);
}

}  // namespace rmpkit
