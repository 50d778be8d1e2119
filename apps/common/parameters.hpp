#pragma once
/// \file parameters.hpp
/// Parameters: one registry per app of every option with its unit, default and allowed range.
/// Values come from the defaults (the exercise's), then a scenario TOML file (--scenario), then
/// the command line, which overrides the file. Every value, from either source, goes through the
/// same checks before any output is written: numbers by the one rule of numbers.hpp (a
/// scenario's numbers read from the text written in the file), within the range (ranges are of
/// finite numbers: inf and nan are refused everywhere), text options non-empty and valid UTF-8,
/// lists without repeats, and a scenario value of the TOML type the option takes. A message
/// names the option (or the scenario file, line and key), the value and what is allowed, in the
/// same words for both sources. The whole set is written back into summary.json so that a run
/// can be repeated from its output.

#include "json.hpp"
#include "numbers.hpp"
#include "scenario.hpp"
#include "usage_error.hpp"

#include <springs/io/format.hpp>
#include <springs/io/units.hpp>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace springs::app {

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

/// Checks a text option's value; throws InvalidValue saying what is wrong and what is allowed.
using TextCheck = std::function<void(const std::string&)>;

class Parameters {
 public:
  /// `units`: the app's unit system, in which every option's unit (and the run's outputs, which
  /// take it from here) is written (springs/io/units.hpp).
  Parameters(std::string app_name, std::string description, io::UnitSystem units = io::UnitSystem::normalised)
      : app_(description), name_(std::move(app_name)), units_(units) {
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
    add_number<double>(name, target, unit, range, allowed, "a number",
                       [allowed](const std::string& t) { return parse_real(t, allowed); },
                       describe(help, unit, shown, allowed), "NUMBER");
  }

  /// An integer parameter (counts, sizes).
  void add(const std::string& name, long& target, const std::string& help, const std::string& unit, Range range) {
    const std::string allowed = range.text();
    add_number<long>(name, target, unit, range, allowed, "an integer",
                     [allowed](const std::string& t) { return parse_integer(t, allowed); },
                     describe(help, unit, std::to_string(target), allowed), "INTEGER");
  }

  /// A time step: a number in `range` or "auto". summary.json records the number actually used,
  /// with source "auto" when it was worked out.
  void add_time_step(const std::string& name, TimeStep& target, const std::string& help, const std::string& unit,
                     Range range) {
    const std::string allowed = range.text() + " or auto";
    add_number<TimeStep>(
        name, target, unit, range, allowed, "a number or auto",
        [allowed](const std::string& t) { return t == "auto" ? TimeStep{0.0, true} : TimeStep{parse_real(t, allowed), false}; },
        describe(help + "; auto = a safety fraction of the integrator's stability limit", unit,
                 target.automatic ? "auto" : io::format_number(target.value), allowed),
        "NUMBER|auto");
  }

  /// A number in `range` or "auto", whose meaning `auto_meaning` gives (e.g. a start position
  /// worked out from the scene). As for a time step, summary.json records the number the app
  /// worked out, with source "auto".
  void add_number_or_auto(const std::string& name, TimeStep& target, const std::string& help, const std::string& unit,
                          Range range, const std::string& auto_meaning) {
    const std::string allowed = range.text() + " or auto";
    add_number<TimeStep>(
        name, target, unit, range, allowed, "a number or auto",
        [allowed](const std::string& t) { return t == "auto" ? TimeStep{0.0, true} : TimeStep{parse_real(t, allowed), false}; },
        describe(help + "; auto = " + auto_meaning, unit, target.automatic ? "auto" : io::format_number(target.value),
                 allowed),
        "NUMBER|auto");
  }

  /// An integer in `range` or "auto" (a count the app can choose, e.g. --seeds), held in
  /// target.value; `auto_meaning` says what auto does.
  void add_integer_or_auto(const std::string& name, TimeStep& target, const std::string& help, const std::string& unit,
                           Range range, const std::string& auto_meaning) {
    const std::string allowed = range.text() + " or auto";
    add_number<TimeStep>(
        name, target, unit, range, allowed, "an integer or auto",
        [allowed](const std::string& t) {
          return t == "auto" ? TimeStep{0.0, true} : TimeStep{static_cast<double>(parse_integer(t, allowed)), false};
        },
        describe(help + "; auto = " + auto_meaning, unit,
                 target.automatic ? "auto" : std::to_string(static_cast<long>(target.value)), allowed),
        "INTEGER|auto");
  }

