// input/csv_replay: recorded joystick input u_H(t) replayed from a CSV file with a header and the columns
// t, u_1, ..., u_d (t in s, increasing; d = the dimension of H), held or interpolated between samples.
//
//   input:
//     type: input/csv_replay
//     params: {file: recordings/operator_3.csv, interpolation: linear}
//
// Before the first sample and after the last one the input is the first / last sample (or zero with
// outside: zero). The whole file is read and checked when the experiment is built; a step is a cursor move.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <rmpkit/errors.hpp>
#include <rmpkit/input_space.hpp>
#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>

namespace {

/// The shortest text that reads back as x (0.1, not to_string's 0.100000, which shows 1e-7 and 2e-7 as equal).
std::string shortest(double x) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof(text), x).ptr;
  return std::string(text, end);
}

struct Cursor : rmpkit::Workspace {
  std::size_t index = 0;  // last sample with time <= t
};

class CsvReplay : public rmpkit::InputSource {
 public:
  /// The parameters, each declared once with its default as the initialiser.
  struct Settings {
    std::string file;          ///< the CSV file; required
    bool linear = false;       ///< interpolation: linear between samples, or hold the last one
    bool zero_outside = true;  ///< outside: zero before the first and after the last sample, or hold
    double time_offset = 0.0;  ///< added to the file's times (s)
    static void declare(rmpkit::ParamFields<Settings>& f) {
      f.path("file", &Settings::file, "CSV with a header line and columns t, u_1, ..., u_d (t in s, increasing)")
          .required();
      f.choice("interpolation", &Settings::linear, {{"hold", false}, {"linear", true}},
               "between samples: the last one, or linear");
      f.choice("outside", &Settings::zero_outside, {{"hold", false}, {"zero", true}},
               "before the first and after the last sample");
      f.number("time_offset", &Settings::time_offset, "added to the file's times", "s");
    }
  };
  static rmpkit::ParamSchema schema() { return rmpkit::ParamFields<Settings>::schema(); }

  explicit CsvReplay(const rmpkit::PluginContext& context)
      : settings_(rmpkit::ParamFields<Settings>::read(context.params)) {
    if (context.input_space == nullptr)
      throw rmpkit::ParameterError("", "needs the operator's input manifold H (its dimension is the number of u "
                                       "columns); add an input_space section");
    dim_ = context.input_space->dim();
    const std::string& file = settings_.file;
    std::error_code error;
    if (std::filesystem::is_directory(file, error))
      throw rmpkit::ParameterError("file", "cannot read '" + file + "': it is a folder, not a file");
    std::ifstream in(file);
    if (!in) throw rmpkit::ParameterError("file", "cannot read '" + file + "': the file does not exist or is not readable");
    std::string line;
    if (!std::getline(in, line)) throw rmpkit::ParameterError("file", file + ": the file is empty; expected a header line");
    checkHeader(file, line);
    const double offset = settings_.time_offset;
    for (int number = 2; std::getline(in, line); ++number) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<double> cells;
      std::stringstream stream(line);
      for (std::string cell; std::getline(stream, cell, ',');) {
        const std::optional<double> value = decimalNumber(cell);
        if (!value)
          throw rmpkit::ParameterError("file", file + ":" + std::to_string(number) + ": cell " +
                                       std::to_string(cells.size() + 1) + " is not a finite decimal number; got " +
                                       rmpkit::quotedExcerpt(cell));
        cells.push_back(*value);
      }
      if (static_cast<int>(cells.size()) != dim_ + 1)
        throw rmpkit::ParameterError("file", file + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                                     " cells; expected " + std::to_string(dim_ + 1) + " (t and one per coordinate of H)");
      if (!times_.empty() && !(cells[0] + offset > times_.back()))
        throw rmpkit::ParameterError("file", file + ":" + std::to_string(number) + ": time " + shortest(cells[0]) +
                                     " does not increase; expected t > " + shortest(times_.back() - offset));
      times_.push_back(cells[0] + offset);
      values_.insert(values_.end(), cells.begin() + 1, cells.end());
    }
    if (times_.empty()) throw rmpkit::ParameterError("file", file + ": no samples after the header");
  }

  /// A cell as a finite number in decimal (spaces around it allowed; no hexadecimal, inf or nan), or nullopt.
  static std::optional<double> decimalNumber(const std::string& cell) {
    const std::size_t first = cell.find_first_not_of(" \t\r"), last = cell.find_last_not_of(" \t\r");
    if (first == std::string::npos) return std::nullopt;
    double value = 0.0;
    const char* end = cell.data() + last + 1;
    const auto [ptr, problem] = std::from_chars(cell.data() + first, end, value);
    if (ptr != end || problem != std::errc() || !std::isfinite(value)) return std::nullopt;
    return value;
  }

  /// The first line is the header: t and one name per coordinate of H, not a sample (which would be lost).
  void checkHeader(const std::string& file, const std::string& line) const {
    std::vector<std::string> names;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) names.push_back(cell);
    const bool numbers = !names.empty() && std::all_of(names.begin(), names.end(), [](const std::string& cell) {
      return decimalNumber(cell).has_value();
    });
    if (numbers)
      throw rmpkit::ParameterError("file", file + ":1: the first line is a sample (" + rmpkit::quotedExcerpt(line) +
                                   "), not a header; expected a header line first, e.g. t," +
                                   (dim_ > 0 ? "u_1" : "") + (dim_ > 1 ? ",...,u_" + std::to_string(dim_) : ""));
    if (static_cast<int>(names.size()) != dim_ + 1)
      throw rmpkit::ParameterError("file", file + ":1: the header has " + std::to_string(names.size()) +
                                   " columns; expected " + std::to_string(dim_ + 1) +
                                   " (t and one per coordinate of H)");
  }

  int dim() const override { return dim_; }
  std::unique_ptr<rmpkit::Workspace> createWorkspace(const rmpkit::RmpTree&) const override { return std::make_unique<Cursor>(); }

  bool update(const rmpkit::InputSourceInput& in, Eigen::Ref<Eigen::VectorXd> u, rmpkit::Workspace* workspace) const override {
    auto& cursor = *static_cast<Cursor*>(workspace);
    const std::size_t n = times_.size();
    if (in.t < times_.front() || in.t > times_.back()) {
      if (settings_.zero_outside) u.setZero();
      else u = sample(in.t < times_.front() ? 0 : n - 1);
      return true;
    }
    if (times_[cursor.index] > in.t) cursor.index = 0;  // time went back (a new run): search from the start
    while (cursor.index + 1 < n && times_[cursor.index + 1] <= in.t) ++cursor.index;
    const std::size_t k = cursor.index;
    if (!settings_.linear || k + 1 >= n) {
      u = sample(k);
    } else {
      const double s = (in.t - times_[k]) / (times_[k + 1] - times_[k]);
      u = (1.0 - s) * sample(k) + s * sample(k + 1);
    }
    return true;
  }

 private:
  Eigen::Map<const Eigen::VectorXd> sample(std::size_t k) const {
    return Eigen::Map<const Eigen::VectorXd>(values_.data() + k * static_cast<std::size_t>(dim_), dim_);
  }

  Settings settings_;
  int dim_ = 0;
  std::vector<double> times_, values_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::inputSourcePlugin<CsvReplay>(
    "input/csv_replay", "recorded joystick input u_H(t) from a CSV file (t, u_1, ..., u_d), held or interpolated"))
