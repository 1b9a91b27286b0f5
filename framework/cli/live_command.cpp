// `rmpkit live FILE`: the configuration's controller paced by the wall clock, with a person at the input device.
#include <atomic>
#include <charconv>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <unistd.h>

#include "cli.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/experiments/json.hpp"
#include "rmpkit/experiments/scene.hpp"
#include "rmpkit/live/live_loop.hpp"
#include "rmpkit/view/viewer_page.hpp"
#include "rmpkit/view/web_server.hpp"

namespace rmpkit::cli {

/// `rmpkit live FILE`: declared here, registered in main.cpp.
int runLiveCommand(const std::vector<std::string>& args);

namespace {

const std::string kLiveUsage =
    "usage: rmpkit live FILE [--input keyboard|gamepad|browser] [--serve [ADDR:]PORT] [--display-rate HZ]\n"
    "                   [--rate HZ] [--duration S] [--out DIR] [--set PATH=VALUE]... [--seed N]\n"
    "                   [--safe missions_off|brake] [--brake-time S] [--max-overruns N] [--priority P]\n"
    "                   [--no-realtime] [--quiet] [--package-path DIR]...\n"
    "  runs the controller at the control rate (simulation.dt, or --rate) until Ctrl-C, --duration or the end of the\n"
    "  input; --input replaces the configuration's input source with the device; --serve shows the session in the\n"
    "  browser (127.0.0.1 unless ADDR is given) and makes the page the input device unless --input says otherwise\n"
    "  (docs/live.md)\n";

// Set by the SIGINT/SIGTERM handler, read by the control loop: a lock-free atomic is async-signal-safe.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag must be lock-free for the signal handler");

extern "C" void onStopSignal(int) { g_stop.store(true, std::memory_order_relaxed); }

/// The options of `rmpkit live`.
struct LiveArguments {
  std::string file, out_dir, input;
  std::vector<std::string> overrides;
  std::vector<std::string> package_paths;  ///< --package-path, for the URDF's package:// meshes
  std::optional<unsigned long long> seed;
  std::optional<double> rate;
  live::LiveOptions options;
  bool quiet = false;
  std::optional<view::WebServerOptions> serve;  ///< --serve: where, and the token off the loopback
  double display_rate = 30.0;                   ///< Hz, --display-rate
};

bool loopback(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost";
}

/// "PORT", "ADDR:PORT" or "[ADDR6]:PORT" into the server's options.
view::WebServerOptions serveArgument(const std::string& text) {
  view::WebServerOptions serve;
  std::string port = text;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find("]:");
    if (close == std::string::npos) throw UsageError("--serve: '" + text + "' is not [ADDR]:PORT\n" + kLiveUsage);
    serve.address = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const std::size_t colon = text.rfind(':'); colon != std::string::npos) {
    serve.address = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (serve.address == "localhost") serve.address = "127.0.0.1";
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535)
    throw UsageError("--serve: '" + port + "' is not a port (0 to 65535; 0: any free one) in '" + text + "'\n" + kLiveUsage);
  serve.port = static_cast<unsigned short>(std::stoi(port));
  if (!loopback(serve.address)) serve.token = view::randomToken();
  return serve;
}

double numberArgument(const std::string& option, const std::string& text, double low, double high) {
  return parseRealNumber(option, text, low, high, kLiveUsage);
}

/// Applies one option that takes a value; false if arg is none of them.
bool valueOption(LiveArguments& parsed, const std::string& arg, const std::string& value) {
  live::LiveOptions& o = parsed.options;
  if (arg == "--set") parsed.overrides.push_back(value);
  else if (arg == "--package-path") parsed.package_paths.push_back(existingFolder(arg, value));
  else if (arg == "--out") parsed.out_dir = value;
  else if (arg == "--rate") parsed.rate = numberArgument(arg, value, 1.0, 20000.0);
  else if (arg == "--duration") o.duration = numberArgument(arg, value, 0.0, 1e7);
  else if (arg == "--seed") parsed.seed = parseWholeNumber(arg, value, 0, kMaxSeed, kLiveUsage);
  else if (arg == "--brake-time") o.brake_time = numberArgument(arg, value, 1e-3, 100.0);
  else if (arg == "--max-overruns") o.max_overruns = static_cast<long long>(parseWholeNumber(arg, value, 0, 1ULL << 40, kLiveUsage));
  else if (arg == "--priority") o.priority = static_cast<int>(parseWholeNumber(arg, value, 1, 99, kLiveUsage));
  else if (arg == "--serve") parsed.serve = serveArgument(value);
  else if (arg == "--display-rate") parsed.display_rate = numberArgument(arg, value, 1.0, 240.0);
  else if (arg == "--input") {
    if (value != "keyboard" && value != "gamepad" && value != "browser")
      throw UsageError("--input: '" + value + "' is not a device; expected keyboard, gamepad or browser\n" + kLiveUsage);
    parsed.input = value;
  } else if (arg == "--safe") {
    if (value != "missions_off" && value != "brake")
      throw UsageError("--safe: '" + value + "' is not a safe behaviour; expected missions_off or brake\n" + kLiveUsage);
    o.safe = value == "brake" ? live::SafeBehaviour::Brake : live::SafeBehaviour::MissionsOff;
  } else {
    return false;
  }
  return true;
}

LiveArguments parseLiveArguments(const std::vector<std::string>& args) {
  LiveArguments parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kLiveUsage;
      std::exit(kExitOk);
    } else if (arg == "--no-realtime") {
      parsed.options.realtime = false;
    } else if (arg == "--quiet") {
      parsed.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kLiveUsage);
      if (!valueOption(parsed, arg, args[i + 1])) throw UsageError("unknown option '" + arg + "'\n" + kLiveUsage);
      ++i;
    } else if (parsed.file.empty()) {
      parsed.file = arg;
    } else {
      throw UsageError("live takes one configuration file\n" + kLiveUsage);
    }
  }
  if (parsed.file.empty()) throw UsageError("missing configuration file\n" + kLiveUsage);
  if (parsed.input == "browser" && !parsed.serve)
    throw UsageError("--input browser needs --serve [ADDR:]PORT (the page is the device)\n" + kLiveUsage);
  if (parsed.serve && parsed.input.empty()) parsed.input = "browser";
  return parsed;
}

