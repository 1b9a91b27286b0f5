// study.csv, its column descriptions (study.columns.json) and the markdown summary of a study.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "rmpkit/errors.hpp"
#include "rmpkit/experiments/json.hpp"
#include "rmpkit/experiments/study.hpp"

namespace rmpkit {
namespace {


const char* kindName(ResultColumn::Kind kind) {
  switch (kind) {
    case ResultColumn::Kind::Key: return "key";
    case ResultColumn::Kind::Flag: return "flag";
    case ResultColumn::Kind::Figure: return "figure";
  }
  return "figure";
}

std::string columnsPath(const std::string& csv_path) {
  std::filesystem::path path(csv_path);
  return (path.parent_path() / (path.stem().string() + ".columns.json")).string();
}

std::string header(const StudyTable& table) {
  std::string text = "run,method,robot";
  for (const auto& axis : table.axes) text += "," + axis;
  text += ",seed";
  for (const auto& column : table.columns) text += "," + column.name;
  return text;
}

std::size_t keyCells(const StudyTable& table) { return 4 + table.axes.size(); }

/// A cell as study.csv writes it: a key as a whole number (or its missing text), a flag as 1 or 0, a figure with
/// 12 significant digits (empty where it does not exist).
std::string cellText(const ResultColumn& column, double value) {
  if (column.kind == ResultColumn::Kind::Key)
    return std::isnan(value) ? column.missing : std::to_string(static_cast<long long>(value));
  if (std::isnan(value)) return "";  // a flag or figure that does not apply (a method without adaptation)
  if (column.kind == ResultColumn::Kind::Flag) return value != 0.0 ? "1" : "0";
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

/// A cell of a study table as a finite decimal number (the whole cell: no hexadecimal, inf or nan), or nullopt.
std::optional<double> decimalCell(const std::string& cell) {
  double value = 0.0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, problem] = std::from_chars(cell.data(), end, value);
  if (cell.empty() || ptr != end || problem != std::errc() || !std::isfinite(value)) return std::nullopt;
  return value;
}

/// A cell of a column: a key's number or its missing text, a flag's 0 or 1, a figure's finite number or nothing
/// (not measured); throws std::invalid_argument naming the column, the cell and what was expected.
double cellValue(const ResultColumn& column, const std::string& cell) {
  if (column.kind == ResultColumn::Kind::Key && cell == column.missing) return std::numeric_limits<double>::quiet_NaN();
  if (cell.empty() && column.kind != ResultColumn::Kind::Key) return std::numeric_limits<double>::quiet_NaN();
  const std::optional<double> value = decimalCell(cell);
  const bool flag = column.kind == ResultColumn::Kind::Flag;
  if (value && (!flag || *value == 0.0 || *value == 1.0)) return *value;
  throw std::invalid_argument("column '" + column.name + "': got " + quotedExcerpt(cell) + ", expected " +
                              (flag ? std::string("0 or 1 (or nothing)")
                               : column.kind == ResultColumn::Kind::Key
                                   ? "a finite number" + (column.missing.empty() ? "" : " or '" + column.missing + "'")
                                   : std::string("a finite number (or nothing)")));
}

/// A run's or seed's cell: a whole number in decimal digits (no sign), or throws naming the column.
unsigned long long wholeCell(const std::string& cell, const char* column) {
  unsigned long long value = 0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, problem] = std::from_chars(cell.data(), end, value);
  if (cell.empty() || ptr != end || problem != std::errc())
    throw std::invalid_argument(std::string("column '") + column + "': got " + quotedExcerpt(cell) +
                                ", expected a whole number from 0 to 18446744073709551615");
  return value;
}

/// Writes text to path.part and renames it to path: a reader never sees a partly written file under its name.
void writeWhole(const std::string& path, const std::string& text, const std::string& what) {
  const std::string part = path + ".part";
  {
    std::ofstream file(part, std::ios::binary);
    file << text;
    file.flush();
    if (!file) throw Error(path + ": error: cannot write " + what);
  }
  std::error_code error;
  std::filesystem::rename(part, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(part, ignored);
    throw Error(path + ": error: cannot write " + what + " (renaming " + part + ": " + error.message() + ")");
  }
}

void writeColumns(const std::string& path, const StudyTable& table) {
  JsonWriter json;
  json.beginObject();
  json.key("axes").value(table.axes);
  json.key("pooled").value(table.pooled);
  json.key("item").value(table.item);
  json.key("columns").beginArray();
  for (const auto& column : table.columns) {
    json.beginObject();
    json.key("name").value(column.name);
    json.key("kind").value(kindName(column.kind));
    json.key("heading").value(column.heading);
    json.key("missing").value(column.missing);
    json.endObject();
  }
  json.endArray();
  json.key("shard").beginObject();
  json.key("study").value(table.shard.study);
  json.key("options").value(table.shard.options);
  json.key("index").value(table.shard.index);
  json.key("count").value(table.shard.count);
  json.key("runs").value(table.shard.runs);
  json.key("study_runs").value(table.shard.study_runs);
  json.key("rows").value(static_cast<long long>(table.rows.size()));
  json.endObject();
  json.endObject();
  writeWhole(path, json.text() + "\n", "the study's column descriptions");
}

/// The column descriptions written beside a study CSV, and the number of rows the CSV holds.
void readColumns(const std::string& path, StudyTable& table, long long& rows) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(path + ": error: cannot read the study's column descriptions: the file does not exist (written "
                "beside every study CSV by rmpkit study)");
  try {
    const YAML::Node root = YAML::LoadFile(path);
    table.axes = root["axes"].as<std::vector<std::string>>();
    table.pooled = root["pooled"].as<std::vector<std::string>>();
    table.item = root["item"].as<std::string>();
    for (const auto& entry : root["columns"]) {
      ResultColumn column;
      column.name = entry["name"].as<std::string>();
      const std::string kind = entry["kind"].as<std::string>();
      if (kind != "key" && kind != "flag" && kind != "figure") throw std::invalid_argument("kind " + kind);
      column.kind = kind == "key" ? ResultColumn::Kind::Key
                                  : kind == "flag" ? ResultColumn::Kind::Flag : ResultColumn::Kind::Figure;
      column.heading = entry["heading"].as<std::string>();
      column.missing = entry["missing"].as<std::string>();
      table.columns.push_back(column);
    }
    const YAML::Node shard = root["shard"];
    // IsDefined first: on a missing key it answers false where IsMap would throw yaml-cpp's "invalid node".
    if (!shard.IsDefined() || !shard.IsMap()) throw std::invalid_argument("no shard");
    table.shard.study = shard["study"].as<std::string>();
    table.shard.options = shard["options"].as<std::string>();
    table.shard.index = shard["index"].as<int>();
    table.shard.count = shard["count"].as<int>();
    table.shard.runs = shard["runs"].as<long long>();
    table.shard.study_runs = shard["study_runs"].as<long long>();
    rows = shard["rows"].as<long long>();
    const StudyShard& read = table.shard;
    if (read.count < 1 || read.index < 1 || read.index > read.count || read.study_runs < 0 || rows < 0 ||
        read.runs != shardRunCount(read.study_runs, read.index, read.count))
      throw std::invalid_argument("shard " + std::to_string(read.index) + " of " + std::to_string(read.count) +
                                  " with " + std::to_string(read.runs) + " of " + std::to_string(read.study_runs) +
                                  " runs is not a shard");
  } catch (const std::exception& problem) {
    throw Error(path + ": error: malformed column descriptions (" + problem.what() +
                "); expected {axes, pooled, item, columns: [{name, kind: key|flag|figure, heading, missing}], shard: "
                "{study, options, index, count, runs, study_runs, rows}}");
  }
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

StudyRow parseRow(const StudyTable& table, const std::vector<std::string>& cells) {
  const std::size_t keys = keyCells(table);
  if (cells.size() != keys + table.columns.size()) throw std::invalid_argument("column count");
  StudyRow row;
  const unsigned long long run = wholeCell(cells[0], "run");
  if (run > static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
    throw std::invalid_argument("column 'run': got " + quotedExcerpt(cells[0]) + ", expected a run number");
  row.run = static_cast<long long>(run);
  row.method = cells[1];
  row.robot = cells[2];
  row.axes.assign(cells.begin() + 3, cells.begin() + static_cast<std::ptrdiff_t>(keys) - 1);
  row.seed = wholeCell(cells[keys - 1], "seed");
  for (std::size_t c = 0; c < table.columns.size(); ++c) row.values.push_back(cellValue(table.columns[c], cells[keys + c]));
  return row;
}

/// "median [25th, 75th]" of values (linear interpolation between order statistics).
std::string quantiles(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  auto at = [&](double p) {
    const double position = p * static_cast<double>(values.size() - 1);
    const std::size_t low = static_cast<std::size_t>(std::floor(position));
    const std::size_t high = std::min(values.size() - 1, low + 1);
    return values[low] + (position - static_cast<double>(low)) * (values[high] - values[low]);
  };
  char text[64];
  std::snprintf(text, sizeof text, "%.2f [%.2f, %.2f]", at(0.5), at(0.25), at(0.75));
  return text;
}

/// The item's name in study.md: its key cells joined by " → " ("start → 1").
std::string itemName(const StudyTable& table, const StudyRow& row) {
  std::string name;
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    if (table.columns[c].kind == ResultColumn::Kind::Key)
      name += (name.empty() ? "" : " → ") + cellText(table.columns[c], row.values[c]);
  return name;
}

bool isPooled(const StudyTable& table, std::size_t axis) {
  return std::find(table.pooled.begin(), table.pooled.end(), table.axes[axis]) != table.pooled.end();
}

/// A row's line in study.md: method, robot, the value of every axis that is not pooled, and its item (or, with a
/// pooled axis, the items pooled: "30 transitions").
std::vector<std::string> lineKeys(const StudyTable& table, const StudyRow& row, std::size_t pooled_items) {
  std::vector<std::string> keys{row.method, row.robot};
  for (std::size_t a = 0; a < table.axes.size(); ++a)
    if (!isPooled(table, a)) keys.push_back(row.axes[a]);
  keys.push_back(table.pooled.empty() ? itemName(table, row)
                                      : std::to_string(pooled_items) + " " + table.item + "s");
  return keys;
}

/// One line of study.md: the members' flag counts and figure quantiles, "(k of n)" where some have no value.
std::string summaryLine(const StudyTable& table, const std::vector<const StudyRow*>& members,
                        const std::vector<std::string>& keys) {
  const std::string n = std::to_string(members.size());
  std::string line = "|";
  for (const auto& key : keys) line += " " + key + " |";
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const ResultColumn::Kind kind = table.columns[c].kind;
    if (kind == ResultColumn::Kind::Key) continue;
    std::vector<double> values;
    int ones = 0;
    for (const StudyRow* r : members) {
      if (!std::isnan(r->values[c])) values.push_back(r->values[c]);
      ones += r->values[c] != 0.0 && !std::isnan(r->values[c]) ? 1 : 0;
    }
    if (kind == ResultColumn::Kind::Flag && values.empty()) {
      line += " - |";  // does not apply to any member
    } else if (kind == ResultColumn::Kind::Flag) {
      line += " " + std::to_string(ones) + "/" + std::to_string(values.size()) + " |";
    } else if (values.empty()) {
      line += " - |";
    } else {
      line += " " + quantiles(values) + (values.size() < members.size() ? " (" + std::to_string(values.size()) +
                                                                               " of " + n + ")" : "") + " |";
    }
  }
  return line + "\n";
}

}  // namespace

