#include "rmpkit/view/viewer_page.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "rmpkit/errors.hpp"
#include "rmpkit/experiments/json.hpp"

namespace rmpkit::view {
namespace {

constexpr const char* kDataPlaceholder = "__RMPKIT_DATA__";

std::string readFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": error: cannot read " + what);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The folder of this library's file (build/lib or <prefix>/lib).
std::filesystem::path libraryFolder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&viewerTemplatePath), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code error;
  const auto file = std::filesystem::canonical(info.dli_fname, error);
  return error ? std::filesystem::path() : file.parent_path();
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

/// The mission policies' paths from scene.json's "missions" list.
std::set<std::string> missionNodes(const std::string& scene) {
  std::set<std::string> nodes;
  std::smatch list;
  if (!std::regex_search(scene, list, std::regex(R"re("missions"\s*:\s*\[([^\]]*)\])re"))) return nodes;
  const std::string text = list[1];
  const std::regex node(R"re("node"\s*:\s*"([^"]*)")re");
  for (auto m = std::sregex_iterator(text.begin(), text.end(), node); m != std::sregex_iterator(); ++m)
    nodes.insert((*m)[1]);
  return nodes;
}

/// Whether the viewer draws log.csv column `name`.
bool viewerColumn(const std::string& name, const std::set<std::string>& missions) {
  if (name == "t" || name == "metric/min_clearance_m") return true;
  for (const char* prefix : {"q/", "u/", "witness/min_clearance_m/"})
    if (name.rfind(prefix, 0) == 0) return true;
  for (const char* prefix : {"weight", "P"}) {
    const std::string p = prefix;
    if (name.rfind(p + "/", 0) == 0 && missions.count(name.substr(p.size()))) return true;
  }
  return false;
}

/// A log cell as rmpkit writes it: a decimal number, or nan / inf / -inf (a value that left the doubles: nullopt).
/// Throws Error at the cell's line and column name for anything else (text, hexadecimal, an empty cell).
std::optional<double> logCell(const std::string& cell, const std::string& log_path, std::size_t line,
                              const std::string& column) {
  if (cell == "nan" || cell == "inf" || cell == "-inf") return std::nullopt;
  double value = 0.0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, problem] = std::from_chars(cell.data(), end, value);
  if (cell.empty() || ptr != end || problem != std::errc())
    throw Error(log_path + ":" + std::to_string(line) + ": error: column '" + column + "': " + quotedExcerpt(cell) +
                " is not a number");
  return value;
}

/// A number as JSON (null for none); `digits` significant digits.
void appendNumber(std::string& out, const std::optional<double>& value, int digits) {
  if (!value || !std::isfinite(*value)) {
    out += "null";
    return;
  }
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, *value);
  out += text;
}

/// The selected columns of log.csv as the JSON object {"t": [...], "columns": {name: [...]}}.
std::string seriesJson(const std::string& log_path, const std::set<std::string>& missions, std::size_t max_rows,
                       RunView& view) {
  std::ifstream in(log_path);
  if (!in) throw Error(log_path + ": error: cannot read the run's log (the viewer needs log.csv)");
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw Error(log_path + ":1: error: no header line");
  const std::vector<std::string> header = splitCells(line);
  if (header.front() != "t") throw Error(log_path + ":1:1: error: found '" + header.front().substr(0, 40) + "'; expected the column t first");
  std::vector<std::string> rows;
  std::vector<std::size_t> row_lines;  // each row's line in the file, for messages
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    row_lines.push_back(number);
    const std::size_t cells = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (cells != header.size())
      throw Error(log_path + ":" + std::to_string(number) + ": error: " + std::to_string(cells) + " cells; the header has " +
                  std::to_string(header.size()) + " (a log cut short?)");
    rows.push_back(std::move(line));
  }
  view.log_rows = rows.size();
  const std::size_t stride = rows.size() > max_rows ? (rows.size() + max_rows - 1) / max_rows : 1;
  std::vector<std::size_t> selected;
  for (std::size_t c = 0; c < header.size(); ++c)
    if (viewerColumn(header[c], missions)) selected.push_back(c);
  std::vector<std::string> columns(selected.size(), "[");
  for (std::size_t r = 0; r < rows.size(); ++r) {  // every row checked, every stride-th drawn
    const std::vector<std::string> cells = splitCells(rows[r]);
    const bool drawn = r % stride == 0;
    for (std::size_t k = 0; k < selected.size(); ++k) {
      const auto value = logCell(cells[selected[k]], log_path, row_lines[r], header[selected[k]]);
      if (!drawn) continue;
      if (columns[k].size() > 1) columns[k] += ',';
      appendNumber(columns[k], value, header[selected[k]] == "t" ? 10 : 6);
    }
    if (drawn) ++view.rows;
  }
  std::string json = "{\"t\":" + columns[0] + "],\"columns\":{";
  for (std::size_t k = 1; k < selected.size(); ++k) {
    if (k > 1) json += ',';
    json += JsonWriter::quote(header[selected[k]]) + ":" + columns[k] + "]";
  }
  return json + "}}";
}

}  // namespace

