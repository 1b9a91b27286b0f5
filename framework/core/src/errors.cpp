#include "rmpkit/errors.hpp"

#include <algorithm>
#include <numeric>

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

}  // namespace rmpkit
