#pragma once
/// \file parameters.hpp
/// Parameters: one registry per app of every option with its unit, default and allowed range.
/// Values come from the defaults (the exercise's), then a scenario TOML file (--scenario), then
/// the command line, which overrides the file. Every value, from either source, goes through the
/// same checks before any output is written: the whole text must be a number (an integer for
/// counts, a non-negative integer below 2^64 for seeds; no empty strings), within the range
/// (ranges are of finite numbers: inf and nan are refused everywhere), text options non-empty
/// and valid UTF-8, lists without repeats. A message names the option (or the scenario file, line
/// and key), the value and the allowed range. The whole set is written back into summary.json so
/// that a run can be repeated from its output.

#include "json.hpp"

#include <springs/io/format.hpp>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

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

/// The whole of `text` as a double (no empty text, no surrounding blanks); range not checked.
/// Throws InvalidValue saying what is allowed.
inline double parse_real(const std::string& text, const std::string& allowed) {
  char* end = nullptr;
  errno = 0;
  const double x = text.empty() || std::isspace(static_cast<unsigned char>(text[0])) ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || std::isspace(static_cast<unsigned char>(text[0]))) {
    throw InvalidValue("value " + shown_text(text) + " is not a number (allowed: " + allowed + ")");
  }
  if (errno == ERANGE && std::isfinite(x) && x != 0.0) errno = 0;  // a subnormal result is still the number
  if (errno == ERANGE) throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  return x;
}

/// The whole of `text` as a signed integer, refused (not wrapped or saturated) past the long range.
inline long parse_integer(const std::string& text, const std::string& allowed) {
  char* end = nullptr;
  errno = 0;
  const bool blank = text.empty() || std::isspace(static_cast<unsigned char>(text[0]));
  const long long x = blank ? 0 : std::strtoll(text.c_str(), &end, 10);
  if (blank || end == nullptr || *end != '\0') {
    throw InvalidValue("value " + shown_text(text) + " is not an integer (allowed: " + allowed + ")");
  }
  if (errno == ERANGE || x < std::numeric_limits<long>::min() || x > std::numeric_limits<long>::max()) {
    throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  }
  return static_cast<long>(x);
}

/// The whole of `text` as an unsigned 64-bit integer: digits only (no sign), below 2^64.
inline std::uint64_t parse_unsigned(const std::string& text, const std::string& allowed) {
  const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) throw InvalidValue("value " + shown_text(text) + " is not a non-negative integer (allowed: " + allowed + ")");
  errno = 0;
  const unsigned long long x = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) throw InvalidValue("value " + shown_text(text) + " is out of range (allowed: " + allowed + ")");
  return static_cast<std::uint64_t>(x);
}

/// A comma-separated list of numbers, each in `range`, at least `min_count` of them, no number
/// twice (a repeated sweep speed would only count its runs twice). Throws InvalidValue.
/// Not CLI11's vector options: a list must read the same from a scenario string as from the
/// command line, through the same strict number parser and with the same messages (file, line,
/// key); CLI11's delimiter splitting would only cover the command line.
inline std::vector<double> number_list(const std::string& text, const Range& range, std::size_t min_count = 1) {
  const std::string allowed = "at least " + std::to_string(min_count) + " different numbers in " + range.text() +
                              ", comma-separated";
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const double x = parse_real(item, allowed);
    if (!range.contains(x)) throw InvalidValue("value " + shown_text(item) + " is not allowed (allowed: " + allowed + ")");
    if (std::find(out.begin(), out.end(), x) != out.end()) {
      throw InvalidValue("value " + shown_text(item) + " is repeated in " + shown_text(text) + " (allowed: " + allowed + ")");
    }
    out.push_back(x);
  }
  if (!text.empty() && text.back() == ',') throw InvalidValue("value " + shown_text(text) + " ends with a comma (allowed: " + allowed + ")");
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

/// A time step that may be given as a number or as "auto" (a safety fraction of the stability
/// limit, worked out by the app from the scene and the integrator; see time_step.hpp).
struct TimeStep {
  double value = 0.0;      ///< the step [time]; with automatic, set by the app before any output
  bool automatic = false;  ///< "auto" was asked for
};

enum class Source { default_value, scenario, command_line };

inline const char* source_name(Source s) {
  switch (s) {
    case Source::default_value: return "default";
    case Source::scenario: return "scenario";
    case Source::command_line: return "command line";
  }
  return "?";
}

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

/// Checks a text option's value; throws InvalidValue saying what is wrong and what is allowed.
using TextCheck = std::function<void(const std::string&)>;

class Parameters {
 public:
  Parameters(std::string app_name, std::string description) : app_(description), name_(std::move(app_name)) {
    app_.name(name_);
    app_.set_version_flag("--version", std::string(name_ + " (springs) ") + SPRINGS_APP_VERSION);
    app_.add_option("--scenario", scenario_path_, "TOML file with parameter values; command-line options override it");
    app_.get_formatter()->column_width(34);
  }