std::string shortest(double value) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

/// The overrides the session loads with: the device first (so that --set can tune it), the user's, then the rate.
std::vector<std::string> sessionOverrides(const LiveArguments& parsed) {
  std::vector<std::string> overrides;
  if (!parsed.input.empty()) overrides.push_back("input={type: input/" + parsed.input + "}");
  overrides.insert(overrides.end(), parsed.overrides.begin(), parsed.overrides.end());
  if (parsed.rate) overrides.push_back("simulation.dt=" + shortest(1.0 / *parsed.rate));
  return overrides;
}

std::string shellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// `rmpkit run` with the session's overrides, its recorded input and its length: the same trajectory offline.
std::string replayCommand(const LiveArguments& parsed, const Configuration& config, const std::string& out_dir,
                          double t_end) {
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  const std::string out = std::filesystem::absolute(out_dir).lexically_normal().string();
  std::string command = shellQuoted(self) + " run " + shellQuoted(std::filesystem::absolute(parsed.file).string()) +
                        " --out " + shellQuoted(out + "/replay") + " --seed " + std::to_string(config.seed);
  for (const auto& expression : sessionOverrides(parsed)) command += " --set " + shellQuoted(expression);
  command += " --set " + shellQuoted("input={type: input/csv_replay, params: {file: " + out + "/input.csv}}");
  command += " --set " + shellQuoted("simulation.duration=" + shortest(t_end));
  command += " --set simulation.stop_speed=0";
  for (const auto& folder : parsed.package_paths)
    command += " --package-path " + shellQuoted(std::filesystem::absolute(folder).lexically_normal().string());
  return command;
}

void printResult(const live::LiveResult& r, const std::string& out_dir) {
  std::cout << (r.run.ok ? "done" : "FAILED") << ": " << r.ticks << " ticks at " << r.rate_hz << " Hz to t = "
            << r.run.t_end << " s (" << r.run.stop_reason << ") in " << r.run.wall_time_s << " s wall\n"
            << "lateness median " << r.lateness.median_us << " us, p99 " << r.lateness.p99_us << " us, max "
            << r.lateness.max_us << " us; step median " << r.step.median_us << " us, p99 " << r.step.p99_us
            << " us; missed deadlines " << r.missed_deadlines << "\n";
  if (r.safe_ticks > 0) std::cout << "safe state: " << r.safe_ticks << " ticks, entered " << r.safe_entries << " times\n";
  for (const auto& e : r.events)
    std::cout << "  t = " << e.t << " s: " << live::safetyEventName(e.kind) << " (" << live::safetyCauseName(e.cause)
              << ")\n";
  std::cout << "wrote " << out_dir << "/summary.json, log.csv, scene.json, input.csv, timing.csv, events.csv; replay: " << out_dir
            << "/replay.sh" << (r.replay_exact ? "" : " (exact up to the first safe tick)") << "\n";
}

