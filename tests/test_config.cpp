// Loading experiments: the tree as built, overrides, adapter and input plugins, and a run's outputs.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmpkit/configuration.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

const std::string kPanda = std::string(RMPKIT_SOURCE_DIR) + "/robots/panda/panda.urdf";

std::string reachConfig(const std::string& extra = "") {
  return "robot:\n  urdf: " + kPanda +
         "\n  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]\n"
         "tree:\n"
         "  hand:\n"
         "    type: map/link_point\n"
         "    params: {link: panda_hand_tcp}\n"
         "    children:\n"
         "      reach:\n"
         "        type: rmp/spring_damper\n"
         "        mission: true\n"
         "        params: {goal: [0.45, 0.25, 0.35], k_p: 25, k_d: 10, metric: 10}\n"
         "  joints:\n"
         "    type: map/joint_subset\n"
         "    children:\n"
         "      damping: {type: rmp/damping, params: {eta: 2.0, metric: 0.05}}\n"
         "simulation:\n  duration: 0.5\n  dt: 0.002\n" +
         extra;
}

Configuration load(const std::string& yaml, std::vector<std::string> overrides = {}) {
  LoadOptions options;
  options.overrides = std::move(overrides);
  return loadConfigurationFromString(yaml, "test.yaml", "", options);
}

