// Studies: the study file's errors by message, runs that do not depend on the number of jobs, shards that merge
// into the whole, study.csv read back as written, and the table's medians and quartiles by hand; shards resumed when
// complete, missing or cut-short shards named by merge, and the job scripts of --slurm (tests/slurm_test.sh submits
// them to a real Slurm).
#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "rmpkit/configuration.hpp"
#include "rmpkit/experiments/study.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

using Kind = ResultColumn::Kind;

// Values are written with 12 significant digits; NaN (no value) matches NaN.
bool close(double x, double y) {
  if (std::isnan(x) || std::isnan(y)) return std::isnan(x) && std::isnan(y);
  return std::abs(x - y) <= 1e-10 * std::max(1.0, std::abs(x));
}

bool sameRows(const StudyTable& a, const StudyTable& b) {
  if (a.rows.size() != b.rows.size() || a.columns.size() != b.columns.size() || a.item != b.item) return false;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const StudyRow &x = a.rows[i], &y = b.rows[i];
    if (x.run != y.run || x.method != y.method || x.robot != y.robot || x.axes != y.axes || x.seed != y.seed ||
        x.values.size() != y.values.size())
      return false;
    for (std::size_t c = 0; c < x.values.size(); ++c)
      if (!close(x.values[c], y.values[c])) return false;
  }
  return true;
}

/// The columns of input/simulated_operator's transitions, as a study receives them.
StudyTable transitionTable() {
  StudyTable table;
  table.item = "transition";
  table.columns = {{"from", Kind::Key, "", "start"}, {"to", Kind::Key, "", ""}, {"converged", Kind::Flag, "", ""},
                   {"t_conv_pos_s", Kind::Figure, "", ""}, {"t_conv_rot_s", Kind::Figure, "", ""},
                   {"t_reach_s", Kind::Figure, "", ""}, {"effort", Kind::Figure, "effort (s)", ""},
                   {"direction_changes", Kind::Figure, "direction changes", ""}};
  return table;
}

std::size_t column(const StudyTable& table, const std::string& name) {
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    if (table.columns[c].name == name) return c;
  FAIL("no column " << name);
  return 0;
}

const double kNone = std::numeric_limits<double>::quiet_NaN();

void replaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

std::string readText(const std::string& path) {
  std::ifstream file(path);
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

/// Every diagnostic of loading a study file that must fail, one formatted line (with its notes) after another.
std::string studyErrors(const std::string& file) {
  try {
    loadStudy(file);
  } catch (const ConfigError& error) {
    std::string all;
    for (const auto& d : error.diagnostics()) all += d.format() + "\n";
    return all;
  }
  FAIL("expected an error from " << file);
  return "";
}

}  // namespace

TEST_CASE("a study file's problems are all reported, in file order, with their place", "[study]") {
  const std::string file = test::sourcePath("tests/studies/bad_study.yaml");
  {
    const std::string all = studyErrors(file);
    const std::string f = file;
    CHECK(all == f + ":2:10: error: /study: key 'seeds' must be a whole number from 1 to 100000 (seeds 1..N) or a list "
                 "of seeds, in decimal; got 'many'\n" +
                 f + ":3:3: error: /study: unknown key 'varients'\n  note: did you mean 'variants'?\n"
                 "  note: accepted keys: seeds, variants, sweep\n" +
                 f + ":5:49: error: /study/variants/0: the configuration '" + test::sourcePath("tests/studies/missing.yaml") +
                 "' does not exist\n" +
                 f + ":6:7: error: /study/variants/1: missing required key 'robot'\n" +
                 f + ":6:78: error: /study/variants/1: set entry 0 is not PATH=VALUE\n" +
                 f + ":7:91: error: /study/variants/2: unknown key 'colour'\n  note: accepted keys: method, robot, config, set\n");
  }
  CHECK_THROWS_WITH(loadStudy("/nonexistent/study.yaml"), Catch::Contains("cannot read the study: the file does not exist"));
}

