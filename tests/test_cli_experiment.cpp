// rmpkit check, describe, run and plugins, run as a user runs them: output, files and exit codes.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmpkit/plugin.hpp"
#include "support/test_support.hpp"

namespace {

using Run = rmpkit::test::CliRun;
using rmpkit::test::runCli;

const std::string kExample = rmpkit::test::sourcePath("configs/examples/panda_reach.yaml");

}  // namespace

TEST_CASE("rmpkit check prints ok for valid files and every error otherwise", "[cli]") {
  const Run ok = runCli("check " + kExample);
  CHECK(ok.exit_code == 0);
  CHECK(ok.out == "ok\n");
  const Run two = runCli("check " + kExample + " " + kExample);
  CHECK(two.out == kExample + ": ok\n" + kExample + ": ok\n");
  const Run bad = runCli("check " + kExample + " --set tree.hand.reach.params.k_p=0 --set simulation.dt=-1");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err ==
        "--set tree.hand.reach.params.k_p=0: error: /tree/hand/reach (rmp/spring_damper): parameter 'k_p' must be > 0; "
        "got 0, expected a number > 0\n"
        "--set simulation.dt=-1: error: /simulation: key 'dt' must be in (0, 1]; got -1, expected a number in (0, 1]\n"
        "2 errors\n");
  const Run missing = runCli("check /no/such.yaml");
  CHECK(missing.exit_code == 2);
  CHECK(missing.err == "/no/such.yaml: error: cannot read the configuration: the file does not exist\n1 error\n");
}

TEST_CASE("rmpkit describe shows the tree as built", "[cli]") {
  const Run run = runCli("describe " + kExample + " --set tree.joints.damping.weight=0.5");
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("  /tree  root, configuration space of dimension 7\n"
                                      "    /tree/hand  map/link_point  task map, dim 3, weight 1\n"
                                      "      /tree/hand/reach  rmp/spring_damper  leaf policy, dim 3, weight 1\n"
                                      "    /tree/joints  map/joint_subset  task map, dim 7, weight 1\n"
                                      "      /tree/joints/damping  rmp/damping  leaf policy, dim 7, weight 0.5\n"));
  CHECK_THAT(run.out, Catch::Contains("simulation: 3 s at dt 0.001 s (3000 steps), semi_implicit_euler, curvature terms on"));
}

TEST_CASE("rmpkit run writes its outputs and reports, and a failed run exits 1 and still writes", "[cli][run]") {
  const auto out = std::filesystem::temp_directory_path() / ("rmpkit_cli_run_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const Run run = runCli("run " + kExample + " --out " + out.string() + " --set simulation.duration=0.2 --seed 5");
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::StartsWith("done: 200 steps to t = 0.2 s (duration) in "));
  CHECK(run.err.empty());  // no progress bar when stderr is not a terminal
  REQUIRE(std::filesystem::exists(out / "log.csv"));
  std::ifstream summary(out / "summary.json");
  std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("\"seed\": 5"));

  const Run quiet = runCli("run " + kExample + " --out " + out.string() + " --set simulation.duration=0.01 --quiet");
  CHECK(quiet.exit_code == 0);
  CHECK(quiet.out.empty());

  // A state that leaves the doubles: joint 1 starts next to the largest double and moves on. (A leaf that
  // overflows, e.g. k_p = 1e308, does not do it: it is left out of its steps and counted, and the run goes on.)
  const Run failing = runCli("run " + kExample + " --out " + out.string() +
                             " --set simulation.duration=0.2 --set 'robot.q0=[1.79e308, -0.785398, 0, -2.356194, 0, "
                             "1.570796, 0.785398]' --set 'robot.qd0=[1e308, 0, 0, 0, 0, 0, 0]' --quiet");
  CHECK(failing.exit_code == 1);
  // First the nodes that were left out (the state left the doubles through them), then the run's end.
  CHECK_THAT(failing.err, Catch::StartsWith("rmpkit run: warning: /tree/hand (map/link_point): ") &&
                              Catch::Contains(" faults, the last one non_finite\n") &&
                              Catch::Contains("\nrmpkit run: error: the run failed (non_finite_state) at t = "));
  std::ifstream failed_summary(out / "summary.json");
  std::string failed_text((std::istreambuf_iterator<char>(failed_summary)), std::istreambuf_iterator<char>());
  CHECK_THAT(failed_text, Catch::Contains("\"status\": \"failed\", \"stop_reason\": \"non_finite_state\""));
  std::filesystem::remove_all(out);

  const Run bad_seed = runCli("run " + kExample + " --seed -3");
  CHECK(bad_seed.exit_code == 2);
  CHECK(bad_seed.err == "rmpkit run: error: --seed: expected a whole number from 0 to 18446744073709551615; got '-3'\n");
  // Past 2^64 - 1 a seed is refused, not clamped (every oversized seed would be the same run).
  const Run huge_seed = runCli("run " + kExample + " --seed 18446744073709551616");
  CHECK(huge_seed.exit_code == 2);
  CHECK(huge_seed.err == "rmpkit run: error: --seed: expected a whole number from 0 to 18446744073709551615; got "
                         "'18446744073709551616'\n");
}

