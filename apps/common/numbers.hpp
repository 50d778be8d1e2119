#pragma once
/// \file numbers.hpp
/// The one rule by which the apps read a number from text: every option and every scenario value
/// that is a number goes through these functions (a scenario's TOML number is read from the text
/// written in the file, so `ks = 0x10` is refused there as `--ks 0x10` is on the command line).
/// With D a decimal digit 0-9, the whole text must be, with nothing before or after it (no
/// blanks):
///   real      [+-]? (D+ [. D*] | . D+) ([eE] [+-]? D+)?   or   [+-]? (inf | nan)
///   integer   [+-]? D+                      (no fraction, no exponent: 1e3 is a real)
///   seed      D+                            (no sign; below 2^64)
///   list      real (, real)*                (no blanks around the commas, no empty item)
///   size      D+ x D+                       (width x height, e.g. 1280x720)
/// No hexadecimal (0x10), octal or binary forms, no digit separators (1_000). A real whose value
/// overflows a double, or underflows to 0 from a non-zero text, is out of range, as is an
/// integer outside the long range; nothing is wrapped or saturated. inf and nan are numbers but
/// in no Range (ranges hold finite numbers only), so they are refused with the range. Documented
/// for users in docs/apps.md, "Numbers".

#include "usage_error.hpp"

#include <springs/io/format.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace springs::app {

/// Allowed range of a number; `open_min`/`open_max` exclude the end point. Only finite numbers
/// are in any range: an infinite end point means "no limit", written "(0, inf)".
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool open_min = false;
  bool open_max = false;

  static Range positive(double max = std::numeric_limits<double>::infinity()) { return {0.0, max, true, false}; }
  static Range non_negative(double max = std::numeric_limits<double>::infinity()) { return {0.0, max, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }

  bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (open_min ? !(x > min) : !(x >= min)) return false;
    if (open_max ? !(x < max) : !(x <= max)) return false;
    return true;
  }
  std::string text() const {
    std::ostringstream s;
    s << (open_min || std::isinf(min) ? "(" : "[") << io::format_number(min) << ", " << io::format_number(max)
      << (open_max || std::isinf(max) ? ")" : "]");
    return s.str();
  }
};

namespace detail {

/// The end of the run of digits in `t` from `i`.
inline std::size_t digits_end(std::string_view t, std::size_t i) {
  while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
  return i;
}

inline std::size_t sign_length(std::string_view t) { return !t.empty() && (t[0] == '+' || t[0] == '-') ? 1 : 0; }

}  // namespace detail

/// True if `t` is a seed's text: D+.
inline bool is_digits_text(std::string_view t) { return !t.empty() && detail::digits_end(t, 0) == t.size(); }

/// True if `t` is an integer's text: [+-]? D+.
inline bool is_integer_text(std::string_view t) { return is_digits_text(t.substr(detail::sign_length(t))); }

/// True if `t` is a real's text: [+-]? (D+ [. D*] | . D+) ([eE] [+-]? D+)?, or [+-]? (inf | nan).
inline bool is_real_text(std::string_view t) {
  const std::size_t begin = detail::sign_length(t);
  if (t.substr(begin) == "inf" || t.substr(begin) == "nan") return true;
  std::size_t i = detail::digits_end(t, begin);
  bool mantissa = i > begin;
  if (i < t.size() && t[i] == '.') {
    const std::size_t fraction_end = detail::digits_end(t, i + 1);
    mantissa = mantissa || fraction_end > i + 1;
    i = fraction_end;
  }
  if (!mantissa) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    const std::size_t exponent = i + 1 + detail::sign_length(t.substr(i + 1));
    i = detail::digits_end(t, exponent);
    if (i == exponent) return false;
  }
  return i == t.size();
}

/// `text` as a real by the rule above; range not checked. Throws InvalidValue saying what is
/// allowed.
inline double parse_real(const std::string& text, const std::string& allowed) {
  if (!is_real_text(text)) throw InvalidValue("value " + shown_text(text) + " is not a number (allowed: " + allowed + ")");
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);  // from_chars takes no '+'
  double x = 0.0;
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), x);
  if (ec == std::errc::result_out_of_range) {
    throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  }
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw InvalidValue("value " + shown_text(text) + " is not a number (allowed: " + allowed + ")");
  }
  return x;
}

/// `text` as an integer by the rule above, refused (not wrapped or saturated) past the long range.
inline long parse_integer(const std::string& text, const std::string& allowed) {
  if (!is_integer_text(text)) throw InvalidValue("value " + shown_text(text) + " is not an integer (allowed: " + allowed + ")");
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  long x = 0;
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  }
  return x;
}

/// `text` as a seed by the rule above: digits only (no sign), below 2^64.
inline std::uint64_t parse_unsigned(const std::string& text, const std::string& allowed) {
  if (!is_digits_text(text)) {
    throw InvalidValue("value " + shown_text(text) + " is not a non-negative integer (allowed: " + allowed + ")");
  }
  std::uint64_t x = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  }
  return x;
}

/// A size "WxH" by the rule above, as (W, H); the caller checks their range. Throws InvalidValue
/// ("is not a size", or "is out of range" past 2^64) saying what is allowed.
inline std::pair<std::uint64_t, std::uint64_t> parse_size(const std::string& text, const std::string& allowed) {
  const std::size_t x = text.find('x');
  const std::string w = text.substr(0, x), h = x == std::string::npos ? "" : text.substr(x + 1);
  if (!is_digits_text(w) || !is_digits_text(h)) {
    throw InvalidValue("value " + shown_text(text) + " is not a size (allowed: " + allowed + ")");
  }
  try {
    return {parse_unsigned(w, allowed), parse_unsigned(h, allowed)};
  } catch (const InvalidValue&) {
    throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  }
}

/// A comma-separated list of numbers, each a real by the rule above and in `range`, at least
/// `min_count` of them, no number twice (a repeated sweep speed would only count its runs twice).
/// Throws InvalidValue. Not CLI11's vector options: a list must read the same from a scenario
/// string as from the command line, through the same number rule and with the same messages
/// (file, line, key); CLI11's delimiter splitting would only cover the command line.
inline std::vector<double> number_list(const std::string& text, const Range& range, std::size_t min_count = 1) {
  const std::string allowed = "at least " + std::to_string(min_count) + " different numbers in " + range.text() +
                              ", comma-separated";
  std::vector<double> out;
  std::size_t begin = 0;
  while (begin <= text.size() && !text.empty()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    if (item.empty() && end == text.size() && begin > 0) {
      throw InvalidValue("value " + shown_text(text) + " ends with a comma (allowed: " + allowed + ")");
    }
    const double x = parse_real(item, allowed);
    if (!range.contains(x)) throw InvalidValue("value " + shown_text(item) + " is not allowed (allowed: " + allowed + ")");
    if (std::find(out.begin(), out.end(), x) != out.end()) {
      throw InvalidValue("value " + shown_text(item) + " is repeated in " + shown_text(text) + " (allowed: " + allowed + ")");
    }
    out.push_back(x);
    begin = end + 1;
  }
  if (out.size() < min_count) {
    throw InvalidValue("value " + shown_text(text) + " has " + std::to_string(out.size()) + " numbers (allowed: " + allowed + ")");
  }
  return out;
}

/// number_list() for option --`option`: throws UsageError naming the option.
inline std::vector<double> parse_number_list(const std::string& text, const std::string& option, const Range& range,
                                             std::size_t min_count = 1) {
  try {
    return number_list(text, range, min_count);
  } catch (const InvalidValue& e) {
    throw UsageError("option --" + option + ": " + e.what());
  }
}

}  // namespace springs::app
