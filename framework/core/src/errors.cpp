#include "rmpkit/errors.hpp"

#include <algorithm>
#include <numeric>
#include <cstdio>

namespace rmpkit {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::vector<std::string> nearestNames(const std::string& name, const std::vector<std::string>& candidates,
                                      std::size_t max_count) {
  // Close in edit distance, or containing what was typed (a prefix of a longer name counts as close).
  const std::size_t threshold = std::max<std::size_t>(2, name.size() / 3);
  std::vector<std::pair<std::size_t, std::string>> scored;
  scored.reserve(candidates.size());
  for (const auto& candidate : candidates) {
    std::size_t score = editDistance(name, candidate);
    if (!name.empty() && candidate.find(name) != std::string::npos) score = std::min<std::size_t>(score, 1);
    if (score <= threshold) scored.emplace_back(score, candidate);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> result;
  // Only the closest: a clear favourite is shown alone, ties together.
  for (std::size_t i = 0; i < scored.size() && i < max_count && scored[i].first == scored[0].first; ++i)
    result.push_back(scored[i].second);
  return result;
}

std::string suggestionNote(const std::string& name, const std::vector<std::string>& candidates, const char* what) {
  const auto near = nearestNames(name, candidates);
  if (!near.empty()) return "\n  note: did you mean " + quotedList(near) + "?";
  std::string note = std::string("\n  note: ") + what + " are: ";
  const std::size_t shown = std::min<std::size_t>(candidates.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) note += (i ? ", " : "") + candidates[i];
  if (candidates.size() > shown) note += ", ... (" + std::to_string(candidates.size()) + " in all)";
  return note;
}

std::string quotedList(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += (i + 1 == names.size()) ? " or " : ", ";
    text += "'" + names[i] + "'";
  }
  return text;
}

std::string quotedExcerpt(const std::string& text) {
  constexpr std::size_t kWhole = 80, kShown = 60;
  if (text.size() <= kWhole && text.find('\n') == std::string::npos) return "'" + text + "'";
  std::string shown;
  for (std::size_t i = 0; i < text.size() && i < kShown; ++i) shown += text[i] == '\n' ? std::string("\u23ce") : std::string(1, text[i]);
  // Do not end inside a UTF-8 sequence.
  while (!shown.empty() && (static_cast<unsigned char>(shown.back()) & 0xC0) == 0x80) shown.pop_back();
  if (!shown.empty() && (static_cast<unsigned char>(shown.back()) & 0xC0) == 0xC0) shown.pop_back();
  return "'" + shown + "\u2026' (" + std::to_string(text.size()) + " characters)";
}

std::size_t firstInvalidUtf8(const std::string& text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char lead = byte(i);
    const std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    if (lead == 0 || length == 0 || (length == 2 && lead < 0xC2) || (length == 4 && lead > 0xF4) ||
        i + length > text.size())
      return i;
    for (std::size_t k = 1; k < length; ++k)
      if ((byte(i + k) >> 6) != 0x2) return i;
    if (length == 3) {
      const unsigned char second = byte(i + 1);
      if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second >= 0xA0)) return i;  // overlong, surrogate
    }
    if (length == 4) {
      const unsigned char second = byte(i + 1);
      if ((lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second >= 0x90)) return i;  // overlong, past U+10FFFF
    }
    i += length;
  }
  return std::string::npos;
}

std::string textPosition(const std::string& text, std::size_t offset) {
  const std::size_t line_start = offset == 0 ? 0 : text.rfind('\n', offset - 1) + 1;  // npos + 1 = 0 on line 1
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
  return std::to_string(line) + ":" + std::to_string(offset - line_start + 1);
}

std::string notUtf8Problem(const std::string& text, std::size_t offset) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[offset]));
  return std::string("not UTF-8 text: byte ") + hex + " at offset " + std::to_string(offset);
}

}  // namespace rmpkit