std::string errorsOf(const std::string& yaml, std::vector<std::string> overrides = {}) {
  try {
    load(yaml, std::move(overrides));
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string tempDir(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("rmpkit_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path.string();
}

}  // namespace

TEST_CASE("a configuration builds the tree it describes", "[config]") {
  const Configuration experiment = load(reachConfig());
  const RmpTree& tree = *experiment.tree;
  REQUIRE(tree.nodes().size() == 5);
  const NodeId reach = *tree.findNode("/tree/hand/reach");
  CHECK(tree.node(reach).type == "rmp/spring_damper");
  CHECK(tree.node(reach).dim == 3);
  CHECK(tree.node(*tree.findNode("/tree/joints")).dim == 7);
  CHECK(experiment.mission_nodes == std::vector<NodeId>{reach});
  CHECK(experiment.simulation.dt == 0.002);
  CHECK(experiment.q0[3] == -2.356194);
  CHECK(tree.options().curvature_terms);
}

TEST_CASE("overrides change values, add parameters and switch options", "[config]") {
  const Configuration experiment =
      load(reachConfig(), {"tree.hand.reach.params.k_p=40", "simulation.curvature_terms=false",
                           "tree.joints.damping.weight=0.5", "seed=7", "robot.q0=[0, 0, 0, -1, 0, 1, 0]"});
  CHECK_FALSE(experiment.tree->options().curvature_terms);
  CHECK(experiment.tree->node(*experiment.tree->findNode("/tree/joints/damping")).initial.weight == 0.5);
  CHECK(experiment.seed == 7);
  CHECK(experiment.q0[3] == -1.0);
}

TEST_CASE("overrides are validated like the file and reported at the --set expression", "[config][errors]") {
  CHECK(errorsOf(reachConfig(), {"tree.hand.reach.params.k_p=-3"}) ==
        "--set tree.hand.reach.params.k_p=-3: error: /tree/hand/reach (rmp/spring_damper): parameter 'k_p' must be "
        "> 0; got -3, expected a number > 0");
  CHECK(errorsOf(reachConfig(), {"tree.hand.reach.params.kp=3"}) ==
        "--set tree.hand.reach.params.kp=3: error: /tree/hand/reach (rmp/spring_damper): unknown parameter 'kp'\n"
        "  note: did you mean 'k_p'?\n  note: accepted parameters: goal, k_p, k_d, metric, tolerance");
  CHECK(errorsOf(reachConfig(), {"simulation.dt"}) ==
        "--set simulation.dt: error: expected PATH=VALUE, for example tree.hand.reach.params.k_p=20");
  CHECK(errorsOf(reachConfig(), {"simulation..dt=1"}) == "--set simulation..dt=1: error: the path has an empty segment");
  CHECK_THAT(errorsOf(reachConfig(), {"simulation.dt=[1"}),
             Catch::StartsWith("--set simulation.dt=[1: error: the value is not valid YAML: "));
}

TEST_CASE("every error of a file is reported, in file order", "[config][errors]") {
  const std::string yaml = "robot:\n  urdf: " + kPanda + "\n  floating: true\n" +
                           "tree:\n  calm: {type: rmp/damping, params: {eta: -1}}\n"
                           "simulation:\n  duration: 1\n  dt: 0\n";
  CHECK(errorsOf(yaml) ==
        "test.yaml:3:3: error: /robot: unknown key 'floating'\n"
        "  note: did you mean 'floating_base'?\n"
        "  note: accepted keys: urdf, floating_base, base_position, base_rpy, q0, qd0, collision_bodies, packages\n"
        "test.yaml:5:43: error: /tree/calm (rmp/damping): parameter 'eta' must be >= 0; got -1, expected a number >= 0\n"
        "test.yaml:8:7: error: /simulation: key 'dt' must be in (0, 1]; got 0, expected a number in (0, 1]");
}

TEST_CASE("a bad URDF is reported at the robot's urdf key with the URDF's own messages", "[config][errors]") {
  const auto folder = tempDir("bad_urdf");
  std::filesystem::create_directories(folder);
  std::ofstream(folder + "/r.urdf") << "<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"fixed\">\n"
                                       "    <parent link=\"a\"/><child link=\"b\"/>\n  </joint>\n</robot>\n";
  const std::string yaml = "robot:\n  urdf: r.urdf\ntree:\n  calm: {type: rmp/damping}\nsimulation: {duration: 1}\n";
  try {
    loadConfigurationFromString(yaml, "exp.yaml", folder);
    FAIL("expected an error");
  } catch (const ConfigError& error) {
    CHECK(std::string(error.what()) ==
          "exp.yaml:2:9: error: /robot: cannot load the robot from '" + folder + "/r.urdf'\n"
          "  note: " + folder + "/r.urdf:4:23: error: joint 'j' names child link 'b', which does not exist\n"
          "  note: did you mean 'a'?\n"
          "  note: the tree's checks that need the robot (frames, joints, dimensions) are skipped until it loads");
  }
  std::filesystem::remove_all(folder);
}

TEST_CASE("adapter and input source plugins are loaded from the plugins list", "[config][plugins]") {
  const std::string extra = std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "/rmpkit_test_kinds.so]\n" +
                            "adapter: {type: test/switch_weights, params: {weight: 0.25, after: 0.1}}\n"
                            "input: {type: test/constant_input, params: {value: [0.5, -1]}}\n";
  const Configuration experiment = load(reachConfig(extra));
  REQUIRE(experiment.adapter);
  REQUIRE(experiment.input);
  CHECK(experiment.input->dim() == 2);
  const auto out = tempDir("adapter_run");
  const RunResult result = runExperiment(experiment, RunOptions{out, {}, {}});
  CHECK(result.ok);
  const std::string summary = readFile(out + "/summary.json");
  CHECK_THAT(summary, Catch::Contains("\"/tree/hand/reach\": {\"type\": \"rmp/spring_damper\", \"kind\": \"leaf\", "
                                      "\"dim\": 3, \"mission\": true, \"final_weight\": 0.25}"));
  const std::string log = readFile(out + "/log.csv");
  CHECK_THAT(log, Catch::Contains(",u/0,u/1,"));
  CHECK_THAT(log, Catch::Contains(",0.5,-1,"));
  std::filesystem::remove_all(out);
}

TEST_CASE("an adapter that does not fit the tree is reported at its parameter", "[config][errors]") {
  std::string yaml = reachConfig(std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "/rmpkit_test_kinds.so]\n" +
                                 "adapter: {type: test/switch_weights, params: {need_mission: true}}\n");
  yaml.replace(yaml.find("mission: true"), 13, "mission: false");
  CHECK_THAT(errorsOf(yaml), Catch::EndsWith(": error: /adapter (test/switch_weights): parameter 'need_mission': the tree has "
                                             "no mission node"));
  CHECK_THAT(errorsOf(reachConfig("adapter: {type: rmp/damping}\n")),
             Catch::Contains("error: /adapter: plugin 'rmp/damping' is a leaf policy, expected an adapter\n"
                             "  note: known adapter ids: adapter/ds_belief, adapter/task_adaptation"));
}

TEST_CASE("a run writes log.csv and summary.json that agree with a direct simulation", "[config][run]") {
  const Configuration experiment = load(reachConfig());
  const auto out = tempDir("run");
  const RunResult result = runExperiment(experiment, RunOptions{out, {}, {}});
  REQUIRE(result.ok);
  CHECK(result.steps == 250);
  CHECK(result.stop_reason == "duration");

  // The same tree stepped by hand, with semi-implicit Euler.
  const RmpTree& tree = *experiment.tree;
  TreeData data = tree.createData();
  Eigen::VectorXd q = experiment.q0, v = experiment.qd0;
  for (int k = 0; k < 250; ++k) {
    v += 0.002 * tree.step(data, q, v, k * 0.002);
    experiment.robot->integrate(q, v, 0.002, q);
  }
  CHECK((result.final_q - q).norm() < 1e-12);

  const std::string log = readFile(out + "/log.csv");
  std::istringstream lines(log);
  std::string header;
  std::getline(lines, header);
  CHECK_THAT(header, Catch::StartsWith("t,q/panda_joint1,"));
  CHECK_THAT(header, Catch::Contains(",qd/panda_joint7,weight/tree/hand,weight/tree/hand/reach,weight/tree/joints,"
                                     "weight/tree/joints/damping,status/tree/hand/reach,status/tree/joints/damping,"
                                     "condition,error/tree/hand/reach"));
  int rows = 0;
  std::string last;
  for (std::string line; std::getline(lines, line);) {
    ++rows;
    last = line;
  }
  CHECK(rows == 250 / 10 + 1);
  // The last column is the target's goal error at the last step (k = 250 is logged), for `rmpkit plot`.
  CHECK(std::stod(last.substr(last.rfind(',') + 1)) == Approx(result.targets.at(0).final_error).epsilon(1e-8));
  const std::string summary = readFile(out + "/summary.json");
  CHECK_THAT(summary, Catch::Contains("\"joint_limits\": {\"panda_joint1\": {\"type\": \"revolute\", \"lower\": -2.8973, "
                                      "\"upper\": 2.8973, \"velocity\": 2.17"));
  REQUIRE(result.targets.at(0).goal.size() == 3);
  CHECK(Eigen::Vector3d(result.targets[0].goal.data()).isApprox(Eigen::Vector3d(0.45, 0.25, 0.35), 1e-12));
  for (const char* key : {"\"config\": \"test.yaml\"", "\"seed\": 0", "\"steps\": 250", "\"wall_time_s\": ",
                          "\"final_q\": [", "\"nan_events\": 0", "\"joint_limit_violations\": 0", "\"status\": \"ok\""})
    CHECK_THAT(summary, Catch::Contains(key));
  std::filesystem::remove_all(out);
}

TEST_CASE("a --set below a YAML alias changes that place only, below its anchor every place", "[config][errors]") {
  const std::string yaml = "robot:\n  urdf: " + kPanda + "\ntree:\n  hand:\n    type: map/link_point\n"
                           "    params: {link: panda_hand_tcp}\n    children:\n"
                           "      reach: {type: rmp/spring_damper, params: &gains {goal: [0.45, 0.25, 0.35], k_p: 25, "
                           "k_d: 10, metric: 10}}\n"
                           "      reach2: {type: rmp/spring_damper, params: *gains}\nsimulation: {duration: 0.1}\n";
  CHECK(errorsOf(yaml) == "no error");
  // At the alias: reach2 gets its own copy; reach keeps k_p = 25 (yaml-cpp's one shared node changed both before).
  CHECK(errorsOf(yaml, {"tree.hand.reach2.params.k_p=-1"}) ==
        "--set tree.hand.reach2.params.k_p=-1: error: /tree/hand/reach2 (rmp/spring_damper): parameter 'k_p' must be "
        "> 0; got -1, expected a number > 0");
  // Two sets in the alias: the second lands in the copy the first made.
  CHECK(errorsOf(yaml, {"tree.hand.reach2.params.k_p=30", "tree.hand.reach2.params.k_d=-2"}) ==
        "--set tree.hand.reach2.params.k_d=-2: error: /tree/hand/reach2 (rmp/spring_damper): parameter 'k_d' must be "
        ">= 0; got -2, expected a number >= 0");
  // At the anchor: as an edit of the file would, every place that uses it changes; the alias's error at the alias.
  CHECK(errorsOf(yaml, {"tree.hand.reach.params.k_p=-1"}) ==
        "--set tree.hand.reach.params.k_p=-1: error: /tree/hand/reach (rmp/spring_damper): parameter 'k_p' must be > 0; "
        "got -1, expected a number > 0\n--set tree.hand.reach.params.k_p=-1: error: /tree/hand/reach2 "
        "(rmp/spring_damper): parameter 'k_p' must be > 0; got -1, expected a number > 0\n  note: reached through the "
        "alias *gains at test.yaml:9:49 (tree.hand.reach2.params), whose anchor the --set changed");
}

TEST_CASE("a plugin whose createWorkspace() throws is a configuration error at its node", "[config][errors]") {
  const std::string plugins = std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "/rmpkit_test_kinds.so]\n";
  std::string yaml = reachConfig(plugins);
  yaml.replace(yaml.find("  joints:"), 0, "  broken: {type: test/workspace_throws}\n");
  CHECK_THAT(errorsOf(yaml), Catch::Contains("test.yaml:13:18: error: /tree/broken (test/workspace_throws): cannot be "
                                             "created: test/workspace_throws: thrown on purpose"));
  CHECK_THAT(errorsOf(yaml, {"tree.broken.params.foreign=true"}),
             Catch::Contains("test.yaml:13:18: error: /tree/broken (test/workspace_throws): cannot be created: its "
                             "createWorkspace() threw a value that is not a std::exception"));
  CHECK_THAT(errorsOf(reachConfig(plugins + "adapter: {type: test/switch_weights, params: {workspace_throws_int: true}}\n")),
             Catch::Contains("error: /adapter (test/switch_weights): cannot be created: its createWorkspace() threw a "
                             "value that is not a std::exception"));
}

TEST_CASE("a leaf that throws is left out, and what it threw is kept: in the summary and the run's result",
          "[config][run]") {
  std::string yaml = reachConfig(std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "/rmpkit_test_kinds.so]\n");
  for (bool foreign : {false, true}) {
    std::string with = yaml;
    with.replace(with.find("  joints:"), 0,
                 std::string("  broken: {type: test/throw_after, params: {after: 0.1, foreign: ") +
                     (foreign ? "true" : "false") + "}}\n");
    const auto out = tempDir("throw_run");
    const RunResult result = runExperiment(load(with, {"simulation.duration=0.2"}), RunOptions{out, {}, {}});
    CHECK(result.ok);
    CHECK(result.fault_events == 51);  // t = 0.1 ... 0.2 at dt 0.002
    const std::string text = foreign ? "an exception that is not a std::exception" : "test/throw_after: thrown on purpose";
    CHECK(result.fault_notes == std::vector<std::string>{"/tree/broken (test/throw_after): 51 faults, the last one threw '" +
                                                         text + "'"});
    CHECK_THAT(readFile(out + "/summary.json"),
               Catch::Contains("\"/tree/broken\": {\"status\": \"threw\", \"type\": \"test/throw_after\", "
                               "\"threw\": \"" + text + "\"}"));
  }
}

TEST_CASE("a leaf that turns NaN is left out, counted by path, and max_faults makes the run fail", "[config][run]") {
  const std::string plugins = std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "]\n";
  std::string yaml = reachConfig(plugins);
  yaml.replace(yaml.find("  joints:"), 0, "  broken: {type: test/nan_after, params: {after: 0.1}}\n");
  // A whole directory with broken test plugins is refused, with every problem.
  CHECK_THAT(errorsOf(yaml), Catch::Contains("rmpkit_abi_mismatch.so: error: plugin ABI version 999") &&
                                 Catch::Contains("rmpkit_not_a_plugin.so: error: not an rmpkit plugin library"));
  yaml.replace(yaml.find(plugins), plugins.size(),
               std::string("plugins: [") + RMPKIT_TEST_PLUGIN_DIR + "/rmpkit_test_kinds.so]\n");
  const auto out = tempDir("nan_run");
  const RunResult result = runExperiment(load(yaml), RunOptions{out, {}, {}});
  CHECK(result.ok);
  CHECK(result.fault_events == 201);  // t = 0.1 ... 0.5 at dt 0.002
  CHECK(result.final_q.allFinite());
  CHECK_THAT(readFile(out + "/summary.json"), Catch::Contains("\"faults_by_node\": {\"/tree/broken\": 201}"));
  CHECK_THAT(readFile(out + "/log.csv"), Catch::Contains(",non_finite,"));

  CHECK_THAT(readFile(out + "/summary.json"),
             Catch::Contains("\"last_fault_by_node\": {\"/tree/broken\": {\"status\": \"non_finite\", \"type\": "
                             "\"test/nan_after\"}}"));
  CHECK(result.fault_notes == std::vector<std::string>{"/tree/broken (test/nan_after): 201 faults, the last one non_finite"});

  const RunResult failed = runExperiment(load(yaml, {"simulation.max_faults=5"}), RunOptions{out, {}, {}});
  CHECK_FALSE(failed.ok);
  CHECK(failed.stop_reason == "too_many_faults");
  CHECK(failed.fault_events == 6);
  CHECK_THAT(readFile(out + "/summary.json"), Catch::Contains("\"status\": \"failed\""));
  std::filesystem::remove_all(out);
}

TEST_CASE("stop_speed ends a settled run early", "[config][run]") {
  const Configuration experiment = load(reachConfig(), {"simulation.duration=5", "simulation.stop_speed=1e-3",
                                                     "simulation.stop_hold=0.1"});
  const RunResult result = runExperiment(experiment, RunOptions{"", {}, {}});
  CHECK(result.ok);
  CHECK(result.stop_reason == "settled");
  CHECK(result.t_end < 4.0);
  CHECK(result.final_qd.norm() < 1e-3);
}

TEST_CASE("parseParameters validates a snippet against a schema", "[config]") {
  ParamSchema schema;
  schema.integer("count", "how many", "").min(1).defaultsTo(2LL);
  schema.enumeration("mode", {"fast", "slow"}, "speed").defaultsTo(std::string("fast"));
  schema.boolean("flag", "a switch").defaultsTo(false);
  const Parameters p = parseParameters("{count: 3, mode: slow}", schema, "s.yaml");
  CHECK(p.integer("count") == 3);
  CHECK(p.string("mode") == "slow");
  CHECK_FALSE(p.boolean("flag"));
  REQUIRE_THROWS_WITH(parseParameters("{mode: slw}", schema, "s.yaml", "/x", "my/plugin"),
                      "s.yaml:1:8: error: /x (my/plugin): parameter 'mode' is not a known choice; got 'slw', expected "
                      "one of 'fast' or 'slow'\n  note: did you mean 'slow'?");
  REQUIRE_THROWS_WITH(parseParameters("{count: 1.5}", schema, "s.yaml"),
                      "s.yaml:1:9: error: parameter 'count' has the wrong type; got '1.5', expected an integer >= 1");
  REQUIRE_THROWS_WITH(parseParameters("{flag: maybe}", schema, "s.yaml"),
                      "s.yaml:1:8: error: parameter 'flag' has the wrong type; got 'maybe', expected true or false");
}

TEST_CASE("the annotated example of docs/config.md is a valid configuration", "[config][docs]") {
  const std::string doc = readFile(std::string(RMPKIT_SOURCE_DIR) + "/docs/config.md");
  const auto start = doc.find("```yaml\n");
  REQUIRE(start != std::string::npos);
  const auto end = doc.find("```", start + 8);
  const std::string yaml = doc.substr(start + 8, end - start - 8);
  // Its paths are written as from configs/examples/.
  const Configuration experiment = loadConfigurationFromString(yaml, "docs/config.md", std::string(RMPKIT_SOURCE_DIR) +
                                                                                      "/configs/examples");
  CHECK(experiment.tree->nodes().size() == 5);
  CHECK(experiment.world.obstacles.size() == 2);
  CHECK(experiment.mission_nodes.size() == 1);
}

TEST_CASE("a plain vector-space root needs no URDF: the space section", "[config][space]") {
  const Configuration point = loadConfiguration(test::sourcePath("configs/examples/point_2d.yaml"));
  CHECK(point.robot == nullptr);
  REQUIRE(point.tree);
  CHECK(point.tree->rootDim() == 2);
  CHECK(point.qd0 == Eigen::Vector2d(0.0, 0.3));
  CHECK(configurationNames(point) == std::vector<std::string>{"x0", "x1"});
  const auto out = test::scratchPath("rmpkit_space_run");
  const RunResult result = runExperiment(point, RunOptions{out, {}, {}});
  REQUIRE(result.ok);
  CHECK((result.final_q - Eigen::Vector2d(1.0, 0.5)).norm() < 1e-3);  // at the goal
  std::ifstream log(out + "/log.csv");
  std::string header;
  std::getline(log, header);
  CHECK(header.rfind("t,q/x0,q/x1,qd/x0,qd/x1,weight/tree/target", 0) == 0);
  std::filesystem::remove_all(out);

  auto errors = [](const std::string& yaml) {
    try {
      loadConfigurationFromString(yaml, "space.yaml", test::sourcePath("configs/examples"));
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string tree = "tree: {calm: {type: rmp/damping}}\nsimulation: {duration: 1}\n";
  CHECK(errors("space: {dim: 2, q0: [1, 2, 3]}\n" + tree) ==
        "space.yaml:1:21: error: /space: key 'q0' has the wrong size; got 3 values, expected dim = 2");
  CHECK(errors("space: {dim: 0}\n" + tree) ==
        "space.yaml:1:14: error: /space: key 'dim' must be in [1, 1000]; got 0, expected an integer in [1, 1000]");
  CHECK(errors("robot: {urdf: ../../robots/panda/panda.urdf}\nspace: {dim: 2}\n" + tree) ==
        "space.yaml:2:1: error: /space: the file has both a 'robot' and a 'space' section; expected one: a robot from "
        "its URDF, or a plain vector space of a given dimension");
  CHECK_THAT(errors("space: {dim: 3}\ntree: {hand: {type: map/link_point, params: {link: tip}}}\nsimulation: {duration: 1}\n"),
             Catch::StartsWith("space.yaml:2:21: error: /tree/hand (map/link_point): needs a robot, and this tree has none"));
}