TEST_CASE("a study's names that cannot name run folders, repeated or non-decimal seeds and a folder as config are "
          "errors at their place", "[study]") {
  const std::string file = test::sourcePath("tests/studies/bad_names_study.yaml");
  {
    const std::string all = studyErrors(file);
    const std::string f = file;
    const std::string names = "; expected letters, digits and . _ + - (it names run folders and CSV cells)\n";
    CHECK(all == f + ":2:14: error: /study: seeds entry 1 is not a whole number from 0 to 18446744073709551615 in "
                     "decimal; got '010'\n" +
                 f + ":2:22: error: /study: seeds entry 3 repeats seed 3; each seed is run once (a repeated one would be "
                     "pooled twice)\n" +
                 f + ":4:16: error: /study/variants/0: key 'method' holds '/' in '../escaped'" + names +
                 f + ":5:29: error: /study/variants/1: key 'robot' holds ',' in 'a,b'" + names +
                 f + ":6:16: error: /study/variants/2: key 'method' starts with '.' in '.hidden'; expected a letter, "
                     "digit, _ or + first (it names run folders)\n" +
                 f + ":6:52: error: /study/variants/2: the configuration '" +
                 test::sourcePath("tests/studies/../../configs/inspection") + "' is a folder, not a file\n");
  }
  CHECK_THROWS_WITH(loadStudy(test::sourcePath("tests/studies")),
                    Catch::Contains("cannot read the study: it is a folder, not a file"));
}

TEST_CASE("a study's variants that cannot be studied are found before any run, each at its line in the study file",
          "[study]") {
  const std::string file = test::sourcePath("tests/studies/bad_variant_study.yaml");
  const StudySpec spec = loadStudy(file);
  StudyOptions options;
  options.out_dir = test::scratchPath("rmpkit_bad_variants");
  std::vector<Diagnostic> diagnostics;
  try {
    runStudy(spec, options);
  } catch (const ConfigError& error) {
    diagnostics = error.diagnostics();
  }
  REQUIRE(diagnostics.size() == 2);
  // A bad set: entry is reported where it is written (line 5, its column), not as a command-line --set.
  CHECK(diagnostics[0].location == file + ":5:122");
  CHECK(diagnostics[0].message == "there is no node 'nonexistent' under '/tree'");
  CHECK(diagnostics[0].notes.back() == "in the set: entry 'tree.nonexistent.params.k=1' of the variant 'ours' "
                                       "(free_flyer) at " + file + ":5:7, applied to " + spec.variants[0].config);
  // A variant without an input source that measures transitions would run and then have no rows.
  CHECK(diagnostics[1].location == file + ":6:7");
  CHECK(diagnostics[1].message == "variant 'plain' (panda): its configuration has no input source; a study needs one "
                                  "that measures transitions, such as input/simulated_operator");
  CHECK_FALSE(std::filesystem::exists(options.out_dir + "/runs"));  // nothing ran
}

TEST_CASE("a study hands its --package-path folders to every variant's configuration", "[study][packages]") {
  unsetenv("ROS_PACKAGE_PATH");
  unsetenv("AMENT_PREFIX_PATH");
  const std::string dir = test::scratchPath("rmpkit_study_package_path");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The gripper's collision meshes are package:// URLs; its configuration names no package folder, and has no input
  // source, so once its meshes are found the study stops at that.
  std::ofstream(dir + "/gripper.yaml")
      << "robot: {urdf: " << test::sourcePath("tests/robots/ros_ws/src/gripper_pkg/urdf/gripper.urdf") << "}\n"
      << "world: {obstacles: [{name: ball, type: sphere, radius: 0.05, position: [0.2, 0, 0.1]}]}\n"
      << "tree:\n  collision:\n    type: map/collision\n    params: {self_collision: false}\n"
      << "    children: {avoid: {type: rmp/collision_avoidance}}\n"
      << "simulation: {duration: 1}\n";
  std::ofstream(dir + "/study.yaml") << "study:\n  seeds: [1]\n  variants:\n"
                                     << "    - {method: m, robot: gripper, config: gripper.yaml}\n";
  const StudySpec spec = loadStudy(dir + "/study.yaml");
  auto problems = [&](const std::vector<std::string>& package_paths) {
    StudyOptions options;
    options.out_dir = dir + "/out";
    options.package_paths = package_paths;
    try {
      runStudy(spec, options);
    } catch (const ConfigError& error) {
      std::string text;
      for (const auto& d : error.diagnostics()) text += d.message + "\n";
      return text;
    }
    return std::string("no error");
  };
  const std::string without = problems({});
  CHECK_THAT(without, Catch::Contains("cannot be found: package 'rmpkit_test_gripper' was not found"));
  CHECK_THAT(without, Catch::Contains("--package-path: none given"));
  CHECK(problems({test::sourcePath("tests/robots/ros_ws")}) ==
        "variant 'm' (gripper): its configuration has no input source; a study needs one that measures transitions, "
        "such as input/simulated_operator\n");
  // On the command line the folder, made absolute, is also one of the options a shard is run again with.
  const auto run = test::runCli("study " + dir + "/study.yaml --slurm --out " + dir + "/slurm --package-path " +
                                test::sourcePath("tests/robots/ros_ws"));
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(readText(dir + "/slurm/slurm/shards.sbatch"),
             Catch::Contains(" --package-path " + test::sourcePath("tests/robots/ros_ws") + "\n"));
}

