// `rmpkit step`: one control step of a configuration's controller, checked bit for bit against rmpkit::Controller::step
// of the same configuration, and every argument problem by message with exit code 2.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "rmpkit/configuration.hpp"
#include "rmpkit/controller.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;
using rmpkit::test::CliRun;
using rmpkit::test::runCli;

namespace {

/// The numbers of the flat JSON list `"key": [...]` (the first one in the text).
Eigen::VectorXd jsonList(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\": [");
  REQUIRE(at != std::string::npos);
  const std::size_t open = text.find('[', at), close = text.find(']', open);
  std::vector<double> values;
  const std::string inner = text.substr(open + 1, close - open - 1);
  for (std::size_t begin = 0; begin < inner.size();) {
    const std::size_t comma = std::min(inner.find(',', begin), inner.size());
    values.push_back(std::strtod(inner.substr(begin, comma - begin).c_str(), nullptr));  // round-trips %.17g
    begin = comma + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

/// "v1,v2,..." with 17 significant digits, for --q, --qd and --u.
std::string argumentText(const Eigen::VectorXd& values) {
  std::string text;
  char buffer[32];
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%.17g", values[i]);
    text += (i ? "," : "") + std::string(buffer);
  }
  return text;
}

const std::string kReach = test::sourcePath("configs/examples/panda_reach.yaml");
const std::string kFreeFlyer = test::sourcePath("configs/inspection/free_flyer.yaml");

/// The library's own step of a configuration at (q, v, t), optionally with u_H given.
struct LibraryStep {
  Configuration config;
  std::unique_ptr<Controller> controller;
  LibraryStep(const std::string& file, const LoadOptions& options = {}) : config(loadConfiguration(file, options)) {
    controller = std::make_unique<Controller>(config);
  }
  const Eigen::VectorXd& step(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t,
                              const Eigen::VectorXd* u = nullptr) {
    if (u != nullptr) controller->setInput(*u);
    return controller->step(q, v, t);
  }
};

}  // namespace

TEST_CASE("rmpkit step gives Controller::step's q̈ bit for bit, at the configuration's state and at any other",
          "[cli][step]") {
  LibraryStep library(kReach);
  const Eigen::VectorXd qdd0 = library.step(library.config.q0, library.config.qd0, 0.0);
  const CliRun plain = runCli("step " + kReach);
  REQUIRE(plain.exit_code == 0);
  CHECK(plain.err.empty());
  CHECK_THAT(plain.out, Catch::StartsWith("qdd: [") && Catch::EndsWith("]\n"));
  CHECK(jsonList("\"qdd\": " + plain.out.substr(5), "qdd") == qdd0);  // every bit
  CHECK(qdd0.norm() > 1.0);  // the hand is far from its goal: a real acceleration, not zeros

  std::mt19937 rng(15);
  const RobotModel& robot = *library.config.robot;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(robot, rng), v = test::randomVelocity(robot, rng, 1.0);
    const double t = 0.25 * trial;
    LibraryStep fresh(kReach);
    const Eigen::VectorXd expected = fresh.step(q, v, t);
    const CliRun run = runCli("step " + kReach + " --q " + argumentText(q) + " --qd " + argumentText(v) + " --t " +
                              std::to_string(t) + " --json");
    REQUIRE(run.exit_code == 0);
    INFO(run.out);
    CHECK(jsonList(run.out, "qdd") == expected);
    CHECK(jsonList(run.out, "q") == q);
    CHECK(jsonList(run.out, "qd") == v);
  }
}