  /// A real-valued parameter with unit and allowed range. `default_text` replaces the default
  /// shown in --help when the default depends on other options.
  void add(const std::string& name, double& target, const std::string& help, const std::string& unit, Range range,
           const std::string& default_text = "") {
    const std::string shown = default_text.empty() ? io::format_number(target) : default_text;
    const std::string allowed = range.text();
    auto* opt = add_parsed("--" + name, [&target, allowed](const std::string& t) { target = parse_real(t, allowed); },
                           describe(help, unit, shown, allowed), "NUMBER");
    entries_.push_back(Entry{name, unit, &target, range, {}, {}, opt, {}, {}});
  }

  /// An integer parameter (counts, sizes).
  void add(const std::string& name, long& target, const std::string& help, const std::string& unit, Range range) {
    const std::string allowed = range.text();
    auto* opt = add_parsed("--" + name, [&target, allowed](const std::string& t) { target = parse_integer(t, allowed); },
                           describe(help, unit, std::to_string(target), allowed), "INTEGER");
    entries_.push_back(Entry{name, unit, &target, range, {}, {}, opt, {}, {}});
  }

  /// A time step: a number in `range` or "auto". summary.json records the number actually used,
  /// with source "auto" when it was worked out.
  void add_time_step(const std::string& name, TimeStep& target, const std::string& help, const std::string& unit,
                     Range range) {
    const std::string allowed = range.text() + " or auto";
    auto* opt = add_parsed(
        "--" + name, [&target, allowed](const std::string& t) { target = parse_time_step(t, allowed); },
        describe(help + "; auto = a safety fraction of the integrator's stability limit", unit,
                 io::format_number(target.value), allowed),
        "NUMBER|auto");
    entries_.push_back(Entry{name, unit, &target, range, {}, {}, opt, {}, {}});
  }

  /// The seed of every random choice the app makes.
  void add_seed(std::uint64_t& target) {
    auto* opt = add_parsed("--seed", [&target](const std::string& t) { target = parse_unsigned(t, seed_range); },
                           describe("seed of the random generator (recorded in summary.json)", "", std::to_string(target),
                                    seed_range),
                           "INTEGER");
    entries_.push_back(Entry{"seed", "", &target, Range::non_negative(), {}, {}, opt, {}, {}});
  }

