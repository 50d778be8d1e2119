// Scenario values (apps/common/parameters.hpp, scenario.hpp): every TOML type given for every kind
// of parameter, and the message naming the file, the line, the key, the value as written and
// what is allowed, in the words of the command line's refusal.
#include "common/parameters.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

using namespace springs::app;

namespace {

/// One parameter of each kind.
struct Options {
  double mass = 1.0;
  long rows = 4;
  std::uint64_t seed = 1;
  TimeStep dt{0.01, false};
  std::string integrator = "leapfrog";
  std::string out = "out";
  std::string speeds = "3,5";
  bool force = false;
  Parameters parameters{"test", "scenario values"};

  Options() {
    parameters.add("mass", mass, "mass", "mass", Range::positive());
    parameters.add("rows", rows, "rows", "particles", Range::closed(1, 1000));
    parameters.add_seed(seed);
    parameters.add_time_step("dt", dt, "time step", "time", Range::positive(1));
    parameters.add("integrator", integrator, "integrator", {"leapfrog", "euler"});
    parameters.add_text("out", out, "output folder");
    parameters.add_text("speeds", speeds, "speeds", [](const std::string& t) { number_list(t, Range::positive(), 2); });
    parameters.add_flag("force", force, "force");
  }
};

/// The message of loading `toml` as scenario file s.toml, or "accepted".
std::string scenario_message(const std::string& toml) {
  Options o;
  try {
    o.parameters.load_scenario_text(toml, "s.toml");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "accepted";
}

/// The message of the command line `--option text`, or "accepted".
std::string command_line_message(const std::string& option, const std::string& text) {
  Options o;
  const std::string flag = "--" + option;
  const char* argv[] = {"test", flag.c_str(), text.c_str()};
  try {
    o.parameters.parse(3, argv);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("scenario: a value of the wrong TOML type names file, line, key, value and what is allowed",
          "[parameters][scenario]") {
  const std::string rows = "scenario s.toml line 2: key 'rows': value ";
  const std::string integer = " is not an integer (allowed: [1, 1000])";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"rows = \"4\"", rows + "'\"4\"' (a string)" + integer},
      {"rows = 'x y'", rows + "''x y'' (a string)" + integer},
      {"rows = \"\xC3\xA9\"", rows + "'\"\\xC3\\xA9\"' (a string)" + integer},
      {"rows = true", rows + "'true' (a boolean)" + integer},
      {"rows = [1, 2]", rows + "'[1, 2]' (an array)" + integer},
      {"rows = [\n1,\n2]", rows + "'[...' (an array)" + integer},
      {"rows = {a = 1}", rows + "'{a = 1}' (a table)" + integer},
      {"[rows]\na = 1", rows + "'[rows]' (a table)" + integer},
      {"rows.a = 1", rows + "'[rows]' (a table)" + integer},
      {"[[rows]]", rows + "'[[rows]]' (an array)" + integer},
      {"rows = 1979-05-27", rows + "'1979-05-27' (a date)" + integer},
      {"rows = 07:32:00", rows + "'07:32:00' (a time)" + integer},
      {"rows = 1979-05-27T07:32:00Z", rows + "'1979-05-27T07:32:00Z' (a date-time)" + integer},
      {"mass = \"1\"", "scenario s.toml line 2: key 'mass': value '\"1\"' (a string) is not a number (allowed: (0, inf))"},
      {"mass = [1.0]", "scenario s.toml line 2: key 'mass': value '[1.0]' (an array) is not a number (allowed: (0, inf))"},
      {"seed = \"7\"",
       "scenario s.toml line 2: key 'seed': value '\"7\"' (a string) is not a non-negative integer (allowed: [0, 2^64))"},
      {"dt = \"small\"",
       "scenario s.toml line 2: key 'dt': value '\"small\"' (a string) is not a number or auto (allowed: (0, 1] or auto)"},
      {"dt = false",
       "scenario s.toml line 2: key 'dt': value 'false' (a boolean) is not a number or auto (allowed: (0, 1] or auto)"},
      {"integrator = 3",
       "scenario s.toml line 2: key 'integrator': value '3' (an integer) is not a text (allowed: leapfrog, euler)"},
      {"out = 5", "scenario s.toml line 2: key 'out': value '5' (an integer) is not a text (allowed: a non-empty text)"},
      {"speeds = [3, 5]",
       "scenario s.toml line 2: key 'speeds': value '[3, 5]' (an array) is not a text (allowed: a non-empty text)"},
      {"force = 1", "scenario s.toml line 2: key 'force': value '1' (an integer) is not true or false (allowed: true, false)"},
      {"force = \"yes\"",
       "scenario s.toml line 2: key 'force': value '\"yes\"' (a string) is not true or false (allowed: true, false)"},
      {"description = 5",
       "scenario s.toml line 2: key 'description': value '5' (an integer) is not a text (allowed: a text)"}};
  for (const auto& [toml, message] : cases) {
    CAPTURE(toml);
    CHECK(scenario_message("# a comment on line 1\n" + toml + "\n") == message);
  }
}

// A scenario's number is read from the text written in the file by the command line's rule: the
// same texts are accepted, and the same refused with the same words after the prefix.
TEST_CASE("scenario: numbers are read by the command line's rule, with its messages", "[parameters][scenario]") {
  struct Case {
    std::string key, text;
  };
  const std::vector<Case> cases{
      {"rows", "5"},     {"rows", "+5"},    {"rows", "2.5"},  {"rows", "1e3"},   {"rows", "0x10"},  {"rows", "0o17"},
      {"rows", "0b11"},  {"rows", "1_000"}, {"rows", "0"},    {"rows", "inf"},   {"mass", "2"},     {"mass", "2.5e-3"},
      {"mass", "0x10"},  {"mass", "1_0.5"}, {"mass", "-1"},   {"mass", "inf"},   {"mass", "-nan"},  {"mass", "1e-400"},
      {"seed", "7"},     {"seed", "-3"},    {"seed", "+3"},   {"seed", "1.0"},   {"seed", "0x10"},  {"dt", "0.001"},
      {"dt", "2"},       {"dt", "0x1"},     {"dt", "1e-400"}};
  for (const Case& c : cases) {
    CAPTURE(c.key, c.text);
    std::string scenario = scenario_message(c.key + " = " + c.text + "\n");
    std::string command_line = command_line_message(c.key, c.text);
    const std::string scenario_prefix = "scenario s.toml line 1: key '" + c.key + "': ";
    const std::string option_prefix = "option --" + c.key + ": ";
    if (scenario != "accepted") {
      REQUIRE(scenario.rfind(scenario_prefix, 0) == 0);
      scenario.erase(0, scenario_prefix.size());
    }
    if (command_line != "accepted") {
      REQUIRE(command_line.rfind(option_prefix, 0) == 0);
      command_line.erase(0, option_prefix.size());
    }
    CHECK(scenario == command_line);
  }
  // A text that is no TOML value at all stays TOML's syntax error, with the file and the line.
  CHECK(scenario_message("rows = .5\n").rfind("scenario s.toml line 1: ", 0) == 0);
}

TEST_CASE("scenario: values of the right type are applied", "[parameters][scenario]") {
  Options o;
  o.parameters.load_scenario_text(
      "mass = 2\nrows = 7\nseed = 9223372036854775807\ndt = \"auto\"\nintegrator = \"euler\"\nout = \"x\"\n"
      "speeds = \"3,4\"\nforce = true\ndescription = \"all kinds\"\n",
      "s.toml");
  CHECK(o.mass == 2.0);
  CHECK(o.rows == 7);
  CHECK(o.seed == 9223372036854775807u);
  CHECK(o.dt.automatic);
  CHECK(o.integrator == "euler");
  CHECK(o.out == "x");
  CHECK(o.speeds == "3,4");
  CHECK(o.force);
  CHECK(o.parameters.sources_json()["dt"] == "auto");
  CHECK(o.parameters.sources_json()["mass"] == "scenario");
  // A list given as a string goes through the number rule too.
  CHECK(scenario_message("speeds = \"3, 4\"\n") ==
        "scenario s.toml line 1: key 'speeds': value ' 4' is not a number (allowed: at least 2 different numbers in "
        "(0, inf), comma-separated)");
}