TEST_CASE("rmpkit step --json reports every leaf's status and weight and the resolve report", "[cli][step]") {
  const CliRun run = runCli("step " + kReach + " --json --set tree.hand.reach.weight=0.5 --set "
                            "tree.joints.posture.enabled=false");
  REQUIRE(run.exit_code == 0);
  LoadOptions options;
  options.overrides = {"tree.hand.reach.weight=0.5", "tree.joints.posture.enabled=false"};
  LibraryStep library(kReach, options);
  CHECK(jsonList(run.out, "qdd") == library.step(library.config.q0, library.config.qd0, 0.0));
  CHECK_THAT(run.out, Catch::Contains("\"leaves\": [{\"path\": \"/tree/hand/reach\", \"type\": \"rmp/spring_damper\", "
                                      "\"status\": \"active\", \"weight\": 0.5}, {\"path\": \"/tree/joints/damping\", "
                                      "\"type\": \"rmp/damping\", \"status\": \"active\", \"weight\": 1}, {\"path\": "
                                      "\"/tree/joints/posture\", \"type\": \"rmp/spring_damper\", \"status\": "
                                      "\"disabled\", \"weight\": 1}]"));
  char condition[64];
  std::snprintf(condition, sizeof condition, "%.17g", library.controller->data().resolveReport().condition_number);
  CHECK_THAT(run.out, Catch::Contains(std::string("\"resolve\": {\"condition_number\": ") + condition +
                                      ", \"used_pseudo_inverse\": false, \"result_finite\": true}"));
  CHECK_THAT(run.out, Catch::Contains("\"u\": [], \"u_source\": \"none\""));
}

TEST_CASE("rmpkit step takes u_H from the input source, or from --u, through the adapter", "[cli][step]") {
  LibraryStep library(kFreeFlyer);
  const Configuration& config = library.config;
  REQUIRE(config.input != nullptr);
  REQUIRE(config.adapter != nullptr);
  const Eigen::VectorXd expected = library.step(config.q0, config.qd0, 0.5);
  const Eigen::VectorXd u_source = library.controller->input();
  const CliRun from_source = runCli("step " + kFreeFlyer + " --t 0.5 --json");
  REQUIRE(from_source.exit_code == 0);
  CHECK(jsonList(from_source.out, "qdd") == expected);
  CHECK(jsonList(from_source.out, "u") == u_source);
  CHECK_THAT(from_source.out, Catch::Contains("\"u_source\": \"input/simulated_operator\""));

  // The operator's delay gives a first step no evidence; without it one step's likelihoods show the input.
  const std::string no_delay = "adapter.params.operator_delay=0";
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(library.controller->inputDim(), 0.7);
  LibraryStep prompt(kFreeFlyer, LoadOptions{{no_delay}, {}, {}, {}});
  const Eigen::VectorXd without_u = prompt.step(config.q0, config.qd0, 0.5);
  LibraryStep given(kFreeFlyer, LoadOptions{{no_delay}, {}, {}, {}});
  const Eigen::VectorXd with_u = given.step(config.q0, config.qd0, 0.5, &u);
  const CliRun run =
      runCli("step " + kFreeFlyer + " --t 0.5 --set " + no_delay + " --u " + argumentText(u) + " --json");
  REQUIRE(run.exit_code == 0);
  CHECK(jsonList(run.out, "qdd") == with_u);
  CHECK(jsonList(run.out, "u") == u);
  CHECK_THAT(run.out, Catch::Contains("\"u_source\": \"--u\""));
  CHECK(with_u == without_u);  // a first step has no elapsed time: the weights have not moved yet
  CHECK(given.controller->adapterChannels() != prompt.controller->adapterChannels());  // the input reached the adapter
}

