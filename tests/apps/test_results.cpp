// The outputs generated from one field table (springs/io/describe.hpp): the CSV header and rows
// of the library's visitors, and the apps' summary block, schema and answer lines
// (apps/common/results.hpp), checked on a small described type and on the slide's own tables.
#include "common/results.hpp"

#include <springs/experiments/slide.hpp>
#include <springs/io/describe.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

using namespace springs;
using springs::app::Json;

namespace demo {

struct Inner {
  double x = 0.0;
};
template <class F>
void describe(F& f, const Inner& i) {
  f.field("x", i.x, "length", "a position");
}

struct Result {
  double mu = 0.25, mu_error = 0.01;
  long count = 3;
  bool ok = true;
  std::string answer = "it works";
  std::vector<Inner> items = {{1.0}, {2.0}};
  std::optional<Inner> maybe;
  std::optional<double> none;
  Vector2 v = Vector2(1.0, -1.0);
};
template <class F>
void describe(F& f, const Result& r) {
  f.answer("mu", r.mu, r.mu_error, "1", "a coefficient");
  f.field("count", r.count, "1", "how many");
  f.answer("ok", r.ok, "", "whether it worked");
  f.group("inline", [&r](auto& g) { g.field("twice", 2.0 * r.mu, "1", "twice mu"); }, "an inline group");
  f.list("items", r.items, "the items");
  f.optional("maybe", r.maybe, "present sometimes");
  f.field("none", r.none, "1", "an empty optional number");
  f.field("v", r.v, "length/time", "a vector");
  f.answer("answer", r.answer, "", "in words");
}

}  // namespace demo

TEST_CASE("the summary block keeps the table's order, names an error name_error and leaves an empty optional out",
          "[results]") {
  const Json j = app::to_json(demo::Result{});
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  CHECK(keys == std::vector<std::string>{"mu", "mu_error", "count", "ok", "inline", "items", "none", "v", "answer"});
  CHECK(j["mu_error"].get<double>() == 0.01);
  CHECK(j["count"].is_number_integer());
  CHECK(j["inline"]["twice"].get<double>() == 0.5);
  CHECK(j["items"].size() == 2);
  CHECK(j["items"][1]["x"].get<double>() == 2.0);
  CHECK(j["none"].is_null());
  CHECK(j["v"] == Json::array({1.0, -1.0}));
  demo::Result with;
  with.maybe = demo::Inner{5.0};
  CHECK(app::to_json(with)["maybe"]["x"].get<double>() == 5.0);
}

TEST_CASE("the schema lists every field, an empty list's and an absent optional's too, with units and kinds",
          "[results]") {
  demo::Result r;
  r.items.clear();  // the schema comes from the table, not the data
  const Json s = app::schema_of(r);
  REQUIRE(s.size() == 10);  // mu and mu_error count as two
  CHECK(s[0]["name"] == "mu");
  CHECK(s[0]["answer"] == true);
  CHECK(s[0]["error"] == "mu_error");
  CHECK(s[1]["name"] == "mu_error");
  CHECK(s[2]["kind"] == "integer");
  CHECK(s[3]["kind"] == "flag");
  CHECK(s[4]["kind"] == "group");
  CHECK(s[4]["fields"][0]["unit"] == "1");
  CHECK(s[5]["kind"] == "list");
  CHECK(s[5]["fields"][0]["name"] == "x");
  CHECK(s[5]["fields"][0]["unit"] == "length (normalised)");
  CHECK(app::schema_of(r, io::UnitSystem::si)[5]["fields"][0]["unit"] == "m");  // SI: the word's unit
  CHECK(s[6]["kind"] == "optional");
  CHECK(s[7]["kind"] == "number");
  CHECK(s[8]["kind"] == "list of numbers");
  CHECK(s[9]["kind"] == "text");
}

TEST_CASE("the answer lines are the answers only, with units and errors, and the answer in words last",
          "[results]") {
  const auto lines = app::answer_lines(demo::Result{}, "p.");
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "  p.mu = 0.25 +- 0.01");
  CHECK(lines[1] == "  p.ok = yes");
  CHECK(lines[2] == "  p: it works");
  demo::Result no_error;
  no_error.mu_error = 0.0;  // the field tables' "no error estimate"
  CHECK(app::answer_lines(no_error, "p.")[0] == "  p.mu = 0.25 (no error estimate)");
}

