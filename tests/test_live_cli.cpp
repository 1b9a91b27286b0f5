// `rmpkit live` as a person runs it: argument problems exit 2 with a message, and a session with the keyboard on a
// pseudo-terminal: the status line, keys that steer task adaptation, Ctrl-C as the terminal sends it, the terminal
// restored, the files complete, and `rmpkit run` with the recorded input reproducing the session bit for bit.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <poll.h>
#include <pty.h>
#include <sstream>
#include <sys/wait.h>
#include <termios.h>
#include <thread>
#include <utmp.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "support/test_support.hpp"

using rmpkit::test::runCli;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The JSON array after "key": in a summary, as text.
std::string arrayOf(const std::string& json, const std::string& key) {
  const auto start = json.find("\"" + key + "\":");
  if (start == std::string::npos) return "missing";
  const auto open = json.find('[', start), close = json.find(']', open);
  return json.substr(open, close - open + 1);
}

/// Reads what the pseudo-terminal's master has for `seconds`.
void pump(int master, std::string& out, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{master, POLLIN, 0};
    if (poll(&p, 1, 5) > 0) {
      char buffer[4096];
      const ssize_t n = read(master, buffer, sizeof(buffer));
      if (n <= 0) return;
      out.append(buffer, static_cast<std::size_t>(n));
    }
  }
}

}  // namespace

TEST_CASE("rmpkit live: argument problems exit 2 with a message", "[cli][live]") {
  const std::string config = rmpkit::test::sourcePath("configs/inspection/free_flyer.yaml");
  auto run = [&](const std::string& args) { return runCli("live " + args); };
  CHECK(run("").exit_code == 2);
  CHECK_THAT(run("").err, Catch::StartsWith("rmpkit live: error: missing configuration file\nusage: rmpkit live FILE"));
  CHECK_THAT(run(config + " --rate 0").err, Catch::Contains("--rate: expected a number from 1 to 20000; got '0'"));
  CHECK_THAT(run(config + " --input joystick").err,
             Catch::Contains("--input: 'joystick' is not a device; expected keyboard, gamepad or browser"));
  CHECK_THAT(run(config + " --input browser").err,
             Catch::Contains("--input browser needs --serve [ADDR:]PORT (the page is the device)"));
  for (const char* serve : {"65536", "127.0.0.1:", "host:x", "[::1]8080", "-1"}) {
    INFO(serve);
    const auto refused = run(config + " --serve '" + serve + "'");
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.err, Catch::Contains("--serve: '"));
  }
  CHECK_THAT(run(config + " --serve 65536").err,
             Catch::Contains("--serve: '65536' is not a port (0 to 65535; 0: any free one) in '65536'"));
  const auto not_here = run(config + " --serve 10.255.255.1:0 --duration 1 --no-realtime --out " +
                            rmpkit::test::scratchPath("live_not_here"));
  CHECK(not_here.exit_code == 2);
  CHECK_THAT(not_here.err, Catch::Contains("--serve: error: cannot listen on 10.255.255.1:0: "));
  CHECK_THAT(run(config + " --display-rate 0").err, Catch::Contains("--display-rate: expected a number from 1 to 240; got '0'"));
  CHECK_THAT(run(config + " --safe stop").err, Catch::Contains("--safe: 'stop' is not a safe behaviour; expected missions_off or brake"));
  CHECK_THAT(run(config + " --frobnicate 1").err, Catch::Contains("unknown option '--frobnicate'"));
  CHECK_THAT(run(config + " --duration").err, Catch::Contains("--duration needs a value"));
  CHECK(run(config + " --max-overruns 1.5").exit_code == 2);
  const auto bad = run(config + " --set simulation.dt=-1");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("simulation.dt"));
  // The keyboard needs a terminal: ctest gives none.
  if (!isatty(STDIN_FILENO)) {
    const auto keyboard = run(config + " --input keyboard --duration 1 --out " + rmpkit::test::scratchPath("live_no_tty") + " < /dev/null");
    CHECK(keyboard.exit_code == 2);
    CHECK_THAT(keyboard.err, Catch::Contains("input/keyboard: error: standard input is not a terminal"));
  }
  CHECK_THAT(runCli("--help").out, Catch::Contains("  live FILE [--input keyboard|gamepad]"));
}