TEST_CASE("a study gives the same rows with one job or two, and its shards merge into the whole", "[study]") {
  const StudySpec spec = loadStudy(test::sourcePath("tests/studies/small_study.yaml"));
  REQUIRE(spec.variants.size() == 2);
  REQUIRE(spec.seeds == std::vector<unsigned long long>{3, 4});
  StudyOptions one;
  const StudyTable sequential = runStudy(spec, one);
  REQUIRE(sequential.rows.size() == 2 * 2 * 2);  // variants x seeds x transitions
  CHECK(sequential.item == "transition");
  const std::size_t from = column(sequential, "from"), to = column(sequential, "to"),
                    converged = column(sequential, "converged");
  CHECK(sequential.rows[0].method == "ours");
  CHECK(sequential.rows[0].seed == 3);
  CHECK(std::isnan(sequential.rows[0].values[from]));  // the first transition starts from the initial pose
  CHECK(sequential.rows[1].values[from] == 1.0);
  CHECK(sequential.rows[1].values[to] == 2.0);
  for (const auto& row : sequential.rows) CHECK(row.values[converged] == 1.0);
  StudyOptions two;
  two.jobs = 2;
  CHECK(sameRows(runStudy(spec, two), sequential));

  const auto dir = test::scratchPath("rmpkit_study_shards");
  std::filesystem::create_directories(dir);
  StudyTable merged;
  merged.item = sequential.item;
  merged.columns = sequential.columns;
  for (int shard = 1; shard <= 3; ++shard) {
    StudyOptions part;
    part.shard_index = shard;
    part.shard_count = 3;
    const StudyTable rows = runStudy(spec, part);
    writeStudyCsv(dir + "/shard" + std::to_string(shard) + ".csv", rows);
    CHECK(std::filesystem::exists(dir + "/shard" + std::to_string(shard) + ".columns.json"));
    const StudyTable back = readStudyCsv(dir + "/shard" + std::to_string(shard) + ".csv");
    CHECK(sameRows(back, rows));  // written and read back, columns included
    merged.rows.insert(merged.rows.end(), back.rows.begin(), back.rows.end());
  }
  std::stable_sort(merged.rows.begin(), merged.rows.end(), [](const StudyRow& a, const StudyRow& b) { return a.run < b.run; });
  CHECK(sameRows(merged, sequential));
  std::filesystem::remove_all(dir);
}