/// The live page's server for the session: the page with the scene, listening before the device starts.
std::unique_ptr<view::WebServer> startServer(const LiveArguments& parsed, const Configuration& config,
                                             live::SeqLock<live::LiveFrame>& frames, live::LiveOptions& options) {
  view::WebServerOptions serve = *parsed.serve;
  serve.display_rate_hz = parsed.display_rate;
  serve.input_dim = config.input ? config.input->dim() : 0;
  const std::string data = "{\"mode\":\"live\",\"title\":" +
                           JsonWriter::quote("rmpkit live: " + std::filesystem::path(parsed.file).filename().string()) +
                           ",\"scene\":" + sceneJson(config) + ",\"live\":{\"input_rate_hz\":50,\"display_rate_hz\":" +
                           shortest(parsed.display_rate) + "}}";
  auto server = std::make_unique<view::WebServer>(serve, view::viewerPage(data), frames);
  options.frames = &frames;
  if (!serve.token.empty())
    std::cerr << "rmpkit live: warning: serving on " << serve.address
              << ", not only to this machine: anyone who can reach it and has the URL (with its access token) can "
                 "drive the robot\n";
  std::cout << "rmpkit live: the session is at " << server->url() << std::endl;
  return server;
}

/// What the page's server counted, printed and written to DIR/web.json.
void finishServer(const view::WebServer& server, const std::string& out_dir, bool quiet) {
  const view::WebServerStats s = server.stats();
  const std::uint64_t dropped = s.malformed + s.wrong_dimension + s.non_finite + s.too_large + s.rate_limited +
                                s.not_in_control;
  if (!quiet)
    std::cout << "web: " << s.connections << " pages, " << s.accepted << " input messages used, " << dropped
              << " dropped (malformed " << s.malformed << ", wrong dimension " << s.wrong_dimension << ", non-finite "
              << s.non_finite << ", too large " << s.too_large << ", over the rate " << s.rate_limited
              << ", not in control " << s.not_in_control << "), " << s.rejected_token << " without the token; frames "
              << s.frames_sent << " sent, " << s.frames_skipped << " skipped for slow pages\n";
  std::ofstream out(out_dir + "/web.json");
  out << s.json() << "\n";
}

}  // namespace

int runLiveCommand(const std::vector<std::string>& args) {
  LiveArguments parsed = parseLiveArguments(args);
  LoadOptions load;
  load.overrides = sessionOverrides(parsed);
  load.seed = parsed.seed;
  load.package_paths = parsed.package_paths;
  std::optional<Configuration> loaded;
  try {
    loaded = loadConfiguration(parsed.file, load);
  } catch (const ConfigError& error) {
    for (const auto& diagnostic : error.diagnostics()) std::cerr << diagnostic.format() << "\n";
    std::cerr << error.diagnostics().size() << (error.diagnostics().size() == 1 ? " error" : " errors") << "\n";
    return kExitBadInput;
  }
  const Configuration& config = *loaded;
  warnSkippedPlugins(*config.registry);
  const std::string out_dir = parsed.out_dir.empty()
                                  ? "out/" + std::filesystem::path(parsed.file).stem().string() + "_live"
                                  : parsed.out_dir;
  prepareOutputDirectory("--out", out_dir);
  live::LiveOptions& options = parsed.options;
  options.out_dir = out_dir;
  options.stop = &g_stop;
  options.status_fd = (!parsed.quiet && isatty(STDOUT_FILENO)) ? STDOUT_FILENO : -1;
  options.warn = [](const std::string& text) { std::cerr << "rmpkit live: warning: " << text << "\n"; };
  options.replay_command = [&](double t_end) { return replayCommand(parsed, config, out_dir, t_end); };
  struct sigaction action {}, old_int{}, old_term{};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  live::LiveResult result;
  std::optional<std::string> failure;
  live::SeqLock<live::LiveFrame> frames;
  std::unique_ptr<view::WebServer> server;
  try {
    if (parsed.serve) server = startServer(parsed, config, frames, options);
    result = live::runLive(config, options);
  } catch (const Error& error) {
    // Printed here, while the configuration (and the plugin library that may have thrown it) is still loaded.
    failure = error.what();
  }
  if (server) {
    server->stop();
    if (!failure) finishServer(*server, out_dir, parsed.quiet);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (failure) {
    std::cerr << *failure << "\n";
    return kExitBadInput;
  }
  if (!parsed.quiet) printResult(result, out_dir);
  if (!result.run.ok) {
    std::cerr << "rmpkit live: error: the session failed (" << result.run.stop_reason << ") at t = " << result.run.t_end
              << " s; " << out_dir << " holds what it had\n";
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace rmpkit::cli
