// SPDX-License-Identifier: GPL-3.0-or-later
// Reading whitespace-separated text formats with the line number of every token at hand.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace plinth {

/// A cursor over text that splits it into tokens and lines, skipping `#` comments when asked.
/// Errors are InputError naming `file` and the current line.
class TextScanner {
 public:
  TextScanner(std::string_view text, std::string file, bool hash_comments)
      : text_(text), file_(std::move(file)), comments_(hash_comments) {}

  /// Next token on any line, or an empty view at the end of the text.
  std::string_view next_token();
  /// Next token on the current line only, or an empty view where the line ends.
  std::string_view next_token_on_line();
  /// Skip the rest of the current line (including its newline).
  void skip_line();
  /// Skip blank and comment-only lines; true if some text remains.
  bool skip_blank_lines();
  /// Whether the text is used up (only whitespace and comments left).
  bool at_end();

  /// The next token as a finite double; `what` names it in the error.
  double next_double(const char* what);
  /// The next token as an integer within [lo, hi]; `what` names it in the error.
  int64_t next_int(const char* what, int64_t lo, int64_t hi);
  /// The same, but the token must be on the current line.
  double next_double_on_line(const char* what);
  int64_t next_int_on_line(const char* what, int64_t lo, int64_t hi);

  /// Whether the cursor has reached the end of the text (nothing skipped).
  bool exhausted() const { return pos_ >= text_.size(); }
  /// Line number (from 1) of the cursor.
  int64_t line() const { return line_; }
  /// Byte offset of the cursor.
  size_t offset() const { return pos_; }
  /// Throw an InputError about the current line.
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  void skip_space(bool cross_lines);
  std::string_view text_;
  std::string file_;
  bool comments_;
  size_t pos_ = 0;
  int64_t line_ = 1;
};

/// Parse a whole token as a double (accepting nan and inf, which the caller then checks).
bool parse_double(std::string_view token, double& value);
/// Parse a whole token as a signed 64-bit integer.
bool parse_int(std::string_view token, int64_t& value);

}  // namespace plinth
