// The viewer's C++ side: the page's input messages read strictly, the page template filled safely, a run's view
// built from its scene.json and log.csv (with located errors), the goals' frames on the surface charts, and the
// closest pair's witness points in log.csv against the distance they measure.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <catch2/catch.hpp>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/errors.hpp"
#include "rmpkit/view/viewer_page.hpp"
#include "rmpkit/view/web_server.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  return cells;
}

std::string errorOf(const std::string& dir) {
  try {
    view::writeRunView(dir);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the page's input message is read strictly: shape, dimension, finite numbers in [-1, 1]", "[view]") {
  live::BrowserInputSample s;
  CHECK(view::parseInputMessage(R"({"type":"input","u":[0.5,-1,0],"arm":3,"hold":true})", 3, s) == "");
  CHECK(s.dim == 3);
  CHECK(s.direction[0] == 0.5);
  CHECK(s.direction[1] == -1.0);
  CHECK(s.arm_presses == 3);
  CHECK(s.hold);
  CHECK(view::parseInputMessage(R"( { "u" : [ 1e-1 , 0 ] , "type" : "input" } )", 2, s) == "");
  CHECK(s.direction[0] == 0.1);
  for (const char* text : {"", "null", "[]", "{}", R"({"type":"input"})", R"({"type":"input","u":[0,0]}x)",
                           R"({"type":"input","u":[0,0],"u":[0,0]})", R"({"type":"input","u":[0,0],"arm":-1})",
                           R"({"type":"input","u":[0,0],"arm":1.5})", R"({"type":"input","u":[0,,0]})",
                           R"({"type":"in\"put","u":[0,0]})", R"({"type":"input","u":[0,0],"hold":1})",
                           R"({"type":"input","u":[01.,0]})"}) {
    INFO(text);
    CHECK(view::parseInputMessage(text, 2, s) == "malformed");
  }
  CHECK(view::parseInputMessage(R"({"type":"input","u":[0,0,0]})", 2, s) == "wrong_dimension");
  for (const char* text : {R"({"type":"input","u":[NaN,0]})", R"({"type":"input","u":[0,Infinity]})",
                           R"({"type":"input","u":[1e400,0]})", R"({"type":"input","u":[null,0]})",
                           R"({"type":"input","u":[1.0001,0]})"}) {
    INFO(text);
    CHECK(view::parseInputMessage(text, 2, s) == "non_finite");
  }
  CHECK(s.direction[0] == 0.1);  // a refused message leaves the sample as it was
}

TEST_CASE("the page template gets the data with every '<' escaped, so no text in it can end the script", "[view]") {
  const std::string page = test::scratchPath("template.html");
  std::ofstream(page) << "<script>__RMPKIT_DATA__</script>";
  setenv("RMPKIT_VIEWER_PAGE", page.c_str(), 1);
  CHECK(view::viewerPage(R"({"urdf":"<robot></script>"})") == R"(<script>{"urdf":"\u003crobot>\u003c/script>"}</script>)");
  std::ofstream(page) << "<html>no placeholder</html>";
  CHECK_THROWS_WITH(view::viewerPage("{}"), page + ": error: not a viewer template (no __RMPKIT_DATA__)");
  unsetenv("RMPKIT_VIEWER_PAGE");
}

TEST_CASE("rmpkit view: a run's page holds its scene and the logged columns the viewer draws", "[view]") {
  const std::string dir = test::scratchPath("view_run");
  const test::CliRun run = test::runCli("run " + test::sourcePath("configs/inspection/free_flyer.yaml") + " --out " + dir +
                                        " --quiet --set simulation.duration=2");
  REQUIRE(run.exit_code == 0);
  const test::CliRun viewed = test::runCli("view " + dir);
  REQUIRE(viewed.exit_code == 0);
  CHECK_THAT(viewed.out, Catch::StartsWith("wrote " + dir + "/view.html ("));
  const std::string page = readAll(dir + "/view.html");
  const std::string scene = readAll(dir + "/scene.json");
  CHECK(page.find("__RMPKIT_DATA__") == std::string::npos);
  // The log's weight of task 1 at its last row, in the page to 6 digits.
  std::istringstream log(readAll(dir + "/log.csv"));
  std::string header_line, line, last;
  std::getline(log, header_line);
  std::size_t rows = 0;
  while (std::getline(log, line)) last = line, ++rows;
  const auto header = split(header_line), cells = split(last);
  const auto column = std::find(header.begin(), header.end(), "weight/tree/chart/task1") - header.begin();
  char expected[40];
  std::snprintf(expected, sizeof expected, ",%.6g]", std::stod(cells[static_cast<std::size_t>(column)]));
  const std::size_t at = page.find("\"weight/tree/chart/task1\":[");
  REQUIRE(at != std::string::npos);
  CHECK(page.substr(page.find(']', at) + 1 - std::strlen(expected), std::strlen(expected)) == expected);
  CHECK_THAT(viewed.out, Catch::Contains(std::to_string(rows) + " of " + std::to_string(rows) + " log rows"));
  CHECK(page.find("\"weight/tree/chart\":") == std::string::npos);  // maps' weights are not drawn: left out
  CHECK(page.find("\"status/") == std::string::npos);
  CHECK(scene.find("\"tool_links\": [\"tool_tip\"") != std::string::npos);

  SECTION("a log cut short is an error at its line") {
    std::ofstream(dir + "/log.csv", std::ios::app) << "1,2,3\n";
    CHECK(errorOf(dir) == dir + "/log.csv:" + std::to_string(rows + 2) + ": error: 3 cells; the header has " +
                              std::to_string(header.size()) + " (a log cut short?)");
  }
  SECTION("a cell that is not a number is an error at its line and column") {
    std::string bad = last;
    bad.replace(0, bad.find(','), "0x1");  // t in hexadecimal (strtod read it as 1)
    std::ofstream(dir + "/log.csv", std::ios::app) << bad << "\n";
    CHECK(errorOf(dir) == dir + "/log.csv:" + std::to_string(rows + 2) + ": error: column 't': '0x1' is not a number");
  }
  SECTION("a run without scene.json says where it comes from") {
    std::filesystem::remove(dir + "/scene.json");
    CHECK(errorOf(dir) == dir + "/scene.json: error: no such file; a run's directory holds scene.json from `rmpkit run`, "
                              "`rmpkit study` or `rmpkit live` (runs written before the viewer existed have none: run them again)");
  }
  SECTION("a directory that holds no run is an argument error") {
    const test::CliRun empty = test::runCli("view " + test::sourcePath("robots"));
    CHECK(empty.exit_code == 2);
    CHECK_THAT(empty.err, Catch::Contains("holds neither a run (scene.json, log.csv) nor a study (runs/)"));
    const test::CliRun seed = test::runCli("view " + dir + " --seed x");
    CHECK(seed.exit_code == 2);
    CHECK_THAT(seed.err, Catch::Contains("--seed: expected a whole number from 0 to 18446744073709551615; got 'x'"));
  }
}

