#pragma once
/// \file parameters.hpp
/// Parameters: one registry per app of every option with its unit, default and allowed range.
/// Values come from the defaults (the exercise's), then a scenario TOML file (--scenario), then
/// the command line, which overrides the file. Every value is checked against its range before
/// any output is written; the whole set is written back into summary.json so that a run can be
/// repeated from its output.

#include <springs/io/format.hpp>
#include <springs/io/json.hpp>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace springs::app {

/// A usage error: bad option, scenario key or value. The message names the option or key, the
/// value and the allowed range; apps print it on one line and exit with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Allowed range of a number; `open_min`/`open_max` exclude the end point.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool open_min = false;
  bool open_max = false;

  static Range positive(double max = std::numeric_limits<double>::infinity()) { return {0.0, max, true, false}; }
  static Range non_negative(double max = std::numeric_limits<double>::infinity()) { return {0.0, max, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }

  bool contains(double x) const {
    if (std::isnan(x)) return false;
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

/// Parses a comma-separated list of numbers given to option --`option`, each in `range`, at least
/// `min_count` of them. Throws UsageError naming the option, the bad item and the range.
inline std::vector<double> parse_number_list(const std::string& text, const std::string& option, const Range& range,
                                             std::size_t min_count = 1) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !range.contains(x)) {
      throw UsageError("option --" + option + ": value '" + item + "' is not allowed (allowed: numbers in " +
                       range.text() + ", comma-separated)");
    }
    out.push_back(x);
  }
  if (out.size() < min_count) {
    throw UsageError("option --" + option + ": need at least " + std::to_string(min_count) + " numbers, got '" + text + "'");
  }
  return out;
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
    auto* opt = app_.add_option("--" + name, target, describe(help, unit, shown, range.text()));
    entries_.push_back(Entry{name, unit, &target, range, {}, opt});
  }

  /// An integer parameter (counts, sizes).
  void add(const std::string& name, long& target, const std::string& help, const std::string& unit, Range range) {
    auto* opt = app_.add_option("--" + name, target, describe(help, unit, std::to_string(target), range.text()));
    entries_.push_back(Entry{name, unit, &target, range, {}, opt});
  }

  /// A time step: a number in `range` or "auto". summary.json records the number actually used,
  /// with source "auto" when it was worked out.
  void add_time_step(const std::string& name, TimeStep& target, const std::string& help, const std::string& unit,
                     Range range) {
    const std::string where = "option --" + name;
    auto* opt = app_.add_option_function<std::string>(
        "--" + name, [&target, where](const std::string& text) { target = parse_time_step(text, where); },
        describe(help + "; auto = a safety fraction of the integrator's stability limit", unit,
                 io::format_number(target.value), range.text() + " or auto"));
    opt->type_name("NUMBER|auto");
    entries_.push_back(Entry{name, unit, &target, range, {}, opt});
  }

  /// The seed of every random choice the app makes.
  void add_seed(std::uint64_t& target) {
    auto* opt = app_.add_option("--seed", target,
                                describe("seed of the random generator (recorded in summary.json)", "", std::to_string(target), "[0, 2^64)"));
    entries_.push_back(Entry{"seed", "", &target, Range::non_negative(), {}, opt});
  }

  /// A choice among named values.
  void add(const std::string& name, std::string& target, const std::string& help, std::vector<std::string> choices) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    auto* opt = app_.add_option("--" + name, target, describe(help, "", target, "one of " + list));
    entries_.push_back(Entry{name, "", &target, {}, std::move(choices), opt});
  }

  /// A free text parameter (paths).
  void add_text(const std::string& name, std::string& target, const std::string& help) {
    auto* opt = app_.add_option("--" + name, target, help + " (default " + target + ")");
    entries_.push_back(Entry{name, "", &target, {}, {}, opt});
  }

  /// An on/off switch: --name / --no-name.
  void add_flag(const std::string& name, bool& target, const std::string& help) {
    auto* opt = app_.add_flag("--" + name + ",!--no-" + name, target,
                              help + " (default " + (target ? "on" : "off") + ")");
    entries_.push_back(Entry{name, "", &target, {}, {}, opt});
  }

  CLI::App& cli() { return app_; }

  /// Parses the command line and the scenario file. Returns true to go on; false when --help or
  /// --version was answered (exit 0). Throws UsageError for every invalid input.
  bool parse(int argc, char** argv) {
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
    for (auto& e : entries_) e.source = e.option->count() > 0 ? Source::command_line : Source::default_value;
    if (!scenario_path_.empty()) read_scenario(scenario_path_);
    for (const auto& e : entries_) check(e, e.source == Source::scenario ? "scenario key '" + key(e.name) + "'" : "option --" + e.name);
    return true;
  }

  /// Where a parameter's value came from.
  Source source(const std::string& name) const { return find(name).source; }
  bool is_default(const std::string& name) const { return source(name) == Source::default_value; }

  const std::string& scenario_path() const { return scenario_path_; }

  /// Re-checks a parameter after the app changed it (e.g. a part-dependent default).
  void recheck(const std::string& name) const { check(find(name), "option --" + name); }

  /// {"name": value, ...} and {"name": "default" | "scenario" | "command line", ...}.
  io::Json values_json() const {
    io::Json out = io::Json::object();
    for (const auto& e : entries_) {
      if (const auto* d = std::get_if<double*>(&e.target)) out[key(e.name)] = **d;
      else if (const auto* l = std::get_if<long*>(&e.target)) out[key(e.name)] = **l;
      else if (const auto* u = std::get_if<std::uint64_t*>(&e.target)) out[key(e.name)] = std::to_string(**u);
      else if (const auto* s = std::get_if<std::string*>(&e.target)) out[key(e.name)] = **s;
      else if (const auto* b = std::get_if<bool*>(&e.target)) out[key(e.name)] = **b;
      else if (const auto* t = std::get_if<TimeStep*>(&e.target)) out[key(e.name)] = (*t)->value;
    }
    return out;
  }
  io::Json sources_json() const {
    io::Json out = io::Json::object();
    for (const auto& e : entries_) {
      const auto* t = std::get_if<TimeStep*>(&e.target);
      out[key(e.name)] = t && (*t)->automatic ? "auto" : source_name(e.source);
    }
    return out;
  }

 private:
  using Target = std::variant<double*, long*, std::uint64_t*, std::string*, bool*, TimeStep*>;
  struct Entry {
    std::string name;
    std::string unit;
    Target target;
    Range range;
    std::vector<std::string> choices;
    CLI::Option* option = nullptr;
    Source source = Source::default_value;
  };

  static std::string describe(const std::string& help, const std::string& unit, const std::string& shown,
                              const std::string& allowed) {
    std::string text = help;
    if (!unit.empty()) text += " [" + unit + "]";
    text += " (default " + shown + "; " + allowed + ")";
    return text;
  }

  /// "auto" or a number (the whole text), for --dt and the scenario's dt.
  static TimeStep parse_time_step(const std::string& text, const std::string& where) {
    if (text == "auto") return TimeStep{0.0, true};
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') {
      throw UsageError(where + ": value '" + text + "' is not allowed (allowed: a number or auto)");
    }
    return TimeStep{x, false};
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

  void check(const Entry& e, const std::string& where) const {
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
      if (!e.choices.empty()) {
        bool ok = false;
        std::string list;
        for (const auto& c : e.choices) {
          ok = ok || c == **s;
          list += (list.empty() ? "" : ", ") + c;
        }
        if (!ok) fail("'" + **s + "'", list);
      }
    }
  }

  void read_scenario(const std::string& path) {
    toml::table table;
    try {
      table = toml::parse_file(path);
    } catch (const toml::parse_error& err) {
      std::ostringstream msg;
      msg << "scenario " << path << " line " << err.source().begin.line << ": " << err.description();
      throw UsageError(msg.str());
    }
    for (const auto& [k, node] : table) {
      const std::string name(k.str());
      const auto line = node.source().begin.line;
      const std::string where = "scenario " + path + " line " + std::to_string(line) + ": key '" + name + "'";
      if (name == "description") {
        if (!node.is_string()) throw UsageError(where + " must be a string");
        continue;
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
      if (entry->source == Source::command_line) continue;  // the command line wins
      Entry& e = *entry;
      if (auto* d = std::get_if<double*>(&e.target)) {
        if (!node.is_number()) throw UsageError(where + " must be a number");
        **d = node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get();
      } else if (auto* l = std::get_if<long*>(&e.target)) {
        if (!node.is_integer()) throw UsageError(where + " must be an integer");
        **l = static_cast<long>(node.as_integer()->get());
      } else if (auto* u = std::get_if<std::uint64_t*>(&e.target)) {
        if (!node.is_integer() || node.as_integer()->get() < 0) throw UsageError(where + " must be a non-negative integer");
        **u = static_cast<std::uint64_t>(node.as_integer()->get());
      } else if (auto* s = std::get_if<std::string*>(&e.target)) {
        if (!node.is_string()) throw UsageError(where + " must be a string");
        **s = node.as_string()->get();
      } else if (auto* b = std::get_if<bool*>(&e.target)) {
        if (!node.is_boolean()) throw UsageError(where + " must be true or false");
        **b = node.as_boolean()->get();
      } else if (auto* t = std::get_if<TimeStep*>(&e.target)) {
        if (node.is_string() && node.as_string()->get() == "auto") {
          **t = TimeStep{0.0, true};
        } else if (node.is_number()) {
          **t = TimeStep{node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get(), false};
        } else {
          throw UsageError(where + " must be a number or \"auto\"");
        }
      }
      e.source = Source::scenario;
      check(e, "scenario " + path + " line " + std::to_string(line) + ": key '" + name + "'");
    }
  }

  CLI::App app_;
  std::string name_;
  std::string scenario_path_;
  std::vector<Entry> entries_;
};

}  // namespace springs::app