  /// A choice among named values.
  void add(const std::string& name, std::string& target, const std::string& help, std::vector<std::string> choices) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    auto* opt = app_.add_option("--" + name, target, describe(help, "", target, "one of " + list));
    entries_.push_back(Entry{name, "", &target, {}, std::move(choices), {}, opt, {}, {}});
  }

  /// A free text parameter (paths, lists): never empty, always valid UTF-8, and if `check` is
  /// given, accepted by it (it throws InvalidValue; the message gets the option or key prefixed).
  void add_text(const std::string& name, std::string& target, const std::string& help, TextCheck check = {}) {
    auto* opt = app_.add_option("--" + name, target, help + " (default " + target + ")");
    entries_.push_back(Entry{name, "", &target, {}, {}, std::move(check), opt, {}, {}});
  }

  /// A text parameter whose empty value (the default) means "not asked for", e.g. --video FILE;
  /// a given value is checked as by add_text.
  void add_optional_text(const std::string& name, std::string& target, const std::string& help,
                         TextCheck check = {}) {
    auto* opt = app_.add_option("--" + name, target, help + " (default: none)");
    entries_.push_back(Entry{name, "", &target, {}, {}, std::move(check), opt, {}, {}, true});
  }

  /// An on/off switch: --name / --no-name.
  void add_flag(const std::string& name, bool& target, const std::string& help) {
    auto* opt = app_.add_flag("--" + name + ",!--no-" + name, target,
                              help + " (default " + (target ? "on" : "off") + ")");
    entries_.push_back(Entry{name, "", &target, {}, {}, {}, opt, {}, {}});
  }

  CLI::App& cli() { return app_; }

  /// Parses the command line and the scenario file. Returns true to go on; false when --help or
  /// --version was answered (exit 0). Throws UsageError for every invalid input.
  bool parse(int argc, const char* const* argv) {
    try {
      app_.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::cout << app_.help();
      return false;
    } catch (const CLI::CallForAllHelp&) {
      std::cout << app_.help("", CLI::AppFormatMode::All);
      return false;
    } catch (const CLI::CallForVersion&) {
      std::cout << app_.version() << "\n";
      return false;
    } catch (const CLI::ParseError& e) {
      throw UsageError(e.what());
    }
    for (auto& e : entries_) {
      e.source = e.option->count() > 0 ? Source::command_line : Source::default_value;
      e.where = "option --" + e.name;
    }
    if (app_.get_option("--scenario")->count() > 0) {
      if (!valid_utf8(scenario_path_) || scenario_path_.empty()) {
        throw UsageError("option --scenario: value " + shown_text(scenario_path_) + " is not allowed (allowed: a path, valid UTF-8)");
      }
      load_scenario_text(read_scenario_file(scenario_path_), scenario_path_);
    }
    check_all();
    return true;
  }

  /// Applies the TOML `text` of scenario file `name` (the part of parse() after reading the file;
  /// the fuzz target calls it directly) and checks every value. Throws UsageError naming the
  /// file, the line and the key.
  void load_scenario_text(const std::string& text, const std::string& name) {
    check_scenario_depth(text, name);
    toml::table table;
    try {
      table = toml::parse(text, name);
    } catch (const toml::parse_error& err) {
      std::ostringstream msg;
      msg << "scenario " << name << " line " << err.source().begin.line << ": " << err.description();
      throw UsageError(msg.str());
    }
    for (const auto& [k, node] : table) apply_scenario_value(std::string(k.str()), node, name);
    check_all();
  }

  /// Where a parameter's value came from.
  Source source(const std::string& name) const { return find(name).source; }
  bool is_default(const std::string& name) const { return source(name) == Source::default_value; }

  const std::string& scenario_path() const { return scenario_path_; }

  /// Re-checks a parameter after the app changed it (e.g. a part-dependent default).
  void recheck(const std::string& name) const { check(find(name)); }

  /// {"name": value, ...} and {"name": "default" | "scenario" | "command line", ...}. Integers
  /// (counts, seeds) are JSON integers.
  Json values_json() const {
    Json out = Json::object();
    for (const auto& e : entries_) {
      if (const auto* d = std::get_if<double*>(&e.target)) out[key(e.name)] = **d;
      else if (const auto* l = std::get_if<long*>(&e.target)) out[key(e.name)] = **l;
      else if (const auto* u = std::get_if<std::uint64_t*>(&e.target)) out[key(e.name)] = **u;
      else if (const auto* s = std::get_if<std::string*>(&e.target)) out[key(e.name)] = **s;
      else if (const auto* b = std::get_if<bool*>(&e.target)) out[key(e.name)] = **b;
      else if (const auto* t = std::get_if<TimeStep*>(&e.target)) out[key(e.name)] = (*t)->value;
    }
    return out;
  }
  Json sources_json() const {
    Json out = Json::object();
    for (const auto& e : entries_) {
      const auto* t = std::get_if<TimeStep*>(&e.target);
      out[key(e.name)] = t && (*t)->automatic ? "auto" : source_name(e.source);
    }
    return out;
  }

 private:
  static constexpr const char* seed_range = "[0, 2^64)";
  using Target = std::variant<double*, long*, std::uint64_t*, std::string*, bool*, TimeStep*>;
  using Value = std::variant<double, long, std::uint64_t, std::string, bool, TimeStep>;
  struct Entry {
    std::string name;
    std::string unit;
    Target target;
    Range range;
    std::vector<std::string> choices;
    TextCheck text_check;
    CLI::Option* option = nullptr;
    Source source = Source::default_value;
    std::string where;  ///< "option --name" or "scenario FILE line N: key 'name'", for messages
    bool may_be_empty = false;  ///< a text whose empty value means "off" (add_optional_text)
  };

  /// An option whose text `parse` converts (throwing InvalidValue), so that every number goes
  /// through the same strict parser: the message gets "option --name: " prefixed.
  CLI::Option* add_parsed(const std::string& flag, std::function<void(const std::string&)> parse,
                          const std::string& description, const std::string& type) {
    auto* opt = app_.add_option_function<std::string>(
        flag,
        [flag, parse = std::move(parse)](const std::string& text) {
          try {
            parse(text);
          } catch (const InvalidValue& e) {
            throw UsageError("option " + flag + ": " + e.what());
          }
        },
        description);
    opt->type_name(type);
    return opt;
  }

  static std::string describe(const std::string& help, const std::string& unit, const std::string& shown,
                              const std::string& allowed) {
    std::string text = help;
    if (!unit.empty()) text += " [" + unit + "]";
    text += " (default " + shown + "; " + allowed + ")";
    return text;
  }

  /// "auto" or a number (the whole text), for --dt and the scenario's dt.
  static TimeStep parse_time_step(const std::string& text, const std::string& allowed) {
    if (text == "auto") return TimeStep{0.0, true};
    return TimeStep{parse_real(text, allowed), false};
  }

  /// Scenario keys use underscores where options use dashes: --t-end is t_end.
  static std::string key(std::string name) {
    for (char& c : name) c = c == '-' ? '_' : c;
    return name;
  }

  const Entry& find(const std::string& name) const {
    for (const auto& e : entries_) {
      if (e.name == name) return e;
    }
    throw std::logic_error("no parameter named " + name);
  }

  void check_all() const {
    for (const auto& e : entries_) check(e);
  }

  /// Checks an entry's current value against its rule; throws UsageError prefixed with e.where.
  void check(const Entry& e) const {
    const std::string& where = e.where.empty() ? "option --" + e.name : e.where;
    auto fail = [&](const std::string& value, const std::string& allowed) {
      throw UsageError(where + ": value " + value + " is not allowed (allowed: " + allowed + ")");
    };
    if (const auto* d = std::get_if<double*>(&e.target)) {
      if (!e.range.contains(**d)) fail(io::format_number(**d), e.range.text());
    } else if (const auto* t = std::get_if<TimeStep*>(&e.target)) {
      if (!(*t)->automatic && !e.range.contains((*t)->value)) fail(io::format_number((*t)->value), e.range.text() + " or auto");
    } else if (const auto* l = std::get_if<long*>(&e.target)) {
      if (!e.range.contains(static_cast<double>(**l))) fail(std::to_string(**l), e.range.text());
    } else if (const auto* s = std::get_if<std::string*>(&e.target)) {
      if (!valid_utf8(**s)) fail(shown_text(**s), "valid UTF-8 text");
      if (!e.choices.empty()) {
        bool ok = false;
        std::string list;
        for (const auto& c : e.choices) {
          ok = ok || c == **s;
          list += (list.empty() ? "" : ", ") + c;
        }
        if (!ok) fail(shown_text(**s), list);
      } else {
        if ((*s)->empty() && !e.may_be_empty) fail("''", "a non-empty text");
        if (e.text_check && !(*s)->empty()) {
          try {
            e.text_check(**s);
          } catch (const InvalidValue& x) {
            throw UsageError(where + ": " + x.what());
          }
        }
      }
    }
  }

  /// The scenario's value for entry `e` converted to its type, or an InvalidValue-free
  /// UsageError (prefixed with `where`) for a value of the wrong type.
  static Value scenario_value(const Entry& e, const toml::node& node, const std::string& where) {
    if (std::holds_alternative<double*>(e.target)) {
      if (!node.is_number()) throw UsageError(where + " must be a number");
      return node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get();
    }
    if (std::holds_alternative<long*>(e.target)) {
      if (!node.is_integer()) throw UsageError(where + " must be an integer");
      const std::int64_t v = node.as_integer()->get();
      if (v < std::numeric_limits<long>::min() || v > std::numeric_limits<long>::max()) {
        throw UsageError(where + ": value " + std::to_string(v) + " is out of range (allowed: " + e.range.text() + ")");
      }
      return static_cast<long>(v);
    }
    if (std::holds_alternative<std::uint64_t*>(e.target)) {
      if (!node.is_integer() || node.as_integer()->get() < 0) {
        throw UsageError(where + " must be a non-negative integer (allowed: " + std::string(seed_range) +
                         "; TOML integers end at 2^63 - 1)");
      }
      return static_cast<std::uint64_t>(node.as_integer()->get());
    }
    if (std::holds_alternative<std::string*>(e.target)) {
      if (!node.is_string()) throw UsageError(where + " must be a string");
      return node.as_string()->get();
    }
    if (std::holds_alternative<bool*>(e.target)) {
      if (!node.is_boolean()) throw UsageError(where + " must be true or false");
      return node.as_boolean()->get();
    }
    if (node.is_string() && node.as_string()->get() == "auto") return TimeStep{0.0, true};
    if (!node.is_number()) throw UsageError(where + " must be a number or \"auto\"");
    return TimeStep{node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get(),
                    false};
  }

  /// One key of the scenario: type-checked always, applied unless the command line set it.
  void apply_scenario_value(const std::string& name, const toml::node& node, const std::string& file) {
    const std::string where = "scenario " + file + " line " + std::to_string(node.source().begin.line) + ": key " +
                              shown_text(name);
    if (name == "description") {
      if (!node.is_string()) throw UsageError(where + " must be a string");
      return;
    }
    Entry* entry = nullptr;
    for (auto& e : entries_) {
      if (key(e.name) == name) entry = &e;
    }
    if (!entry || entry->name == "scenario") {
      std::string known = "description";
      for (const auto& e : entries_) known += ", " + key(e.name);
      throw UsageError(where + " is unknown (known keys: " + known + ")");
    }
    Entry& e = *entry;
    const Value value = scenario_value(e, node, where);
    if (e.source == Source::command_line) return;  // the command line wins, once the key's type is right
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          *target = std::get<T>(value);
        },
        e.target);
    e.source = Source::scenario;
    e.where = where;
    check(e);
  }

  CLI::App app_;
  std::string name_;
  std::string scenario_path_;
  std::vector<Entry> entries_;
};

}  // namespace springs::app