TEST_CASE("rmpkit step refuses bad arguments by message with exit code 2", "[cli][step]") {
  struct Case {
    std::string arguments, message;
  };
  const std::string seven = " --q 0,0,0,-1.5,0,1.5,0";
  const std::vector<Case> cases = {
      {"", "rmpkit step: error: missing configuration file\nusage: rmpkit step FILE"},
      {kReach + " " + kReach, "rmpkit step: error: step takes one configuration file\n"},
      {kReach + " --q 0,0,0", "rmpkit step: error: --q has 3 values, expected nq = 7 (panda_joint1, panda_joint2, "
                              "panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7)\n"},
      {kReach + seven + " --qd 1,2", "rmpkit step: error: --qd has 2 values, expected nv = 7 (panda_joint1, "},
      {kReach + " --q 0,0,0,nan,0,0,0", "rmpkit step: error: --q: 'nan' is not a finite number (in '0,0,0,nan,0,0,0')\n"},
      {kReach + " --q 0,0,0,inf,0,0,0", "rmpkit step: error: --q: 'inf' is not a finite number"},
      {kReach + " --q 0,0,0,0x1,0,0,0", "rmpkit step: error: --q: '0x1' is not a finite number"},
      {kReach + " --q 0,0,0,1e999,0,0,0", "rmpkit step: error: --q: '1e999' is not a finite number"},
      {kReach + " --q 0,0,0,0,0,0,0,", "rmpkit step: error: --q: an empty entry is not a finite number"},
      {kReach + " --q 0,,0,0,0,0,0", "rmpkit step: error: --q: an empty entry is not a finite number"},
      {kReach + " --q 1..2,0,0,0,0,0,0", "rmpkit step: error: --q: '1..2' is not a finite number"},
      {kReach + " --t abc", "rmpkit step: error: --t: 'abc' is not a finite number (in 'abc')\n"},
      {kReach + " --t nan", "rmpkit step: error: --t: 'nan' is not a finite number"},
      {kReach + " --t -1", "rmpkit step: error: --t: expected one time >= 0 s, got '-1'\n"},
      {kReach + " --t 1,2", "rmpkit step: error: --t: expected one time >= 0 s, got '1,2'\n"},
      {kReach + " --u 1", "rmpkit step: error: --u: this configuration reads no operator input (no input source, "
                          "input_space or adapter that reads u_H)\n"},
      {kFreeFlyer + " --u 1,2,3,4,5,6,7,8,9", "rmpkit step: error: --u has 9 values, expected dim u_H = "},
      {kFreeFlyer + " --q 0,0,1,1,1,0,0", "rmpkit step: error: --q: the quaternion of floating joint"},
      {kReach + " --q", "rmpkit step: error: --q needs a value\n"},
      {kReach + " --frobnicate", "rmpkit step: error: unknown option '--frobnicate'\n"},
      {kReach + " --quiet", "rmpkit step: error: unknown option '--quiet'\n"},
      {kReach + " --out x", "rmpkit step: error: unknown option '--out'\n"},
      {kReach + " --seed -3", "rmpkit step: error: --seed: expected a whole number from 0 to 18446744073709551615; got '-3'\n"},
  };
  for (const auto& c : cases) {
    INFO("rmpkit step " << c.arguments);
    const CliRun run = runCli("step " + c.arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith(c.message));
    CHECK(run.out.empty());
  }
  const CliRun bad_config = runCli("step " + test::sourcePath("tests/bad_configs/24_unknown_plugin_id.yaml"));
  CHECK(bad_config.exit_code == 2);
  CHECK_THAT(bad_config.err, Catch::Contains("unknown plugin id 'rmp/spring_dampr'"));
}

TEST_CASE("rmpkit step and describe take a vector-space configuration (no robot)", "[cli][step]") {
  const std::string point = test::sourcePath("configs/examples/point_2d.yaml");
  LibraryStep library(point);
  REQUIRE(library.config.robot == nullptr);
  const Eigen::VectorXd q = (Eigen::VectorXd(2) << 1.0, -0.5).finished(), v = (Eigen::VectorXd(2) << 0.2, 0.1).finished();
  const Eigen::VectorXd expected = library.step(q, v, 0.0);
  const CliRun run = runCli("step " + point + " --q 1,-0.5 --qd 0.2,0.1 --json");
  REQUIRE(run.exit_code == 0);
  CHECK(jsonList(run.out, "qdd") == expected);
  const CliRun wrong = runCli("step " + point + " --qd 1,0,3");
  CHECK(wrong.exit_code == 2);
  CHECK(wrong.err == "rmpkit step: error: --qd has 3 values, expected the space's dim = 2\n");
  const CliRun describe = runCli("describe " + point);
  REQUIRE(describe.exit_code == 0);
  CHECK_THAT(describe.out, Catch::Contains("no robot: a vector space of dimension 2\n") &&
                               Catch::Contains("/tree/target  rmp/position_target  leaf policy, dim 2"));
}
