// input/csv_replay: held and interpolated values, outside the recording, every kind of bad file by message,
// no allocation per step.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "rmpkit/configuration.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const auto path = test::scratchPath(name);
  std::ofstream(path) << text;
  return path;
}

std::string config(const std::string& params) {
  return "robot:\n  urdf: " + test::sourcePath("robots/planar_3link/planar_3link.urdf") + "\n"
         "tree:\n  tool:\n    type: map/link_point\n    params: {link: tool}\n"
         "    children:\n      calm: {type: rmp/damping}\n"
         "input_space: {nodes: [/tree/tool], select: [0, 1], scale: [0.5, 0.5]}\n"
         "input: {type: input/csv_replay, params: " + params + "}\n"
         "simulation: {duration: 1.0, dt: 0.01}\n";
}

struct Replay {
  Configuration experiment;
  TreeData data;
  std::unique_ptr<Workspace> workspace;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  explicit Replay(const std::string& params)
      : experiment(loadConfigurationFromString(config(params), "replay.yaml", "")),
        data(experiment.tree->createData()),
        workspace(experiment.input->createWorkspace(*experiment.tree)) {}
  Eigen::VectorXd at(double t) {
    REQUIRE(experiment.input->update(InputSourceInput{*experiment.tree, data, t, 0.01}, u, workspace.get()));
    return u;
  }
};

std::string errorOf(const std::string& params) {
  try {
    loadConfigurationFromString(config(params), "replay.yaml", "");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

const std::string kRecording = "t,u1,u2\n0.5,1,0\n1.0,0,-1\n2.0,0.5,0.5\n";

}  // namespace

TEST_CASE("input/csv_replay holds or interpolates the recorded input", "[csv_replay]") {
  const std::string file = writeFile("rmpkit_replay.csv", kRecording);
  Replay hold("{file: " + file + "}");
  CHECK(hold.experiment.input->dim() == 2);
  CHECK(hold.at(0.2) == Eigen::Vector2d(0, 0));        // before the first sample: zero
  CHECK(hold.at(0.5) == Eigen::Vector2d(1, 0));
  CHECK(hold.at(0.9) == Eigen::Vector2d(1, 0));        // held
  CHECK(hold.at(1.5) == Eigen::Vector2d(0, -1));
  CHECK(hold.at(2.5) == Eigen::Vector2d(0, 0));        // after the last: zero
  CHECK(hold.at(0.6) == Eigen::Vector2d(1, 0));        // time going back (a new run) is fine
  Replay linear("{file: " + file + ", interpolation: linear, outside: hold}");
  CHECK(linear.at(0.0) == Eigen::Vector2d(1, 0));      // before: the first sample
  CHECK((linear.at(0.75) - Eigen::Vector2d(0.5, -0.5)).norm() < 1e-15);
  CHECK((linear.at(1.5) - Eigen::Vector2d(0.25, -0.25)).norm() < 1e-15);
  CHECK(linear.at(3.0) == Eigen::Vector2d(0.5, 0.5));  // after: the last sample
  Replay shifted("{file: " + file + ", time_offset: 1.0}");
  CHECK(shifted.at(1.6) == Eigen::Vector2d(1, 0));
}

TEST_CASE("input/csv_replay names the line and cell of a bad recording", "[csv_replay]") {
  CHECK_THAT(errorOf("{file: /nonexistent/rec.csv}"), Catch::Contains("parameter 'file': cannot read '/nonexistent/rec.csv'"));
  const std::string cell = writeFile("rmpkit_replay_cell.csv", "t,u1,u2\n0,1,2\n0.1,x,2\n");
  CHECK_THAT(errorOf("{file: " + cell + "}"), Catch::Contains(cell + ":3: cell 2 is not a finite decimal number; got 'x'"));
  const std::string columns = writeFile("rmpkit_replay_columns.csv", "t,u1,u2\n0,1,2,3\n");
  CHECK_THAT(errorOf("{file: " + columns + "}"),
             Catch::Contains(columns + ":2: 4 cells; expected 3 (t and one per coordinate of H)"));
  const std::string back = writeFile("rmpkit_replay_back.csv", "t,u1,u2\n0.5,1,2\n0.5,1,2\n");
  CHECK_THAT(errorOf("{file: " + back + "}"), Catch::Contains(back + ":3: time 0.5 does not increase; expected t > 0.5"));
  const std::string close = writeFile("rmpkit_replay_close.csv", "t,u1,u2\n2e-7,1,2\n1e-7,1,2\n");  // not "0.000000"
  CHECK_THAT(errorOf("{file: " + close + "}"),
             Catch::Contains(close + ":3: time 1e-07 does not increase; expected t > 2e-07"));
  const std::string nan = writeFile("rmpkit_replay_nan.csv", "t,u1,u2\n0.5,nan,2\n");
  CHECK_THAT(errorOf("{file: " + nan + "}"), Catch::Contains(nan + ":2: cell 2 is not a finite decimal number; got 'nan'"));
  const std::string hex = writeFile("rmpkit_replay_hex.csv", "t,u1,u2\n0,0x1,2\n");  // std::stod read it as 1
  CHECK_THAT(errorOf("{file: " + hex + "}"), Catch::Contains(hex + ":2: cell 2 is not a finite decimal number; got '0x1'"));
  const std::string no_header = writeFile("rmpkit_replay_no_header.csv", "0,0.1,0\n0.5,1,2\n");  // a sample lost
  CHECK_THAT(errorOf("{file: " + no_header + "}"),
             Catch::Contains(no_header + ":1: the first line is a sample ('0,0.1,0'), not a header; expected a header "
                                         "line first, e.g. t,u_1,...,u_2"));
  const std::string header = writeFile("rmpkit_replay_header.csv", "t,u1\n0,1,2\n");
  CHECK_THAT(errorOf("{file: " + header + "}"),
             Catch::Contains(header + ":1: the header has 2 columns; expected 3 (t and one per coordinate of H)"));
  CHECK_THAT(errorOf("{file: " + std::filesystem::temp_directory_path().string() + "}"),
             Catch::Contains("it is a folder, not a file"));
  const std::string empty = writeFile("rmpkit_replay_empty.csv", "t,u1,u2\n");
  CHECK_THAT(errorOf("{file: " + empty + "}"), Catch::Contains(empty + ": no samples after the header"));
  CHECK_THAT(errorOf("{file: " + empty + ", interpolation: cubic}"),
             Catch::Contains("parameter 'interpolation' is not a known choice; got 'cubic', expected one of 'hold' or 'linear'"));
}

TEST_CASE("a replay step allocates nothing", "[csv_replay]") {
  Replay linear("{file: " + writeFile("rmpkit_replay.csv", kRecording) + ", interpolation: linear}");
  linear.at(0.0);
  const InputSource& input = *linear.experiment.input;
  test::startCountingAllocations();
  for (int k = 0; k < 300; ++k)
    input.update(InputSourceInput{*linear.experiment.tree, linear.data, 0.01 * k, 0.01}, linear.u, linear.workspace.get());
  CHECK(test::stopCountingAllocations() == 0);
}