void writeStudyCsv(const std::string& path, const StudyTable& table) {
  // The description first: a CSV under its own name then always has the description of its rows beside it.
  writeColumns(columnsPath(path), table);
  std::ostringstream file;
  file << header(table) << "\n";
  for (const StudyRow& row : table.rows) {
    file << row.run << "," << row.method << "," << row.robot;
    for (const auto& label : row.axes) file << "," << label;
    file << "," << row.seed;
    for (std::size_t c = 0; c < table.columns.size(); ++c) file << "," << cellText(table.columns[c], row.values[c]);
    file << "\n";
  }
  writeWhole(path, file.str(), "the study table");
}

StudyTable readStudyCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw Error(path + ": error: cannot read the study table: the file does not exist");
  StudyTable table;
  long long described_rows = 0;
  readColumns(columnsPath(path), table, described_rows);
  std::string line;
  std::getline(file, line);
  if (line != header(table))
    throw Error(path + ":1: error: not a study table of these columns; expected the header '" + header(table) +
                "' (from " + columnsPath(path) + ")");
  for (int number = 2; std::getline(file, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCells(line);
    if (cells.size() != keyCells(table) + table.columns.size())
      throw Error(path + ":" + std::to_string(number) + ": error: malformed row of " + std::to_string(cells.size()) +
                  " cells; expected " + std::to_string(keyCells(table) + table.columns.size()) +
                  " comma-separated cells in the order " + header(table));
    try {
      table.rows.push_back(parseRow(table, cells));
    } catch (const std::invalid_argument& problem) {
      throw Error(path + ":" + std::to_string(number) + ": error: malformed row: " + problem.what());
    }
  }
  if (static_cast<long long>(table.rows.size()) != described_rows)
    throw Error(path + ": error: holds " + std::to_string(table.rows.size()) + " rows where its description (" +
                columnsPath(path) + ") counts " + std::to_string(described_rows) + "; the table was cut short or "
                "changed after rmpkit study wrote it");
  return table;
}

