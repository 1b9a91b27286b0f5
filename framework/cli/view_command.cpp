// `rmpkit view DIR...`: the 3-D replay of a run (DIR/view.html), or of every run of a study (with DIR/index.html).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>

#include "cli.hpp"
#include "rmpkit/errors.hpp"
#include "rmpkit/view/viewer_page.hpp"

namespace rmpkit::cli {

/// `rmpkit view DIR...`: declared here, registered in main.cpp.
int runViewCommand(const std::vector<std::string>& args);

namespace {

namespace fs = std::filesystem;

const char* const kViewUsage =
    "usage: rmpkit view DIR... [--seed N] [--max-rows N] [--quiet]\n"
    "  DIR: a run's output directory (writes DIR/view.html, which opens offline in a browser), or a study's (every\n"
    "  run under DIR/runs, and DIR/index.html linking them); --seed N: only a study's runs of seed N; --max-rows N:\n"
    "  at most N log rows per page, evenly thinned (default 20000)";

struct ViewArguments {
  std::vector<std::string> dirs;
  std::optional<unsigned long long> seed;
  std::size_t max_rows = 20000;
  bool quiet = false;
};

ViewArguments parseViewArguments(const std::vector<std::string>& args) {
  ViewArguments parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kViewUsage << "\n";
      std::exit(kExitOk);
    } else if (arg == "--quiet") {
      parsed.quiet = true;
    } else if (arg == "--seed" || arg == "--max-rows") {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kViewUsage);
      const std::string& value = args[++i];
      if (arg == "--seed") parsed.seed = parseWholeNumber(arg, value, 0, kMaxSeed, kViewUsage);
      else parsed.max_rows = static_cast<std::size_t>(parseWholeNumber(arg, value, 2, 10000000, kViewUsage));
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'\n" + kViewUsage);
    } else {
      parsed.dirs.push_back(arg);
    }
  }
  if (parsed.dirs.empty()) throw UsageError(std::string("missing the directory to view\n") + kViewUsage);
  return parsed;
}

/// The seed a run's summary.json names, or nullopt.
std::optional<unsigned long long> runSeed(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  std::ostringstream text;
  text << in.rdbuf();
  std::smatch match;
  const std::string s = text.str();
  if (!std::regex_search(s, match, std::regex(R"re("seed"\s*:\s*([0-9]+))re"))) return std::nullopt;
  return std::stoull(match[1]);
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

/// DIR/index.html: a link to every run's view.
void writeIndex(const fs::path& study, const std::vector<std::string>& runs) {
  std::ofstream out(study / "index.html");
  out << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>rmpkit study: "
      << escapeHtml(fs::absolute(study).lexically_normal().filename().string())
      << "</title><style>body{font:14px system-ui,sans-serif;margin:2em}li{margin:2px 0}</style></head><body>\n"
      << "<h1>Runs of the study</h1>\n<p>Each opens the 3-D replay of one run (rmpkit view).</p>\n<ul>\n";
  for (const std::string& run : runs)
    out << "<li><a href=\"runs/" << escapeHtml(run) << "/view.html\">" << escapeHtml(run) << "</a></li>\n";
  out << "</ul>\n</body></html>\n";
  if (!out) throw Error((study / "index.html").string() + ": error: cannot write the study's index");
}

/// Views of every run under DIR/runs (of one seed if asked); returns how many.
std::size_t viewStudy(const fs::path& study, const ViewArguments& parsed) {
  std::vector<std::string> runs;
  for (const auto& entry : fs::directory_iterator(study / "runs"))
    if (entry.is_directory() && fs::exists(entry.path() / "scene.json") &&
        (!parsed.seed || runSeed(entry.path()) == parsed.seed))
      runs.push_back(entry.path().filename().string());
  std::sort(runs.begin(), runs.end());
  if (runs.empty())
    throw Error((study / "runs").string() + ": error: no run with scene.json" +
                (parsed.seed ? " and seed " + std::to_string(*parsed.seed) : std::string()) +
                " (runs written before the viewer existed have none: run the study again)");
  std::size_t bytes = 0;
  for (const std::string& run : runs) bytes += view::writeRunView((study / "runs" / run).string(), parsed.max_rows).bytes;
  writeIndex(study, runs);
  if (!parsed.quiet)
    std::cout << "wrote " << runs.size() << " views (" << bytes / (1024 * 1024) << " MiB) under " << (study / "runs").string()
              << "; open file://" << fs::absolute(study / "index.html").lexically_normal().string() << "\n";
  return runs.size();
}

}  // namespace

int runViewCommand(const std::vector<std::string>& args) {
  const ViewArguments parsed = parseViewArguments(args);
  for (const std::string& dir : parsed.dirs) {
    const fs::path path(dir);
    std::error_code error;
    if (!fs::is_directory(path, error))
      throw UsageError("'" + dir + "' is not a directory; expected a run's or a study's output directory\n" + kViewUsage);
    if (fs::is_directory(path / "runs", error) && !fs::exists(path / "scene.json", error)) {
      viewStudy(path, parsed);
      continue;
    }
    if (!fs::exists(path / "scene.json", error) && !fs::exists(path / "log.csv", error))
      throw UsageError("'" + dir + "' holds neither a run (scene.json, log.csv) nor a study (runs/)\n" + kViewUsage);
    const view::RunView v = view::writeRunView(dir, parsed.max_rows);
    if (!parsed.quiet) {
      std::cout << "wrote " << v.path << " (" << (v.bytes + 512) / 1024 << " KiB, " << v.rows << " of " << v.log_rows
                << " log rows); open file://" << fs::absolute(v.path).lexically_normal().string() << "\n";
    }
  }
  return kExitOk;
}

}  // namespace rmpkit::cli
