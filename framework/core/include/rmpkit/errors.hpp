// Error types and helpers for messages that name what was found and what was expected.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rmpkit {

/// Base of every error rmpkit throws at set-up time (never inside a control step).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A URDF or robot-model problem; the message names the file.
class RobotModelError : public Error {
 public:
  using Error::Error;
};

/// A tree that cannot be built: wrong dimensions, children under a leaf, duplicate names.
class TreeError : public Error {
 public:
  using Error::Error;
};

/// Levenshtein edit distance between two strings.
std::size_t editDistance(const std::string& a, const std::string& b);

/// Up to max_count candidates closest to name, ties only (edit distance <= max(2, |name|/3), or containing it).
std::vector<std::string> nearestNames(const std::string& name, const std::vector<std::string>& candidates,
                                      std::size_t max_count = 3);

/// "\n  note: did you mean ...?" with the nearest names, or "\n  note: <what> are: ..." listing them when none is near.
std::string suggestionNote(const std::string& name, const std::vector<std::string>& candidates, const char* what);

/// Text found in the input, as a message quotes it: 'text' when it is one line of at most 80 characters, else its
/// first 60 characters (line breaks as ⏎) then "…' (N characters)", so a wrong file never floods a message.
std::string quotedExcerpt(const std::string& text);

/// The offset of the first byte that is not part of well-formed UTF-8 text (a NUL, a stray continuation byte, a
/// sequence cut short, an overlong or surrogate form), or npos.
std::size_t firstInvalidUtf8(const std::string& text);

/// "LINE:COLUMN" (both from 1, the column in bytes) of a byte offset in a text.
std::string textPosition(const std::string& text, std::size_t offset);

/// "not UTF-8 text: byte 0xE9 at offset N" for the byte at an offset firstInvalidUtf8() found.
std::string notUtf8Problem(const std::string& text, std::size_t offset);

/// "'a', 'b' or 'c'" for a list of names.
std::string quotedList(const std::vector<std::string>& names);

}  // namespace rmpkit