TEST_CASE("rmpkit live --input keyboard on a pseudo-terminal: keys steer, Ctrl-C stops, the replay is bit for bit", "[cli][live][keyboard]") {
  const std::string out = rmpkit::test::scratchPath("live_keyboard");
  std::filesystem::remove_all(out);
  int master = -1, slave = -1;
  REQUIRE(openpty(&master, &slave, nullptr, nullptr, nullptr) == 0);
  termios before{};
  REQUIRE(tcgetattr(slave, &before) == 0);
  const std::string config = rmpkit::test::sourcePath("configs/inspection/free_flyer.yaml");
  const std::string packages = rmpkit::test::sourcePath("tests/robots/ros_ws");  // handed on to the replay
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    close(master);
    if (login_tty(dup(slave)) != 0) _exit(120);  // the pseudo-terminal as its controlling terminal and stdio
    execl(RMPKIT_CLI, RMPKIT_CLI, "live", config.c_str(), "--input", "keyboard", "--rate", "250", "--out", out.c_str(),
          "--package-path", packages.c_str(), static_cast<char*>(nullptr));
    _exit(121);
  }
  std::string screen;
  pump(master, screen, 1.0);
  for (int i = 0; i < 50; ++i) {  // 'd' held for 1.5 s as a terminal's autorepeat sends it: arc +
    REQUIRE(write(master, "d", 1) == 1);
    pump(master, screen, 0.03);
  }
  pump(master, screen, 0.5);
  REQUIRE(write(master, "\x03", 1) == 1);  // Ctrl-C, through the terminal's line discipline: SIGINT
  int status = -1;
  for (int i = 0; i < 500 && waitpid(child, &status, WNOHANG) == 0; ++i) pump(master, screen, 0.01);
  if (!WIFEXITED(status)) kill(child, SIGKILL), waitpid(child, &status, 0);
  pump(master, screen, 0.1);
  INFO(screen);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  termios after{};
  REQUIRE(tcgetattr(slave, &after) == 0);
  CHECK((after.c_lflag & (ICANON | ECHO)) == (before.c_lflag & (ICANON | ECHO)));  // the terminal restored
  close(master);
  close(slave);
  CHECK_THAT(screen, Catch::Contains(" Hz | t ") && Catch::Contains("| position: chart/task") &&
                         Catch::Contains("| input ok"));
  CHECK_THAT(screen, Catch::Contains("done: ") && Catch::Contains("ticks at 250 Hz") && Catch::Contains("(stopped)"));
  const std::string summary = readFile(out + "/summary.json");
  CHECK_THAT(summary, Catch::Contains("\"replay_exact\": true"));
  CHECK_THAT(summary, Catch::Contains("\"stop_reason\": \"stopped\""));
  // The push raised task 1 (the next one along the arc) above task 0, which had the weight at the start.
  std::istringstream log(readFile(out + "/log.csv"));
  std::string header, row, last;
  std::getline(log, header);
  while (std::getline(log, row)) last = row;
  auto column = [&](const std::string& name) {
    std::istringstream cells(header), values(last);
    std::string cell, value;
    while (std::getline(cells, cell, ',') && std::getline(values, value, ','))
      if (cell == name) return std::stod(value);
    return -1.0;
  };
  CHECK(column("weight/tree/chart/task1") > column("weight/tree/chart/task0"));
  CHECK_THAT(readFile(out + "/replay.sh"), Catch::Contains(" --package-path '" + packages + "'"));
  const auto replay = runCli("--version >/dev/null; sh " + out + "/replay.sh --quiet");
  REQUIRE(replay.exit_code == 0);
  const std::string replayed = readFile(out + "/replay/summary.json");
  CHECK(arrayOf(replayed, "final_q") == arrayOf(summary, "final_q"));
  CHECK(arrayOf(replayed, "final_qd") == arrayOf(summary, "final_qd"));
  CHECK(arrayOf(summary, "final_q") != "missing");
  std::filesystem::remove_all(out);
}
