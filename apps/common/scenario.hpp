#pragma once
/// \file scenario.hpp
/// Scenario: a scenario file (--scenario FILE, TOML) read and parsed, with what the messages about
/// its values need: the file, the line, the key, and each value as it is written in the file
/// (numbers are read from that text by the number rule of numbers.hpp).

#include "usage_error.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace springs::app {

/// Scenario files are small: larger ones, and deeper nesting than this, are refused before the
/// TOML parser sees them (a 40000-deep dotted header once overflowed its stack).
constexpr std::size_t scenario_max_bytes = 1 << 20;
constexpr int scenario_max_depth = 32;  ///< nesting of [ and {, and dotted parts of one key

/// Refuses `text` (scenario file `name`) if brackets or braces nest deeper than
/// scenario_max_depth, or a key or table header has more dotted parts, naming the line. A scan of
/// the characters outside strings and comments: no recursion, linear in the text.
inline void check_scenario_depth(const std::string& text, const std::string& name) {
  enum class In { code, basic, literal, ml_basic, ml_literal, comment } in = In::code;
  int depth = 0, dots = 0;
  long line = 1;
  bool in_value = false;  // past the '=' of a key on this logical line
  auto fail = [&](const std::string& what) {
    throw UsageError("scenario " + name + " line " + std::to_string(line) + ": " + what + " (allowed: at most " +
                     std::to_string(scenario_max_depth) + ")");
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool triple_quote = i + 2 < text.size() && text[i + 1] == c && text[i + 2] == c;
    if (c == '\n') {
      ++line;
      if (in == In::comment) in = In::code;
      if (in == In::code && depth == 0) in_value = false;
      dots = 0;
      continue;
    }
    switch (in) {
      case In::comment: break;
      case In::basic:
        if (c == '\\') ++i;
        else if (c == '"') in = In::code;
        break;
      case In::literal:
        if (c == '\'') in = In::code;
        break;
      case In::ml_basic:
        if (c == '\\') ++i;
        else if (c == '"' && triple_quote) { in = In::code; i += 2; }
        break;
      case In::ml_literal:
        if (c == '\'' && triple_quote) { in = In::code; i += 2; }
        break;
      case In::code:
        if (c == '#') in = In::comment;
        else if (c == '"') { in = triple_quote ? In::ml_basic : In::basic; if (triple_quote) i += 2; }
        else if (c == '\'') { in = triple_quote ? In::ml_literal : In::literal; if (triple_quote) i += 2; }
        else if (c == '[' || c == '{') { if (++depth > scenario_max_depth) fail("arrays or tables nested too deep"); }
        else if (c == ']' || c == '}') { depth = std::max(0, depth - 1); }
        else if (c == '=') in_value = true;
        else if (c == '.' && !in_value) { if (++dots >= scenario_max_depth) fail("a key with too many dotted parts"); }
        break;
    }
  }
}

/// The text of scenario file `path`; a missing, unreadable or special file (a directory, a FIFO)
/// or one larger than scenario_max_bytes is a UsageError naming the file and the reason.
inline std::string read_scenario_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw UsageError("option --scenario: cannot read " + shown_text(path) + ": " + (ec ? ec.message() : "No such file or directory"));
  }
  if (std::filesystem::is_directory(status)) throw UsageError("option --scenario: " + shown_text(path) + " is a directory, not a file");
  if (!std::filesystem::is_regular_file(status)) {
    throw UsageError("option --scenario: " + shown_text(path) + " is not a regular file (a FIFO, socket or device)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > scenario_max_bytes) {
    throw UsageError("option --scenario: " + shown_text(path) + " has " + std::to_string(size) + " bytes (allowed: at most " +
                     std::to_string(scenario_max_bytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("option --scenario: cannot read " + shown_text(path) + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw UsageError("option --scenario: cannot read " + shown_text(path) + ": " + std::strerror(errno));
  return text.str();
}

/// The TOML text of scenario file `name`, parsed (after check_scenario_depth); a syntax error is
/// a UsageError naming the file and the line.
class Scenario {
 public:
  Scenario(const std::string& text, const std::string& name) : text_(text), name_(name) {
    check_scenario_depth(text_, name_);
    try {
      table_ = toml::parse(text_, name_);
    } catch (const toml::parse_error& err) {
      std::ostringstream msg;
      msg << "scenario " << name_ << " line " << err.source().begin.line << ": " << err.description();
      throw UsageError(msg.str());
    }
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text_.size(); ++i) {
      if (text_[i] == '\n') line_starts_.push_back(i + 1);
    }
  }

  const toml::table& table() const { return table_; }

  /// "scenario FILE line N: key 'KEY'", the start of every message about the value of `key`.
  std::string where(const std::string& key, const toml::node& node) const {
    return "scenario " + name_ + " line " + std::to_string(node.source().begin.line) + ": key " + shown_text(key);
  }

  /// The value of `key` as written in the file: its text from where it begins to where it ends
  /// (up to the end of its first line, then "..."); "[KEY]" for a table given by a header or by
  /// dotted keys.
  std::string written(const std::string& key, const toml::node& node) const {
    if (const toml::table* t = node.as_table(); t && !t->is_inline()) return "[" + key + "]";
    const toml::source_region& r = node.source();
    const std::size_t begin = offset(r.begin.line, r.begin.column);
    const std::size_t line_end = std::min(text_.find('\n', begin), text_.size());
    if (r.end.line != r.begin.line) {
      const bool cr = line_end > begin && text_[line_end - 1] == '\r';  // a CRLF line
      return text_.substr(begin, line_end - begin - (cr ? 1 : 0)) + "...";
    }
    return text_.substr(begin, std::min(offset(r.end.line, r.end.column), line_end) - begin);
  }

  /// "a string", "an integer", ...: the TOML type of `node`, for messages.
  static std::string type_name(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date: return "a date";
      case toml::node_type::time: return "a time";
      case toml::node_type::date_time: return "a date-time";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      case toml::node_type::none: break;
    }
    return "nothing";
  }

 private:
  /// The byte offset of (line, column), both from 1, the column counted in code points (as the
  /// TOML parser counts them).
  std::size_t offset(std::size_t line, std::size_t column) const {
    std::size_t i = line >= 1 && line <= line_starts_.size() ? line_starts_[line - 1] : text_.size();
    for (std::size_t c = 1; c < column && i < text_.size(); ++c) {
      ++i;
      while (i < text_.size() && (static_cast<unsigned char>(text_[i]) & 0xC0) == 0x80) ++i;  // continuation bytes
    }
    return i;
  }

  std::string text_;
  std::string name_;
  toml::table table_;
  std::vector<std::size_t> line_starts_;
};

}  // namespace springs::app