TEST_CASE("study.csv: empty cells where a time was never reached, and bad files are named", "[study]") {
  StudyTable table = transitionTable();
  table.rows.push_back(StudyRow{5, "ours", "arm", {}, 7, {kNone, 2, 0, 1.5, kNone, kNone, 2.25, 3}});
  const auto dir = test::scratchPath("rmpkit_study_csv");
  std::filesystem::create_directories(dir);
  writeStudyCsv(dir + "/study.csv", table);
  const std::string header = "run,method,robot,seed,from,to,converged,t_conv_pos_s,t_conv_rot_s,t_reach_s,effort,direction_changes";
  CHECK(readText(dir + "/study.csv") == header + "\n5,ours,arm,7,start,2,0,1.5,,,2.25,3\n");
  CHECK(readText(dir + "/study.columns.json").find("{\"name\": \"from\", \"kind\": \"key\", \"heading\": \"\", \"missing\": \"start\"}") !=
        std::string::npos);
  for (const char* name : {"broken", "other", "lost"})
    std::filesystem::copy_file(dir + "/study.columns.json", dir + "/" + name + ".columns.json");
  std::ofstream(dir + "/broken.csv") << header << "\n5,ours,arm,7,start\n";
  CHECK_THROWS_WITH(readStudyCsv(dir + "/broken.csv"),
                    Catch::StartsWith(dir + "/broken.csv:2: error: malformed row of 5 cells; expected 12 comma-separated "
                                      "cells"));
  // A cell that is not of its column: named with the column and what it expects (was one "malformed row" for all).
  const std::vector<std::pair<std::string, std::string>> bad_cells = {
      {"5,ours,arm,-1,start,2,0,1.5,,,2.25,3", "column 'seed': got '-1', expected a whole number from 0 to "
                                              "18446744073709551615"},
      {"x,ours,arm,7,start,2,0,1.5,,,2.25,3", "column 'run': got 'x', expected a whole number from 0 to "},
      {"5,ours,arm,7,start,2,maybe,1.5,,,2.25,3", "column 'converged': got 'maybe', expected 0 or 1 (or nothing)"},
      {"5,ours,arm,7,start,2,2,1.5,,,2.25,3", "column 'converged': got '2', expected 0 or 1 (or nothing)"},
      {"5,ours,arm,7,start,2,0,1.5,,,0x10,3", "column 'effort': got '0x10', expected a finite number (or nothing)"},
      {"5,ours,arm,7,start,2,0,inf,,,2.25,3", "column 't_conv_pos_s': got 'inf', expected a finite number (or nothing)"},
      {"5,ours,arm,7,begin,2,0,1.5,,,2.25,3", "column 'from': got 'begin', expected a finite number or 'start'"},
  };
  for (const auto& [row, message] : bad_cells) {
    INFO(row);
    std::ofstream(dir + "/broken.csv") << header << "\n" << row << "\n";
    CHECK_THROWS_WITH(readStudyCsv(dir + "/broken.csv"),
                      Catch::StartsWith(dir + "/broken.csv:2: error: malformed row: " + message));
  }
  std::ofstream(dir + "/other.csv") << "a,b\n";
  CHECK_THROWS_WITH(readStudyCsv(dir + "/other.csv"), Catch::StartsWith(dir + "/other.csv:1: error: not a study table"));
  std::ofstream(dir + "/alone.csv") << header << "\n";
  CHECK_THROWS_WITH(readStudyCsv(dir + "/alone.csv"),
                    Catch::StartsWith(dir + "/alone.columns.json: error: cannot read the study's column descriptions"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("the study table gives median and quartiles per method and transition", "[study]") {
  StudyTable table = transitionTable();
  for (int seed = 1; seed <= 5; ++seed) {
    // t_conv_pos 1..5: median 3, quartiles 2 and 4; t_conv_rot 10..40: median 25, quartiles 17.5, 32.5.
    table.rows.push_back(StudyRow{seed - 1, "ours", "free_flyer", {}, static_cast<unsigned long long>(seed),
                                  {0, 1, seed != 5 ? 1.0 : 0.0, static_cast<double>(seed), seed != 5 ? 10.0 * seed : kNone,
                                   kNone, 1.0, static_cast<double>(seed % 2)}});
  }
  const std::string text = studyTable(table);
  CHECK_THAT(text, Catch::StartsWith("| method | robot | transition | converged | t_conv_pos_s | t_conv_rot_s | t_reach_s | "
                                     "effort (s) | direction changes |\n|---|---|---|---|---|---|---|---|---|\n"));
  CHECK_THAT(text, Catch::Contains("| ours | free_flyer | 0 → 1 | 4/5 | 3.00 [2.00, 4.00] | 25.00 [17.50, 32.50] (4 of 5) | "
                                   "- | 1.00 [1.00, 1.00] | 1.00 [0.00, 1.00] |"));
}

TEST_CASE("rmpkit study in shards and rmpkit merge give the table of the whole study", "[study][cli]") {
  const auto dir = test::scratchPath("rmpkit_study_cli");
  std::filesystem::remove_all(dir);
  const std::string study = test::sourcePath("tests/studies/small_study.yaml");
  const auto whole = test::runCli("study " + study + " --jobs 2 --out " + dir + "/whole");
  REQUIRE(whole.exit_code == 0);
  CHECK_THAT(whole.out, Catch::Contains("| ours | free_flyer | start → 1 | 2/2 |"));
  for (const char* shard : {"1/2", "2/2"}) REQUIRE(test::runCli("study " + study + " --shard " + shard + " --out " + dir + "/parts").exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/parts/study-shard-1-of-2.csv"));
  const auto merged = test::runCli("merge " + dir + "/parts");
  REQUIRE(merged.exit_code == 0);
  CHECK(readText(dir + "/parts/study.csv") == readText(dir + "/whole/study.csv"));
  CHECK(readText(dir + "/parts/study.md") == readText(dir + "/whole/study.md"));
  // Bad input exits 2 with the reason.
  const auto bad_shard = test::runCli("study " + study + " --shard 3/2");
  CHECK(bad_shard.exit_code == 2);
  CHECK_THAT(bad_shard.err, Catch::Contains("rmpkit study: error: --shard I/N needs I <= N; got '3/2'"));
  const auto bad_file = test::runCli("study " + test::sourcePath("tests/studies/bad_study.yaml"));
  CHECK(bad_file.exit_code == 2);
  CHECK_THAT(bad_file.err, Catch::EndsWith("6 errors\n"));
  const auto nothing = test::runCli("merge " + dir + "/whole/runs");
  CHECK(nothing.exit_code == 2);
  CHECK_THAT(nothing.err, Catch::Contains("holds no study-shard-*.csv"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a study's sweep axes: every variant at every value, pooled pairs, and the axes' problems by message",
          "[study][sweep]") {
  const StudySpec spec = loadStudy(test::sourcePath("tests/studies/sweep_study.yaml"));
  REQUIRE(spec.axes.size() == 2);
  CHECK(spec.axes[0].name == "noise");
  CHECK(spec.axes[0].values[1].label == "0.1");
  CHECK(spec.axes[0].values[1].overrides == std::vector<std::string>{"input.params.noise=0.1"});
  REQUIRE(spec.axes[1].values.size() == 2);  // the ordered pairs of 2 tasks: 0-1 and 1-0
  CHECK(spec.axes[1].values[1].label == "1-0");
  CHECK(spec.axes[1].values[1].overrides == std::vector<std::string>{"input.params.sequence=[1, 0]"});
  CHECK(spec.axes[1].pooled);
  const StudyTable table = runStudy(spec, StudyOptions{});
  CHECK(table.axes == std::vector<std::string>{"noise", "pair"});
  REQUIRE(table.rows.size() == 2 * 2 * 2);  // noise values x pairs x transitions (start -> i, i -> j)
  CHECK(table.rows[0].axes == std::vector<std::string>{"0.02", "0-1"});
  CHECK(table.rows[2].axes == std::vector<std::string>{"0.02", "1-0"});
  CHECK(table.rows[2].run == 1);
  CHECK(table.rows[3].values[1] == 0.0);  // the pair's transition 1 -> 0 goes to task 0
  CHECK(table.rows[7].axes == std::vector<std::string>{"0.1", "1-0"});
  // study.md: one line per noise value, the pairs pooled (4 transitions: start -> 0, 0 -> 1, start -> 1, 1 -> 0).
  const std::string text = studyTable(table);
  CHECK_THAT(text, Catch::StartsWith("| method | robot | noise | transition | converged |"));
  CHECK_THAT(text, Catch::Contains("| ours | free_flyer | 0.02 | 4 transitions | "));
  CHECK_THAT(text, Catch::Contains("| ours | free_flyer | 0.1 | 4 transitions | "));
  // The axes go into study.csv and back.
  const auto dir = test::scratchPath("rmpkit_study_sweep");
  std::filesystem::create_directories(dir);
  writeStudyCsv(dir + "/study.csv", table);
  CHECK(readText(dir + "/study.csv").rfind("run,method,robot,noise,pair,seed,from,to,", 0) == 0);
  CHECK(sameRows(readStudyCsv(dir + "/study.csv"), table));
  std::filesystem::remove_all(dir);

  const std::string f = test::sourcePath("tests/studies/bad_sweep.yaml");
  try {
    loadStudy(f);
    FAIL("expected an error");
  } catch (const ConfigError& error) {
    std::string all;
    for (const auto& d : error.diagnostics()) all += d.format() + "\n";
    CHECK(all ==
          f + ":3:14: error: /study/sweep/0: key 'axis' must name the axis in lower case, digits and '_' (a study.csv column)\n" +
          f + ":3:30: error: /study/sweep/0: values entry 0 must be a scalar (with the axis' 'path') or a mapping {label, set}\n" +
          f + ":3:33: error: /study/sweep/0: values entry 1 must be a scalar (with the axis' 'path') or a mapping {label, set}\n" +
          f + ":4:59: error: /study/sweep/1: the label '0' is used twice\n" +
          f + ":4:63: error: /study/sweep/1: unknown key 'colour'\n  note: accepted keys: axis, path, values, ordered_pairs, set, pooled\n" +
          f + ":5:35: error: /study/sweep/2: 'ordered_pairs' must be a whole number of tasks from 2 to 100, with 'path' naming "
              "the sequence it sets (e.g. input.params.sequence)\n" +
          f + ":6:14: error: /study/sweep/3: the axis name 'seed' is taken (by another axis, or a column of every study: run, "
              "method, robot, seed)\n" +
          f + ":6:46: error: /study/sweep/3: set entry 0 is not PATH=VALUE\n" +
          f + ":7:7: error: /study/sweep/4: give the axis either 'values' (a list) or 'ordered_pairs' (a number of tasks)\n");
  }
}

TEST_CASE("a shard with a complete CSV is not run again, and merge names missing or cut-short shards", "[study][cli]") {
  const auto dir = test::scratchPath("rmpkit_study_resume");
  std::filesystem::remove_all(dir);
  const std::string study = test::sourcePath("tests/studies/small_study.yaml");
  const std::string parts = dir + "/parts";
  REQUIRE(test::runCli("study " + study + " --jobs 2 --out " + dir + "/whole").exit_code == 0);
  for (const char* shard : {"1/2", "2/2"}) REQUIRE(test::runCli("study " + study + " --shard " + shard + " --out " + parts).exit_code == 0);
  const std::string first = parts + "/study-shard-1-of-2.csv", second = parts + "/study-shard-2-of-2.csv";
  CHECK_FALSE(std::filesystem::exists(first + ".part"));  // written beside and renamed into place
  const auto written = std::filesystem::last_write_time(first);
  const std::string text = readText(first);

  // Resume: the complete shard is not run again (nor its CSV written again).
  const auto again = test::runCli("study " + study + " --shard 1/2 --out " + parts);
  CHECK(again.exit_code == 0);
  CHECK(again.out == "shard 1/2: " + first + " is complete already; not run again (delete it to run the shard again)\n");
  CHECK(std::filesystem::last_write_time(first) == written);
  CHECK(readText(first) == text);
  // With other options it is another study: the shard runs again.
  const auto other = test::runCli("study " + study + " --shard 1/2 --seeds 1 --out " + dir + "/other");
  REQUIRE(other.exit_code == 0);
  std::filesystem::copy_file(dir + "/other/study-shard-1-of-2.csv", first, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(dir + "/other/study-shard-1-of-2.columns.json", parts + "/study-shard-1-of-2.columns.json",
                             std::filesystem::copy_options::overwrite_existing);
  const auto rerun = test::runCli("study " + study + " --shard 1/2 --out " + parts);
  CHECK(rerun.exit_code == 0);
  CHECK_THAT(rerun.err, Catch::StartsWith(first + ": of another study or other options; running the shard again\n"));
  CHECK(readText(first) == text);

  // A shard missing: merge names it and the command that runs only it, and merges nothing.
  std::filesystem::rename(second, dir + "/second.csv");
  const auto missing = test::runCli("merge " + parts);
  CHECK(missing.exit_code == 2);
  CHECK(missing.err == parts + ": error: 1 of the 2 shards of " + study + " are missing: 2 (failed, timed out or not "
                       "run yet; nothing merged)\n  run only those:\n    rmpkit study " + study + " --shard 2/2 --out " +
                       parts + "\n");
  CHECK_FALSE(std::filesystem::exists(parts + "/study.csv"));
  // A shard cut short (a row lost): merge refuses it, and the shard, rerun, sees it is not complete.
  std::string cut = readText(dir + "/second.csv");
  cut.erase(cut.rfind('\n', cut.size() - 2) + 1);
  std::ofstream(second) << cut;
  const auto short_shard = test::runCli("merge " + parts);
  CHECK(short_shard.exit_code == 2);
  const std::string short_message = second + ": error: holds 3 rows where its description (" + parts +
                                    "/study-shard-2-of-2.columns.json) counts 4; the table was cut short or changed "
                                    "after rmpkit study wrote it\n";
  CHECK(short_shard.err == short_message);
  const auto fixed = test::runCli("study " + study + " --shard 2/2 --out " + parts);
  CHECK(fixed.exit_code == 0);
  CHECK_THAT(fixed.err, Catch::StartsWith(short_message + "running the shard again\n"));
  REQUIRE(test::runCli("merge " + parts).exit_code == 0);
  CHECK(readText(parts + "/study.csv") == readText(dir + "/whole/study.csv"));

  // A description whose shard cannot be (index beyond the count) is refused with what it says.
  const std::string described = parts + "/study-shard-2-of-2.columns.json";
  const std::string description = readText(described);
  std::string bad_description = description;
  replaceAll(bad_description, "\"index\": 2", "\"index\": 3");
  std::ofstream(described) << bad_description;
  const auto bad_shard = test::runCli("merge " + parts);
  CHECK(bad_shard.exit_code == 2);
  CHECK_THAT(bad_shard.err, Catch::StartsWith(described + ": error: malformed column descriptions (shard 3 of 2 with 2 "
                                              "of 4 runs is not a shard); expected {axes, pooled, item, columns: "));
  std::ofstream(described) << description;

  // A description from before shards were described (no shard) is refused too.
  std::ofstream(described) << description.substr(0, description.find(", \"shard\"")) << "}\n";
  const auto undescribed = test::runCli("merge " + parts);
  CHECK(undescribed.exit_code == 2);
  CHECK_THAT(undescribed.err, Catch::StartsWith(described + ": error: malformed column descriptions (no shard); "
                                                "expected {axes, pooled, item, columns: "));
  std::ofstream(described) << description;

  // Shards of one study split two ways do not merge, nor does one shard given twice.
  REQUIRE(test::runCli("study " + study + " --shard 1/3 --out " + parts).exit_code == 0);
  const auto mixed = test::runCli("merge " + parts);
  CHECK(mixed.exit_code == 2);
  CHECK(mixed.err == parts + "/study-shard-1-of-3.csv: error: shard 1 of 3 of " + study + ", where " + parts +
                         "/study-shard-1-of-2.csv is shard 1 of 2 of " + study + "; merge the shards of one study, "
                         "split one way\n");
  const auto twice = test::runCli("merge " + first + " " + first);
  CHECK(twice.exit_code == 2);
  CHECK(twice.err == first + ": error: shard 1 of 2 of " + study + " is given twice\n");
  std::filesystem::remove_all(dir);
}

TEST_CASE("rmpkit study --slurm writes the job scripts docs/cluster.md shows, and its options' problems by message",
          "[study][cli][slurm]") {
  const auto dir = test::scratchPath("rmpkit_study_slurm");
  std::filesystem::remove_all(dir);
  const std::string study = test::sourcePath("configs/inspection/study.yaml");
  const auto run = test::runCli("study " + study + " --slurm --array-size 20 --partition short --time 30 --cpus 2 "
                                "--out " + dir + "/out/study");
  REQUIRE(run.exit_code == 0);
  // As docs/cluster.md shows them: rmpkit built in /home/me/rmpkit/build, run from /home/me/rmpkit.
  auto documented = [&](std::string text) {
    replaceAll(text, std::filesystem::canonical(RMPKIT_CLI).string(), "/home/me/rmpkit/build/bin/rmpkit");
    replaceAll(text, dir, "/home/me/rmpkit");
    replaceAll(text, test::sourcePath(""), "/home/me/rmpkit/");
    return text;
  };
  const std::string docs = readText(test::sourcePath("docs/cluster.md"));
  CHECK_THAT(docs, Catch::Contains("```\n" + documented(run.out) + "```\n"));
  CHECK_THAT(docs, Catch::Contains("```bash\n" + documented(readText(dir + "/out/study/slurm/shards.sbatch")) + "```\n"));
  CHECK_THAT(docs, Catch::Contains("```bash\n" + documented(readText(dir + "/out/study/slurm/merge.sbatch")) + "```\n"));
  CHECK((std::filesystem::status(dir + "/out/study/slurm/shards.sbatch").permissions() & std::filesystem::perms::owner_exec) !=
        std::filesystem::perms::none);

  // Bad options exit 2 with what was found and what was expected.
  const std::string small = test::sourcePath("tests/studies/small_study.yaml") + " --out " + dir + "/bad";
  const std::vector<std::pair<std::string, std::string>> problems{
      {"--partition short", "--partition applies only with --slurm"},
      {"--submit", "--submit applies only with --slurm"},
      {"--slurm --shard 1/2", "--slurm runs every shard as an array task; it takes no --shard"},
      {"--slurm --jobs 2", "--slurm: each array task runs --cpus runs at a time; it takes no --jobs"},
      {"--slurm --array-size 0", "--array-size: expected a whole number from 1 to 100000; got '0'"},
      {"--slurm --array-size 5", "--array-size 5 is more than the study's 4 runs; give at most 4"},
      {"--slurm --cpus two", "--cpus: expected a whole number from 1 to 4096; got 'two'"},
      {"--slurm --time 1:00:00:00", "--time expects a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or "
                                    "D-HH:MM:SS); got '1:00:00:00'"},
      {"--slurm --time 2h", "--time expects a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or "
                            "D-HH:MM:SS); got '2h'"},
      {"--slurm --partition 'a b'", "--partition expects Slurm partition names (letters, digits, '_', '-', '.', ',' "
                                    "between several); got 'a b'"},
  };
  for (const auto& [options, message] : problems) {
    const auto bad = test::runCli("study " + small + " " + options);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, Catch::StartsWith("rmpkit study: error: " + message + "\nusage: rmpkit study FILE"));
  }
  for (const char* time : {"30", "10:00", "1:30:00", "2-0", "2-12:00", "2-12:00:00"})
    CHECK(test::runCli("study " + small + " --slurm --time " + time).exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(dir + "/bad/study.csv"));  // --slurm writes the scripts, runs nothing

  // --submit with a stand-in sbatch that logs its arguments: the array, then the merge after it (afterok).
  std::filesystem::create_directories(dir + "/fake");
  std::ofstream(dir + "/fake/sbatch") << "#!/bin/sh\necho \"$@\" >> " << dir << "/fake/calls\n"
                                      << "case \"$*\" in *dependency*) echo 42 ;; *) echo \"${FAKE_ANSWER:-41;cluster}\" ;; esac\n";
  std::filesystem::permissions(dir + "/fake/sbatch", std::filesystem::perms::owner_all);
  const std::string path = std::getenv("PATH");
  setenv("PATH", (dir + "/fake:" + path).c_str(), 1);
  const auto submitted = test::runCli("study " + small + " --slurm --submit");
  setenv("FAKE_ANSWER", "queued", 1);
  const auto garbled = test::runCli("study " + small + " --slurm --submit");
  unsetenv("FAKE_ANSWER");
  CHECK(submitted.exit_code == 0);
  CHECK_THAT(submitted.out, Catch::EndsWith("submitted the array as job 41 and the merge as job 42 (afterok:41); the "
                                            "table: " + dir + "/bad/study.csv, the logs: " + dir + "/bad/slurm/\n"));
  CHECK_THAT(readText(dir + "/fake/calls"), Catch::StartsWith("--parsable " + dir + "/bad/slurm/shards.sbatch\n"
                                                            "--parsable --dependency=afterok:41 " + dir +
                                                            "/bad/slurm/merge.sbatch\n"));
  CHECK(garbled.exit_code == 2);
  CHECK(garbled.err == "rmpkit study: error: 'sbatch --parsable " + dir + "/bad/slurm/shards.sbatch' answered 'queued'; "
                       "expected a job id (sbatch --parsable)\n");

  // --submit without Slurm's sbatch: the failure and what to install.
  setenv("PATH", (dir + "/empty").c_str(), 1);
  const auto submit = test::runCli("study " + small + " --slurm --submit");
  setenv("PATH", path.c_str(), 1);
  CHECK(submit.exit_code == 2);
  CHECK_THAT(submit.err, Catch::EndsWith("rmpkit study: error: 'sbatch --parsable " + dir + "/bad/slurm/shards.sbatch' "
                                         "failed (exit 127); is Slurm's sbatch on PATH (Debian: slurm-client)?\n"));
  std::filesystem::remove_all(dir);
}