std::string viewerTemplatePath() {
  if (const char* given = std::getenv("RMPKIT_VIEWER_PAGE"); given != nullptr && *given != '\0') return given;
  const std::filesystem::path folder = libraryFolder();
  const std::filesystem::path page = folder / ".." / "share" / "rmpkit" / "viewer.html";
  std::error_code error;
  if (!folder.empty() && std::filesystem::is_regular_file(page, error)) return page.lexically_normal().string();
  throw Error("error: the viewer's page is not built: no " + page.lexically_normal().string() +
              "; build it with `cmake --build BUILD --target rmpkit_viewer` (it needs node and npm: "
              "tools/install_dependencies.sh installs them), or set RMPKIT_VIEWER_PAGE to a viewer.html");
}

std::string viewerPage(const std::string& data_json) {
  const std::string path = viewerTemplatePath();
  std::string page = readFile(path, "the viewer's page template");
  const std::size_t at = page.find(kDataPlaceholder);
  if (at == std::string::npos) throw Error(path + ": error: not a viewer template (no " + kDataPlaceholder + ")");
  std::string data;
  data.reserve(data_json.size() + data_json.size() / 16);
  for (char c : data_json) {
    if (c == '<') data += "\\u003c";
    else data += c;
  }
  page.replace(at, std::string(kDataPlaceholder).size(), data);
  return page;
}

RunView writeRunView(const std::string& run_dir, std::size_t max_rows) {
  const std::filesystem::path dir(run_dir);
  const std::string scene_path = (dir / "scene.json").string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(scene_path, error))
    throw Error(scene_path + ": error: no such file; a run's directory holds scene.json from `rmpkit run`, `rmpkit "
                "study` or `rmpkit live` (runs written before the viewer existed have none: run them again)");
  std::string scene = readFile(scene_path, "the run's scene");
  while (!scene.empty() && std::isspace(static_cast<unsigned char>(scene.back()))) scene.pop_back();
  if (scene.empty() || scene.front() != '{' || scene.back() != '}')
    throw Error(scene_path + ":1:1: error: not a JSON object; expected the scene `rmpkit run` writes");
  RunView view;
  const std::string series = seriesJson((dir / "log.csv").string(), missionNodes(scene), std::max<std::size_t>(2, max_rows), view);
  const std::string title = "rmpkit view: " + std::filesystem::absolute(dir).lexically_normal().filename().string();
  const std::string data = "{\"mode\":\"replay\",\"title\":" + JsonWriter::quote(title) + ",\"scene\":" + scene +
                           ",\"series\":" + series + "}";
  const std::string page = viewerPage(data);
  view.path = (dir / "view.html").string();
  std::ofstream out(view.path, std::ios::binary);
  out << page;
  out.close();
  if (!out) throw Error(view.path + ": error: cannot write the viewer page");
  view.bytes = page.size();
  return view;
}

}  // namespace rmpkit::view