  /// The seed of every random choice the app makes.
  void add_seed(std::uint64_t& target) {
    add_number<std::uint64_t>("seed", target, "", Range::non_negative(), seed_range, "a non-negative integer",
                              [](const std::string& t) { return parse_unsigned(t, seed_range); },
                              describe("seed of the random generator (recorded in summary.json)", "",
                                       std::to_string(target), seed_range),
                              "INTEGER");
  }

  /// A choice among named values.
  void add(const std::string& name, std::string& target, const std::string& help, std::vector<std::string> choices) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    auto* opt = app_.add_option("--" + name, target, describe(help, "", target, "one of " + list));
    Entry e = make_entry(name, "", &target, list, "a text", opt);
    e.choices = std::move(choices);
    entries_.push_back(std::move(e));
  }

  /// A free text parameter (paths, lists): never empty, always valid UTF-8, and if `check` is
  /// given, accepted by it (it throws InvalidValue; the message gets the option or key prefixed).
  void add_text(const std::string& name, std::string& target, const std::string& help, TextCheck check = {}) {
    auto* opt = app_.add_option("--" + name, target, help + " (default " + target + ")");
    Entry e = make_entry(name, "", &target, "a non-empty text", "a text", opt);
    e.text_check = std::move(check);
    entries_.push_back(std::move(e));
  }

  /// A text parameter whose empty value (the default) means "not asked for", e.g. --video FILE;
  /// a given value is checked as by add_text.
  void add_optional_text(const std::string& name, std::string& target, const std::string& help,
                         TextCheck check = {}) {
    auto* opt = app_.add_option("--" + name, target, help + " (default: none)");
    Entry e = make_entry(name, "", &target, "a text", "a text", opt);
    e.text_check = std::move(check);
    e.may_be_empty = true;
    entries_.push_back(std::move(e));
  }

  /// An on/off switch: --name / --no-name.
  void add_flag(const std::string& name, bool& target, const std::string& help) {
    auto* opt = app_.add_flag("--" + name + ",!--no-" + name, target,
                              help + " (default " + (target ? "on" : "off") + ")");
    entries_.push_back(make_entry(name, "", &target, "true, false", "true or false", opt));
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
    const Scenario scenario(text, name);
    for (const auto& [k, node] : scenario.table()) apply_scenario_value(scenario, std::string(k.str()), node);
    check_all();
  }

  /// Where a parameter's value came from.
  Source source(const std::string& name) const { return find(name).source; }
  bool is_default(const std::string& name) const { return source(name) == Source::default_value; }

  const std::string& scenario_path() const { return scenario_path_; }
  io::UnitSystem units() const { return units_; }
  /// A unit in dimension words as this app writes it, for help texts written by hand.
  std::string unit(const std::string& words) const { return io::unit_label(words, units_); }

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
    std::string allowed;  ///< what is allowed, as a message says it: "(0, inf)", "a non-empty text"
    std::string kind;     ///< what the value must be: "a number", "an integer", "a text", ...
    /// A number's text (from the command line or as written in the scenario) to its value, by
    /// the number rule; throws InvalidValue. Empty for texts and flags.
    std::function<Value(const std::string&)> read;
    std::vector<std::string> choices;
    TextCheck text_check;
    CLI::Option* option = nullptr;
    Source source = Source::default_value;
    std::string where;  ///< "option --name" or "scenario FILE line N: key 'name'", for messages
    bool may_be_empty = false;  ///< a text whose empty value means "off" (add_optional_text)
  };

  static Entry make_entry(const std::string& name, const std::string& unit, Target target, const std::string& allowed,
                     const std::string& kind, CLI::Option* option) {
    Entry e;
    e.name = name;
    e.unit = unit;
    e.target = target;
    e.allowed = allowed;
    e.kind = kind;
    e.option = option;
    return e;
  }

  /// A number option: CLI11 hands over the text, `read` turns it into the value by the number
  /// rule (throwing InvalidValue; the message gets "option --name: " prefixed), and the scenario
  /// reads its values through the same `read`.
  template <class T>
  void add_number(const std::string& name, T& target, const std::string& unit, Range range, const std::string& allowed,
                  const std::string& kind, std::function<T(const std::string&)> read, const std::string& description,
                  const std::string& type) {
    const std::string flag = "--" + name;
    auto* opt = app_.add_option_function<std::string>(
        flag,
        [flag, read, &target](const std::string& text) {
          try {
            target = read(text);
          } catch (const InvalidValue& e) {
            throw UsageError("option " + flag + ": " + e.what());
          }
        },
        description);
    opt->type_name(type);
    Entry e = make_entry(name, unit, &target, allowed, kind, opt);
    e.range = range;
    e.read = [read](const std::string& text) { return Value(read(text)); };
    entries_.push_back(std::move(e));
  }

  std::string describe(const std::string& help, const std::string& unit, const std::string& shown,
                       const std::string& allowed) const {
    std::string text = help;
    if (!unit.empty()) text += " [" + io::unit_label(unit, units_) + "]";
    text += " (default " + shown + "; " + allowed + ")";
    return text;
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
      if (!e.range.contains(**d)) fail(io::format_number(**d), e.allowed);
    } else if (const auto* t = std::get_if<TimeStep*>(&e.target)) {
      if (!(*t)->automatic && !e.range.contains((*t)->value)) fail(io::format_number((*t)->value), e.allowed);
    } else if (const auto* l = std::get_if<long*>(&e.target)) {
      if (!e.range.contains(static_cast<double>(**l))) fail(std::to_string(**l), e.allowed);
    } else if (const auto* s = std::get_if<std::string*>(&e.target)) {
      if (!valid_utf8(**s)) fail(shown_text(**s), "valid UTF-8 text");
      if (!e.choices.empty()) {
        if (std::find(e.choices.begin(), e.choices.end(), **s) == e.choices.end()) fail(shown_text(**s), e.allowed);
      } else {
        if ((*s)->empty() && !e.may_be_empty) fail("''", e.allowed);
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

  /// The scenario's value `node` for entry `e`: a number read from the text written in the file
  /// (so by the same rule, and with the same message, as on the command line), a string, a
  /// boolean, or "auto" for a time step. A value of another TOML type is a UsageError naming
  /// the file, line and key (`where`), the value as written, its type and what is allowed.
  static Value scenario_value(const Entry& e, const Scenario& scenario, const std::string& name,
                              const toml::node& node, const std::string& where) {
    const bool is_time_step = std::holds_alternative<TimeStep*>(e.target);
    if (e.read && (node.is_number() || (is_time_step && node.is_string() && node.as_string()->get() == "auto"))) {
      try {
        return e.read(node.is_string() ? std::string("auto") : scenario.written(name, node));
      } catch (const InvalidValue& x) {
        throw UsageError(where + ": " + x.what());
      }
    }
    if (std::holds_alternative<std::string*>(e.target) && node.is_string()) return node.as_string()->get();
    if (std::holds_alternative<bool*>(e.target) && node.is_boolean()) return node.as_boolean()->get();
    throw UsageError(where + ": value " + shown_text(scenario.written(name, node)) + " (" + Scenario::type_name(node) +
                     ") is not " + e.kind + " (allowed: " + e.allowed + ")");
  }

  /// One key of the scenario: type-checked always, applied unless the command line set it.
  void apply_scenario_value(const Scenario& scenario, const std::string& name, const toml::node& node) {
    const std::string where = scenario.where(name, node);
    if (name == "description") {
      if (!node.is_string()) {
        throw UsageError(where + ": value " + shown_text(scenario.written(name, node)) + " (" +
                         Scenario::type_name(node) + ") is not a text (allowed: a text)");
      }
      return;
    }
    Entry* found = nullptr;
    for (auto& e : entries_) {
      if (key(e.name) == name) found = &e;
    }
    if (!found || found->name == "scenario") {
      std::string known = "description";
      for (const auto& e : entries_) known += ", " + key(e.name);
      throw UsageError(where + " is unknown (known keys: " + known + ")");
    }
    Entry& e = *found;
    const Value value = scenario_value(e, scenario, name, node, where);
    if (e.source == Source::command_line) return;  // the command line wins, once the key's value is right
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
  io::UnitSystem units_;
  std::string scenario_path_;
  std::vector<Entry> entries_;
};

}  // namespace springs::app
