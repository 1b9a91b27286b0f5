// rmpkit: the command-line entry point.
#include <exception>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "cli.hpp"
#include "rmpkit/errors.hpp"

namespace rmpkit::cli {
/// `rmpkit live FILE`: the controller paced by the wall clock, with a person at the device (live_command.cpp).
int runLiveCommand(const std::vector<std::string>& args);
/// `rmpkit view DIR...`: the 3-D replay of a run or a study's runs in the browser (view_command.cpp).
int runViewCommand(const std::vector<std::string>& args);
}  // namespace rmpkit::cli

namespace {

constexpr const char* kUsage =
    "usage: rmpkit <command> [options]\n"
    "\n"
    "commands:\n"
    "  run FILE [--out DIR] [--set PATH=VALUE]... [--seed N] [--quiet]\n"
    "                                           run the experiment: DIR/log.csv, DIR/summary.json\n"
    "  live FILE [--input keyboard|gamepad] [--rate HZ] [--duration S] [--out DIR] [--set PATH=VALUE]...\n"
    "                                           run it live, paced by the wall clock, until Ctrl-C (docs/live.md)\n"
    "  check FILE... [--set PATH=VALUE]...      validate configurations: 'ok', or every error\n"
    "  step FILE [--q v1,...] [--qd v1,...] [--t T] [--u v1,...] [--set PATH=VALUE]... [--json]\n"
    "                                           one control step at a state: qdd (17 digits); --json: leaves,\n"
    "                                           weights, u_H, resolve report\n"
    "  describe FILE [--set PATH=VALUE]...      the tree as built: nodes, types, dimensions, weights\n"
    "  plugins [--json | --markdown DIR] [--plugin-dir DIR]...\n"
    "                                           every plugin id with its kind, library and parameters\n"
    "  study FILE [--out DIR] [--jobs N] [--shard I/N] [--seeds N]\n"
    "                                           run every variant over every seed: DIR/study.csv, study.md\n"
    "  merge CSV_OR_DIR... [--out DIR]          merge the shards of a study into one study.csv and study.md\n"
    "  plot DIR [--out DIR] [--transition FROM-TO]\n"
    "                                           PNG figures of a run or a study (python3-matplotlib): DIR/plots\n"
    "  view DIR... [--seed N] [--max-rows N]    the 3-D replay of a run in the browser: DIR/view.html (a study's\n"
    "                                           runs: each one's, and DIR/index.html)\n"
    "  new-plugin NAME [--kind leaf|map|adapter|input] [--dir DIR]\n"
    "                                           write a plugin folder DIR/NAME that builds against the\n"
    "                                           installed rmpkit: source, tests, README, a configuration\n"
    "  robot URDF [--floating-base]             list links, joints, frames and collision bodies\n"
    "  robot URDF --frame F --q v1,... [--qd v1,...] [--json] [--floating-base]\n"
    "                                           pose, 6 x nv Jacobian and J̇q̇ of a frame\n"
    "\n"
    "exit codes: 0 success, 2 bad input, 1 internal failure\n";

}  // namespace

namespace {

/// Refuses an option given twice (the last would silently win; only --set, --package-path and --plugin-dir add up)
/// and an option followed by an empty text.
void refuseAmbiguousOptions(const std::vector<std::string>& args) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    // An empty text is never a usable value ("--out ''" would quietly mean the default folder).
    if (arg.compare(0, 2, "--") == 0 && i + 1 < args.size() && args[i + 1].empty())
      throw rmpkit::cli::UsageError(arg + ": got an empty value");
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string option = arg.substr(0, arg.find('='));
    if (option == "--set" || option == "--package-path" || option == "--plugin-dir") continue;
    if (!seen.insert(option).second)
      throw rmpkit::cli::UsageError(option + " is given twice; give it once (only --set, --package-path and --plugin-dir may "
                                    "be repeated)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rmpkit::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? kExitBadInput : kExitOk;
  }
  if (args[0] == "--version") {
    std::cout << "rmpkit " << RMPKIT_VERSION << "\n";
    return kExitOk;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    refuseAmbiguousOptions(args);
    if (command == "robot") return runRobotCommand(args);
    if (command == "run") return runRunCommand(args);
    if (command == "live") return runLiveCommand(args);
    if (command == "check") return runCheckCommand(args);
    if (command == "step") return runStepCommand(args);
    if (command == "describe") return runDescribeCommand(args);
    if (command == "plugins") return runPluginsCommand(args);
    if (command == "study") return runStudyCommand(args);
    if (command == "merge") return runMergeCommand(args);
    if (command == "plot") return runPlotCommand(args);
    if (command == "view") return runViewCommand(args);
    if (command == "new-plugin") return runNewPluginCommand(args);
    std::cerr << "rmpkit: error: unknown command '" << command
              << "'; expected run, live, check, step, describe, plugins, study, merge, plot, view, new-plugin or robot\n\n" << kUsage;
    return kExitBadInput;
  } catch (const UsageError& error) {
    std::cerr << "rmpkit " << command << ": error: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const rmpkit::Error& error) {
    std::cerr << error.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "rmpkit " << command << ": internal error: " << error.what() << "\n";
    return kExitInternal;
  }
}