TEST_CASE("an option given twice, an empty value, a package path that is no folder are argument errors", "[cli]") {
  const std::string point = rmpkit::test::sourcePath("configs/examples/point_2d.yaml");
  struct Case {
    std::string arguments, message;
  };
  const std::string once = " is given twice; give it once (only --set, --package-path and --plugin-dir may be repeated)\n";
  const std::vector<Case> cases = {
      {"run " + point + " --seed 1 --seed 2", "rmpkit run: error: --seed" + once},
      {"run " + point + " --out a --out=b", "rmpkit run: error: --out" + once},
      {"study x.yaml --jobs 1 --jobs 2", "rmpkit study: error: --jobs" + once},
      {"live " + point + " --rate 100 --rate 200", "rmpkit live: error: --rate" + once},
      {"run " + point + " --out ''", "rmpkit run: error: --out: got an empty value\n"},
      {"check " + point + " --package-path /nonexistent/folder",
       "rmpkit check: error: --package-path: expected a folder; got '/nonexistent/folder', which does not exist\n"},
      {"robot x.urdf --package-path " + point,
       "rmpkit robot: error: --package-path: expected a folder; got '" + point + "', which is a file\n"},
      {"plugins --json --markdown md", "rmpkit plugins: error: --json and --markdown exclude each other; give one\n"},
  };
  for (const auto& c : cases) {
    INFO("rmpkit " << c.arguments);
    const Run run = runCli(c.arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith(c.message));
  }
  // Repeating what may add up still works.
  CHECK(runCli("check " + point + " --set seed=1 --set seed=2").exit_code == 0);
}

