// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/text_scanner.h"

#include <cctype>
#include <charconv>
#include <cmath>

#include "engine/error.h"

namespace plinth {

bool parse_double(std::string_view token, double& value) {
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc() && ptr == end) {
    return true;
  }
  // from_chars refuses a leading '+', which some writers emit
  if (!token.empty() && token[0] == '+') {
    auto [ptr2, ec2] = std::from_chars(token.data() + 1, end, value);
    return ec2 == std::errc() && ptr2 == end;
  }
  return false;
}

bool parse_int(std::string_view token, int64_t& value) {
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

void TextScanner::skip_space(bool cross_lines) {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      if (!cross_lines) {
        return;
      }
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (c == '#' && comments_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') {
        ++pos_;
      }
    } else {
      return;
    }
  }
}

std::string_view TextScanner::next_token() {
  skip_space(true);
  const size_t start = pos_;
  while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
         !(comments_ && text_[pos_] == '#')) {
    ++pos_;
  }
  return text_.substr(start, pos_ - start);
}

std::string_view TextScanner::next_token_on_line() {
  skip_space(false);
  if (pos_ >= text_.size() || text_[pos_] == '\n') {
    return {};
  }
  return next_token();
}

void TextScanner::skip_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') {
    ++pos_;
  }
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
}

bool TextScanner::skip_blank_lines() {
  skip_space(true);
  return pos_ < text_.size();
}

bool TextScanner::at_end() { return !skip_blank_lines(); }

void TextScanner::fail(const std::string& problem) const {
  throw InputError(file_, "line " + std::to_string(line_) + ": " + problem);
}

namespace {

double to_double(TextScanner& s, std::string_view token, const char* what) {
  if (token.empty()) {
    s.fail(std::string("expected ") + what + ", found the end of the " +
           (s.exhausted() ? "file" : "line"));
  }
  double v = 0;
  if (!parse_double(token, v)) {
    s.fail(std::string("expected ") + what + ", found '" + std::string(token.substr(0, 40)) + "'");
  }
  if (!std::isfinite(v)) {
    s.fail(std::string(what) + " is not finite ('" + std::string(token) + "')");
  }
  return v;
}

int64_t to_int(TextScanner& s, std::string_view token, const char* what, int64_t lo, int64_t hi) {
  if (token.empty()) {
    s.fail(std::string("expected ") + what + ", found the end of the " +
           (s.exhausted() ? "file" : "line"));
  }
  int64_t v = 0;
  if (!parse_int(token, v)) {
    s.fail(std::string("expected ") + what + " (an integer), found '" +
           std::string(token.substr(0, 40)) + "'");
  }
  if (v < lo || v > hi) {
    s.fail(std::string(what) + " is " + std::to_string(v) + ", outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

double TextScanner::next_double(const char* what) { return to_double(*this, next_token(), what); }
double TextScanner::next_double_on_line(const char* what) {
  return to_double(*this, next_token_on_line(), what);
}
int64_t TextScanner::next_int(const char* what, int64_t lo, int64_t hi) {
  return to_int(*this, next_token(), what, lo, hi);
}
int64_t TextScanner::next_int_on_line(const char* what, int64_t lo, int64_t hi) {
  return to_int(*this, next_token_on_line(), what, lo, hi);
}

}  // namespace plinth
