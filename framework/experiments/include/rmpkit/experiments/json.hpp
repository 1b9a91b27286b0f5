// A small JSON writer for result files and --json output (no dependency needed for writing).
#pragma once

#include <string>
#include <vector>

namespace rmpkit {

/// Builds compact, valid JSON text; numbers are written with 17 significant digits (round-trip), non-finite as null.
class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  /// The key of the next value inside an object.
  JsonWriter& key(const std::string& name);
  JsonWriter& value(double number);
  JsonWriter& value(long long number);
  JsonWriter& value(int number) { return value(static_cast<long long>(number)); }
  JsonWriter& value(unsigned long long number);
  JsonWriter& value(bool flag);
  JsonWriter& value(const std::string& text);
  JsonWriter& value(const char* text) { return value(std::string(text)); }
  JsonWriter& null();
  /// Inserts json_text, already a complete JSON value, as the next value.
  JsonWriter& raw(const std::string& json_text);
  JsonWriter& value(const std::vector<double>& numbers);
  JsonWriter& value(const std::vector<std::string>& texts);
  const std::string& text() const { return text_; }

  /// The text as a JSON string literal, quotes included.
  static std::string quote(const std::string& text);

 private:
  void separate();
  std::string text_;
  std::vector<bool> first_;  // per open container: no element yet
  bool after_key_ = false;
};

}  // namespace rmpkit