TEST_CASE("a chart's goal frames: on the cylinder at the goal's arc and height, x along the arc, z outward", "[view]") {
  const Configuration c = loadConfiguration(test::sourcePath("configs/inspection/free_flyer.yaml"));
  const RmpTree& tree = *c.tree;
  const TreeNode& chart = tree.node(*tree.findNode("/tree/chart"));
  const auto* drawing = dynamic_cast<const WorldDrawing*>(chart.map.get());
  REQUIRE(drawing != nullptr);
  // The tank: axis through (0, 0), radius 1, theta0 0 (configs/inspection/free_flyer.yaml).
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(-1.2, 1.0), Eigen::Vector2d(0.3, 0.85), Eigen::Vector2d(2.5, 1.7)}) {
    Pose frame;
    REQUIRE(drawing->worldFrameAt(x, frame));
    CHECK(std::hypot(frame.t.x(), frame.t.y()) == Approx(1.0));
    CHECK(std::atan2(frame.t.y(), frame.t.x()) == Approx(x[0]));
    CHECK(frame.t.z() == Approx(x[1]));
    CHECK((frame.R.transpose() * frame.R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(frame.R.determinant() == Approx(1.0));
    const double h = 1e-6;
    Pose ahead;
    REQUIRE(drawing->worldFrameAt(Eigen::Vector2d(x[0] + h, x[1]), ahead));
    CHECK(((ahead.t - frame.t) / h - frame.R.col(0)).norm() < 1e-6);  // x_S: the way the arc grows
    CHECK((frame.R.col(2) - Eigen::Vector3d(frame.t.x(), frame.t.y(), 0.0)).norm() < 1e-12);  // z_S: outward
  }
  Pose wrong;
  CHECK_FALSE(drawing->worldFrameAt(Eigen::Vector3d(0, 0, 0), wrong));  // not the map's size
  const TreeNode& standoff = tree.node(*tree.findNode("/tree/standoff"));
  const auto* distance = dynamic_cast<const WorldDrawing*>(standoff.map.get());
  Pose unused;
  CHECK_FALSE(distance->worldFrameAt(Eigen::VectorXd::Constant(1, 0.3), unused));  // a distance has no place alone
  const auto lines = drawing->surfaceLines({Eigen::Vector2d(-1.2, 1.0), Eigen::Vector2d(1.2, 1.7)});
  REQUIRE(lines.size() == 18);
  for (const auto& line : lines)
    for (const Eigen::Vector3d& p : line) CHECK(std::hypot(p.x(), p.y()) == Approx(1.0));
}

TEST_CASE("log.csv's witness points of the closest pair are as far apart as the clearance they measure", "[view]") {
  const std::string dir = test::scratchPath("witness_run");
  REQUIRE(test::runCli("run " + test::sourcePath("configs/inspection/panda.yaml") + " --out " + dir +
                       " --quiet --set simulation.duration=1").exit_code == 0);
  std::istringstream log(readAll(dir + "/log.csv"));
  std::string line;
  std::getline(log, line);
  const auto header = split(line);
  const auto index = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    REQUIRE(at != header.end());
    return static_cast<std::size_t>(at - header.begin());
  };
  const std::size_t clearance = index("metric/min_clearance_m"), a = index("witness/min_clearance_m/a_x"),
                    b = index("witness/min_clearance_m/b_x");
  int measured = 0;
  while (std::getline(log, line)) {
    const auto cells = split(line);
    if (cells[a] == "nan") continue;
    Eigen::Vector3d pa, pb;
    for (int i = 0; i < 3; ++i) pa[i] = std::stod(cells[a + static_cast<std::size_t>(i)]), pb[i] = std::stod(cells[b + static_cast<std::size_t>(i)]);
    CHECK((pa - pb).norm() == Approx(std::abs(std::stod(cells[clearance]))).margin(1e-8));
    ++measured;
  }
  CHECK(measured > 10);
}