std::string studyTable(const StudyTable& table) {
  std::vector<std::string> items;  // the distinct items, for a pooled line's count
  for (const StudyRow& r : table.rows)
    if (std::find(items.begin(), items.end(), itemName(table, r)) == items.end()) items.push_back(itemName(table, r));
  // Groups in first-seen order of their keys: method, robot, the axes not pooled, the item.
  std::vector<std::vector<std::string>> keys;
  std::vector<std::vector<const StudyRow*>> groups;
  for (const StudyRow& r : table.rows) {
    const std::vector<std::string> key = lineKeys(table, r, items.size());
    const auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      groups.push_back({&r});
    } else {
      groups[static_cast<std::size_t>(it - keys.begin())].push_back(&r);
    }
  }
  std::string heading = "| method | robot |", rule = "|---|---|";
  for (std::size_t a = 0; a < table.axes.size(); ++a)
    if (!isPooled(table, a)) heading += " " + table.axes[a] + " |", rule += "---|";
  heading += " " + table.item + " |";
  rule += "---|";
  for (const auto& column : table.columns) {
    if (column.kind == ResultColumn::Kind::Key) continue;
    heading += " " + (column.heading.empty() ? column.name : column.heading) + " |";
    rule += "---|";
  }
  std::string text = heading + "\n" + rule + "\n";
  for (std::size_t g = 0; g < groups.size(); ++g) text += summaryLine(table, groups[g], keys[g]);
  return text;
}

}  // namespace rmpkit
