// Numbers on the command line, read strictly: the whole text, in range, or a UsageError that names the option.
#include <charconv>
#include <filesystem>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "rmpkit/errors.hpp"

namespace rmpkit::cli {

namespace {

/// A bound as the messages print it: integers without a fraction, others in their shortest form.
std::string boundText(double value) {
  std::ostringstream text;
  text.precision(15);
  text << value;
  return text.str();
}

std::string withUsage(const std::string& message, const std::string& usage) {
  return usage.empty() ? message : message + "\n" + usage;
}

}  // namespace

std::vector<double> parseNumberList(const std::string& option, const std::string& text) {
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw UsageError(option + ": expected comma-separated numbers, got '" + text + "'");
  std::vector<double> values;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    std::size_t first = begin, last = comma;  // the entry without surrounding spaces
    while (first < last && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
    while (last > first && std::isspace(static_cast<unsigned char>(text[last - 1]))) --last;
    const std::string item = text.substr(first, last - first);
    const char* start = item.c_str() + (item.size() > 1 && item[0] == '+' && item[1] != '-' ? 1 : 0);
    double value = 0.0;
    const auto [end, error] = std::from_chars(start, item.c_str() + item.size(), value, std::chars_format::general);
    if (item.empty() || error != std::errc() || end != item.c_str() + item.size() || !std::isfinite(value))
      throw UsageError(option + ": " + (item.empty() ? "an empty entry" : "'" + item + "'") +
                       " is not a finite number (in '" + text + "')");
    values.push_back(value);
    if (comma == text.size()) break;
    begin = comma + 1;
  }
  return values;
}

unsigned long long parseWholeNumber(const std::string& option, const std::string& text, unsigned long long low,
                                    unsigned long long high, const std::string& usage) {
  unsigned long long value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value, 10);
  const bool digits = !text.empty() && std::isdigit(static_cast<unsigned char>(text[0])) && stop == end;
  if (!digits || error != std::errc() || value < low || value > high)
    throw UsageError(withUsage(option + ": expected a whole number from " + std::to_string(low) + " to " +
                                   std::to_string(high) + "; got " + quotedExcerpt(text),
                               usage));
  return value;
}

std::string existingFolder(const std::string& option, const std::string& text) {
  std::error_code error;
  const auto status = std::filesystem::status(text, error);
  if (text.empty()) throw UsageError(option + ": expected a folder; got an empty text");
  if (std::filesystem::is_directory(status)) return text;
  throw UsageError(option + ": expected a folder; got " + quotedExcerpt(text) +
                   (std::filesystem::exists(status) ? ", which is a file" : ", which does not exist"));
}

double parseRealNumber(const std::string& option, const std::string& text, double low, double high,
                       const std::string& usage) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const char* start = text.size() > 1 && text[0] == '+' && text[1] != '-' ? text.data() + 1 : text.data();
  const auto [stop, error] = std::from_chars(start, end, value, std::chars_format::general);
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value) || value < low || value > high)
    throw UsageError(withUsage(option + ": expected a number from " + boundText(low) + " to " + boundText(high) +
                                   "; got " + quotedExcerpt(text),
                               usage));
  return value;
}

void prepareOutputDirectory(const std::string& option, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(dir, error)) return;
  // The nearest existing part of the path: a file there is the usual mistake, named as such.
  for (fs::path part = fs::path(dir); !part.empty(); part = part.parent_path()) {
    if (fs::exists(part, error) && !fs::is_directory(part, error))
      throw UsageError(option + ": '" + dir + "' cannot be an output directory: '" + part.string() +
                       "' is a file, not a directory");
    if (part == part.parent_path()) break;
  }
  fs::create_directories(dir, error);
  if (error) throw UsageError(option + ": cannot create the output directory '" + dir + "': " + error.message());
}

}  // namespace rmpkit::cli