TEST_CASE("a run into a folder of an earlier run leaves none of the earlier run's files", "[cli][run]") {
  const auto out = std::filesystem::temp_directory_path() / ("rmpkit_cli_rerun_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  REQUIRE(runCli("run " + kExample + " --out " + out.string() + " --set simulation.duration=0.01 --quiet").exit_code == 0);
  REQUIRE(std::filesystem::exists(out / "log.csv"));
  REQUIRE(std::filesystem::exists(out / "scene.json"));
  const std::string point = rmpkit::test::sourcePath("configs/examples/point_2d.yaml");
  REQUIRE(runCli("run " + point + " --out " + out.string() + " --set outputs.log=false --set simulation.duration=0.01 "
                 "--quiet").exit_code == 0);
  CHECK(std::filesystem::exists(out / "summary.json"));
  CHECK_FALSE(std::filesystem::exists(out / "log.csv"));  // the Panda's log would be read as this run's
  CHECK_FALSE(std::filesystem::exists(out / "scene.json"));
  std::filesystem::remove_all(out);
}

TEST_CASE("an output directory that cannot be one is an argument error naming the option", "[cli][run]") {
  const std::string file = rmpkit::test::scratchPath("rmpkit_out_is_a_file.txt");
  std::ofstream(file) << "not a directory\n";
  const Run in_place = runCli("run " + kExample + " --out " + file + " --quiet");
  CHECK(in_place.exit_code == 2);
  CHECK(in_place.err == "rmpkit run: error: --out: '" + file + "' cannot be an output directory: '" + file +
                            "' is a file, not a directory\n");
  const Run below = runCli("study " + rmpkit::test::sourcePath("tests/studies/small_study.yaml") + " --out " + file +
                           "/study");
  CHECK(below.exit_code == 2);
  CHECK_THAT(below.err, Catch::StartsWith("rmpkit study: error: --out: '" + file + "/study' cannot be an output "
                                          "directory: '" + file + "' is a file, not a directory\n"));
  std::filesystem::remove(file);
}

TEST_CASE("the wrong file as a configuration: one short message, quoting an excerpt, and a size limit", "[cli]") {
  // A log.csv-like file of one long line: the message quotes its first 60 characters and its length.
  const std::string csv = rmpkit::test::scratchPath("rmpkit_wrong_file.csv");
  std::string line = "t";
  for (int i = 0; i < 500; ++i) line += ",q/panda_joint" + std::to_string(i);
  std::ofstream(csv) << line << "\n";
  const Run wrong = runCli("check " + csv);
  CHECK(wrong.exit_code == 2);
  CHECK(wrong.err == csv + ":1:1: error: the file must be a mapping with 'robot', 'tree' and 'simulation'; got '" +
                         line.substr(0, 60) + "\u2026' (" + std::to_string(line.size()) + " characters)\n1 error\n");
  // Over 1 MiB it is refused before it is read (yaml-cpp would take seconds and gigabytes on a long list).
  const std::string big = rmpkit::test::scratchPath("rmpkit_big_config.yaml");
  {
    std::ofstream out(big);
    out << "robot: {urdf: x}\nlist: [0";
    for (int i = 0; i < 600000; ++i) out << ",0";
    out << "]\n";
  }
  const auto size = std::filesystem::file_size(big);
  const Run huge = runCli("check " + big);
  CHECK(huge.exit_code == 2);
  CHECK(huge.err == big + ": error: the file holds " + std::to_string(size) + " bytes; a configuration is at most "
                        "1048576 bytes (1 MiB): is it the right file?\n1 error\n");
  std::filesystem::remove(csv);
  std::filesystem::remove(big);
}

TEST_CASE("a broken library on RMPKIT_PLUGIN_PATH is a warning naming it, and everything else still works", "[cli][plugins]") {
  const auto folder = std::filesystem::path(rmpkit::test::scratchPath("rmpkit_broken_path"));
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(std::string(RMPKIT_TEST_PLUGIN_DIR) + "/rmpkit_malformed_schema.so",
                             folder / "rmpkit_malformed_schema.so", std::filesystem::copy_options::overwrite_existing);
  setenv("RMPKIT_PLUGIN_PATH", folder.c_str(), 1);
  const Run check = runCli("check " + kExample);
  const Run plugins = runCli("plugins");
  unsetenv("RMPKIT_PLUGIN_PATH");
  const std::string problem = (folder / "rmpkit_malformed_schema.so").string() + ": error: plugin 'rmp/twice_declared': "
                              "its parameter schema is malformed: parameter 'eta' is declared twice in one schema (from "
                              "RMPKIT_PLUGIN_PATH)";
  CHECK(check.exit_code == 0);
  CHECK(check.out == "ok\n");
  CHECK(check.err == "rmpkit: warning: skipped a plugin library that does not load (its plugins are not available): " +
                         problem + "\n");
  CHECK(plugins.exit_code == 2);  // rmpkit plugins is where plugin problems are looked at: it lists them and fails
  CHECK_THAT(plugins.out, Catch::Contains("rmp/damping"));
  CHECK_THAT(plugins.err, Catch::Contains(problem));
  std::filesystem::remove_all(folder);
}

TEST_CASE("rmpkit plugins lists ids with kind, library and schema", "[cli][plugins]") {
  const Run text = runCli("plugins");
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains("rmp/spring_damper  (leaf policy)  "));
  CHECK_THAT(text.out, Catch::Contains("  k_p: a number > 0 (1/s^2), default 10  — stiffness\n"));
  const Run json = runCli("plugins --json");
  REQUIRE(json.exit_code == 0);
  CHECK_THAT(json.out, Catch::StartsWith("{\"plugins\": [{\"id\": \""));
  CHECK_THAT(json.out, Catch::Contains("{\"id\": \"map/identity\", \"kind\": \"task map\""));
  CHECK_THAT(json.out, Catch::Contains("{\"name\": \"goal\", \"type\": \"vector\", \"required\": true, \"expected\": "
                                       "\"a list of numbers\", \"unit\": \"task units\""));
  CHECK_THAT(json.out, Catch::EndsWith("\"errors\": []}\n"));
  const Run extra = runCli(std::string("plugins --plugin-dir ") + RMPKIT_TEST_PLUGIN_DIR);
  CHECK(extra.exit_code == 2);
  CHECK_THAT(extra.out, Catch::Contains("test/switch_weights  (adapter)"));
  CHECK_THAT(extra.err, Catch::Contains("rmpkit_abi_mismatch.so: error: plugin ABI version 999, but this rmpkit has " +
                                        std::to_string(rmpkit::kPluginAbiVersion)));
  CHECK_THAT(extra.err, Catch::Contains("rmpkit_wrong_prefix.so: error: plugin id 'map/misnamed_leaf' starts with "
                                        "'map/', the prefix of a task map, but it is registered as a leaf policy\n"));
  CHECK_THAT(extra.out, !Catch::Contains("misnamed"));  // nothing of that library is listed
}

TEST_CASE("docs/plugins is what rmpkit plugins --markdown generates from the schemas", "[cli][docs]") {
  const auto out = std::filesystem::temp_directory_path() / ("rmpkit_docs_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const Run run = runCli("plugins --markdown " + out.string());
  REQUIRE(run.exit_code == 0);
  const auto committed = std::filesystem::path(rmpkit::test::sourcePath("docs/plugins"));
  std::size_t pages = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    ++pages;
    INFO(entry.path().filename().string() << ": regenerate with build/bin/rmpkit plugins --markdown docs/plugins");
    std::ifstream generated(entry.path()), stored(committed / entry.path().filename());
    REQUIRE(stored.good());
    const std::string a((std::istreambuf_iterator<char>(generated)), std::istreambuf_iterator<char>());
    const std::string b((std::istreambuf_iterator<char>(stored)), std::istreambuf_iterator<char>());
    CHECK(a == b);
  }
  CHECK(pages >= 6);
  std::filesystem::remove_all(out);
}
