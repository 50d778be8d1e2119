#pragma once
/// \file usage_error.hpp
/// The errors of bad input (UsageError, InvalidValue) and how a value given appears in their
/// messages.

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace springs::app {

/// A usage error: bad option, scenario key or value. The message names the option or key, the
/// value and the allowed range; apps print it on one line and exit with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value that breaks its rule, said without where it came from ("value '' is not a number
/// (allowed: ...)"): Parameters prefixes the option, or the scenario file, line and key.
class InvalidValue : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// True if `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
inline bool valid_utf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = s[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) { len = 3; lo = c == 0xE0 ? 0xA0 : 0x80; hi = c == 0xED ? 0x9F : 0xBF; }
    else if (c >= 0xF0 && c <= 0xF4) { len = 4; lo = c == 0xF0 ? 0x90 : 0x80; hi = c == 0xF4 ? 0x8F : 0xBF; }
    else return false;
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned b = s[i + k];
      if (b < (k == 1 ? lo : 0x80u) || b > (k == 1 ? hi : 0xBFu)) return false;
    }
    i += len;
  }
  return true;
}

/// The text as it appears in a message: quoted, and with bytes that are not printable ASCII
/// written as \xNN (so a message is always one line of valid UTF-8).
inline std::string shown_text(const std::string& text) {
  std::string out = "'";
  for (unsigned char c : text.substr(0, 200)) {
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (text.size() > 200) out += "...";
  return out + "'";
}

}  // namespace springs::app
