#pragma once
/// \file format.hpp
/// Number formatting for the CSV and JSON writers: the shortest text that reads back as the
/// same double (std::to_chars), so outputs are exact and byte-identical for identical runs; and
/// numbers rounded to a few significant digits for messages.

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace springs::io {

/// Appends the shortest round-trip decimal form of x; "nan", "inf", "-inf" for non-finite x.
inline void append_number(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, result.ptr);
}

inline std::string format_number(double x) {
  std::string s;
  append_number(s, x);
  return s;
}

/// x to `digits` significant digits (general notation, std::to_chars: no locale), for messages.
inline std::string format_number(double x, int digits) {
  if (!std::isfinite(x)) return format_number(x);
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::general, digits);
  return std::string(buffer, result.ptr);
}

}  // namespace springs::io
