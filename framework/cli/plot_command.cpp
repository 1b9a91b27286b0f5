// `rmpkit plot`: figures of a run or a study, drawn by the Python script tools/rmpkit_plot.py with matplotlib.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cli.hpp"

extern char** environ;

namespace rmpkit::cli {
namespace {

constexpr const char* kPlotUsage =
    "usage: rmpkit plot DIR [--out DIR] [--transition FROM-TO]\n"
    "  DIR: a run's output (log.csv, summary.json) or a study's (study.csv, runs/); figures go to DIR/plots\n";

constexpr const char* kInstallHint =
    "install Debian's python3-matplotlib (apt-get install python3-matplotlib, or tools/install_dependencies.sh)";

/// Runs argv[0] (a path) with the arguments and waits; the exit code, or -1 if it could not be started.
int spawnAndWait(const std::vector<std::string>& argv) {
  std::vector<char*> pointers;
  for (const auto& arg : argv) pointers.push_back(const_cast<char*>(arg.c_str()));
  pointers.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, pointers.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool isExecutable(const std::filesystem::path& file) {
  std::error_code error;
  return std::filesystem::is_regular_file(file, error) && access(file.c_str(), X_OK) == 0;
}

/// Interpreters to try: $RMPKIT_PYTHON alone if set; else python3 on PATH, then Debian's /usr/bin/python3
/// (python3-matplotlib installs for that one; PATH may put another python3, e.g. a pyenv shim, first).
std::vector<std::string> pythonCandidates() {
  if (const char* chosen = std::getenv("RMPKIT_PYTHON"); chosen != nullptr && *chosen != '\0') {
    if (isExecutable(chosen)) return {chosen};
    return {};
  }
  std::vector<std::string> found;
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (std::size_t start = 0; start <= dirs.size();) {
      const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
      const std::string dir = dirs.substr(start, colon - start);
      const std::filesystem::path file = std::filesystem::path(dir.empty() ? "." : dir) / "python3";
      if (isExecutable(file)) {
        found.push_back(file.string());
        break;
      }
      start = colon + 1;
    }
  }
  if (isExecutable("/usr/bin/python3")) found.push_back("/usr/bin/python3");
  return found;
}

/// The plotting script: installed in <prefix>/share/rmpkit next to <prefix>/bin, or next to the binary, or in
/// the source tree this binary was built from.
std::optional<std::filesystem::path> findScript() {
  std::vector<std::filesystem::path> candidates;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    candidates.push_back(exe.parent_path() / ".." / "share" / "rmpkit" / "rmpkit_plot.py");
    candidates.push_back(exe.parent_path() / "rmpkit_plot.py");
  }
  candidates.push_back(std::filesystem::path(RMPKIT_SOURCE_DIR) / "tools" / "rmpkit_plot.py");
  for (const auto& candidate : candidates)
    if (std::filesystem::is_regular_file(candidate, error)) return candidate.lexically_normal();
  return std::nullopt;
}

}  // namespace

int runPlotCommand(const std::vector<std::string>& args) {
  std::string dir, out_dir, transition;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kPlotUsage);
      return args[++i];
    };
    if (arg == "--out") {
      out_dir = value();
    } else if (arg == "--transition") {
      transition = value();
    } else if (arg == "--help" || arg == "-h") {
      std::cout << kPlotUsage;
      return kExitOk;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'\n" + kPlotUsage);
    } else if (dir.empty()) {
      dir = arg;
    } else {
      throw UsageError("unexpected argument '" + arg + "'; one directory is taken\n" + kPlotUsage);
    }
  }
  if (dir.empty()) throw UsageError(std::string("missing the directory to plot\n") + kPlotUsage);
  if (!std::filesystem::is_directory(dir)) throw UsageError("'" + dir + "' is not a directory\n" + kPlotUsage);
  const auto script = findScript();
  if (!script) throw std::runtime_error("rmpkit_plot.py is installed neither in ../share/rmpkit nor next to this rmpkit");

  const std::vector<std::string> pythons = pythonCandidates();
  if (pythons.empty())
    throw UsageError(std::string("python3 is not found (PATH, /usr/bin/python3, RMPKIT_PYTHON); ") + kInstallHint);
  std::string python;
  for (const auto& candidate : pythons) {
    const int probe = spawnAndWait({candidate, "-c",
                                    "import importlib.util, sys; sys.exit(0 if importlib.util.find_spec('matplotlib') "
                                    "else 3)"});
    if (probe == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) {
    std::string tried;
    for (const auto& candidate : pythons) tried += (tried.empty() ? "" : ", ") + candidate;
    throw UsageError("matplotlib is missing for " + tried + "; " + kInstallHint);
  }

  std::vector<std::string> command = {python, script->string(), dir};
  if (!out_dir.empty()) command.insert(command.end(), {"--out", out_dir});
  if (!transition.empty()) command.insert(command.end(), {"--transition", transition});
  const int status = spawnAndWait(command);
  if (status == kExitOk || status == kExitBadInput) return status;
  std::cerr << "rmpkit plot: error: " << script->string() << " failed (exit status " << status << ")\n";
  return kExitInternal;
}

}  // namespace rmpkit::cli