TEST_CASE("a slide's CSV header and rows come from its field table", "[results]") {
  // Normalised units (the slide's): the dimension words, said to be normalised.
  const std::string n = " (normalised)]";
  CHECK(io::csv_columns<experiments::SlideSample<2>>() ==
        std::vector<std::string>{"t [time" + n, "E_k [energy" + n, "E_p [energy" + n, "E_spring [energy" + n,
                                 "E_tot [energy" + n, "E_internal [energy" + n, "x_cm [length" + n, "y_cm [length" + n,
                                 "vx_cm [length/time" + n, "vy_cm [length/time" + n, "v_slide [length/time" + n,
                                 "contacts [1]", "angle [rad]"});
  const auto three = io::csv_columns<experiments::SlideSample<3>>();
  CHECK(three.size() == 15);
  CHECK(three[8] == "z_cm [length" + n);
  CHECK(three[11] == "vz_cm [length/time" + n);
  // SI: each dimension word its SI unit.
  const auto si = io::csv_columns(experiments::SlideSample<2>{}, io::UnitSystem::si);
  CHECK(si[0] == "t [s]");
  CHECK(si[1] == "E_k [J]");
  CHECK(si[8] == "vx_cm [m/s]");
  CHECK(si[12] == "angle [rad]");

  // A row written and read back holds the sample's values in the header's order, exactly
  // (the shortest round-trip decimal form).
  experiments::SlideSample<2> s;
  s.t = 0.1;
  s.energies.kinetic = 1.0 / 3.0;
  s.x_cm = Vector2(2.5, -1e-300);
  s.contacts = 7;
  const std::string path = "test_results_row.csv";
  {
    io::CsvWriter csv;
    io::open_table(csv, path, s);
    io::write_row(csv, s);
    csv.close();
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::remove(path.c_str());
  CHECK(row == "0.1,0.3333333333333333,0,0,0.3333333333333333,0,2.5,-1e-300,0,0,0,7,0");
}

namespace demo {
struct TooWide {};
template <class F>
void describe(F& f, const TooWide&) {
  for (std::size_t k = 0; k <= io::max_csv_columns; ++k) f.field("c", 0.0, "1", "a column");
}
}  // namespace demo

TEST_CASE("a row wider than the row buffer is refused, not written past it", "[results]") {
  double values[4];
  io::CsvRowVisitor v(values, 4);
  CHECK_THROWS_AS(describe(v, demo::TooWide{}), std::logic_error);
}

namespace demo {

struct Part {
  double value = 1.0;
  std::optional<double> when;
};
template <class F>
void describe(F& f, const Part& p) {
  f.answer("value", p.value, "1", "a value");
  f.answer("when", p.when, "time", "a time that may not have come");
}

struct Answers {
  double mu = 0.2, mu_error = 0.01;
  std::string answer = "in words";
  std::vector<Part> parts = {{}, {}};
  std::optional<Part> late;
  double not_an_answer = std::nan("");
};
template <class F>
void describe(F& f, const Answers& a) {
  f.answer("mu", a.mu, a.mu_error, "1", "a coefficient");
  f.answer("answer", a.answer, "", "in words");
  f.list("parts", a.parts, "the parts");
  f.optional("late", a.late, "present sometimes");
  f.field("not_an_answer", a.not_an_answer, "1", "a field may be NaN");
}

}  // namespace demo

TEST_CASE("missing answers are named: NaN numbers or errors and empty texts, in lists and groups; an empty optional "
          "is an answer",
          "[results]") {
  demo::Answers a;
  CHECK(io::missing_answers(a).empty());  // a NaN field is no answer; "when" is empty: it did not happen
  a.parts[0].when = std::nan("");          // present, but no number
  CHECK(io::missing_answers(a) == std::vector<std::string>{"parts[0].when"});
  a.mu_error = std::nan("");
  a.answer.clear();
  a.parts[1].value = INFINITY;
  a.late = demo::Part{std::nan(""), std::nullopt};
  CHECK(io::missing_answers(a, "b.") ==
        std::vector<std::string>{"b.mu", "b.answer", "b.parts[0].when", "b.parts[1].value", "b.late.value"});
}
