// The number rule of the apps (apps/common/numbers.hpp, docs/apps.md "Numbers"): for each kind
// (real, integer, seed, list, size) a table of texts accepted, with their value, and of texts
// refused, with the message.
#include "common/numbers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace springs::app;

namespace {

/// The message of the InvalidValue that `parse` throws, or "accepted".
template <class F>
std::string refusal(F&& parse) {
  try {
    parse();
  } catch (const InvalidValue& e) {
    return e.what();
  }
  return "accepted";
}

/// Checks that parse(text, "R") refuses each of `texts` with "value 'TEXT' REASON (allowed: R)".
template <class Parse>
void check_refused(Parse parse, const std::vector<std::string>& texts, const std::string& reason) {
  for (const auto& text : texts) {
    CAPTURE(text);
    CHECK(refusal([&] { parse(text, "R"); }) == "value " + shown_text(text) + " " + reason + " (allowed: R)");
  }
}

}  // namespace

TEST_CASE("number rule: reals", "[numbers]") {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, double>> accepted{
      {"0", 0.0},         {"-0", -0.0},         {"+1.5", 1.5},         {"1.", 1.0},
      {".5", 0.5},        {"007", 7.0},         {"1e3", 1000.0},       {"1E-3", 1e-3},
      {"-2.5e+2", -250.0}, {"4.9e-324", 4.9e-324}, {"1.7976931348623157e308", 1.7976931348623157e308},
      {"inf", inf},       {"-inf", -inf},       {"+inf", inf}};
  for (const auto& [text, value] : accepted) {
    CAPTURE(text);
    CHECK(parse_real(text, "R") == value);
    CHECK(std::signbit(parse_real(text, "R")) == std::signbit(value));
  }
  CHECK(std::isnan(parse_real("nan", "R")));
  CHECK(std::isnan(parse_real("-nan", "R")));

  check_refused(parse_real,
                {"", " 1", "1 ", "\t1", "0x10", "0x1p3", "1_000", "1e", "e3", ".", "+", "-", "1.5.2", "1,5", "1kg", "Inf",
                 "NaN", "infinity", "--1", "+-1", "1e+", "1e3.5", "1 000", "\xD9\xA1"},
                "is not a number");
  check_refused(parse_real, {"1e999", "-1e999", "1e-400"}, "is out of range");
  // inf and nan are numbers, but in no range.
  CHECK_FALSE(Range{}.contains(inf));
  CHECK_FALSE(Range{}.contains(std::nan("")));
}

TEST_CASE("number rule: integers", "[numbers]") {
  const std::vector<std::pair<std::string, long>> accepted{
      {"0", 0}, {"+5", 5}, {"-5", -5}, {"007", 7}, {"9223372036854775807", std::numeric_limits<long>::max()},
      {"-9223372036854775808", std::numeric_limits<long>::min()}};
  for (const auto& [text, value] : accepted) {
    CAPTURE(text);
    CHECK(parse_integer(text, "R") == value);
  }
  check_refused(parse_integer,
                {"", " 5", "5 ", "0x10", "1e3", "1.0", "1.", "1_000", "+", "-", "5x", "--5", "inf", "nan", "\xD9\xA3"},
                "is not an integer");
  check_refused(parse_integer, {"9223372036854775808", "-9223372036854775809", "99999999999999999999"},
                "is out of range");
}

TEST_CASE("number rule: seeds", "[numbers]") {
  CHECK(parse_unsigned("0", "R") == 0u);
  CHECK(parse_unsigned("007", "R") == 7u);
  CHECK(parse_unsigned("18446744073709551615", "R") == std::numeric_limits<std::uint64_t>::max());
  check_refused(parse_unsigned, {"", "+1", "-1", " 1", "1 ", "1e3", "1.0", "0x10"}, "is not a non-negative integer");
  check_refused(parse_unsigned, {"18446744073709551616"}, "is out of range");
}

TEST_CASE("number rule: lists", "[numbers]") {
  const Range range = Range::positive(1000.0);
  const std::string allowed = "(allowed: at least 2 different numbers in (0, 1000], comma-separated)";
  CHECK(number_list("3,5,7", range, 2) == std::vector<double>{3.0, 5.0, 7.0});
  CHECK(number_list("0.5,1e2,+7", range, 2) == std::vector<double>{0.5, 100.0, 7.0});
  const std::vector<std::pair<std::string, std::string>> refused{
      {"3, 5", "value ' 5' is not a number " + allowed},
      {"3 ,5", "value '3 ' is not a number " + allowed},
      {"3,,5", "value '' is not a number " + allowed},
      {",3,5", "value '' is not a number " + allowed},
      {"3,0x10", "value '0x10' is not a number " + allowed},
      {"3;5", "value '3;5' is not a number " + allowed},
      {"3,5,", "value '3,5,' ends with a comma " + allowed},
      {"3", "value '3' has 1 numbers " + allowed},
      {"", "value '' has 0 numbers " + allowed},
      {"3,3", "value '3' is repeated in '3,3' " + allowed},
      {"3,3.0", "value '3.0' is repeated in '3,3.0' " + allowed},
      {"3,2000", "value '2000' is not allowed " + allowed},
      {"3,inf", "value 'inf' is not allowed " + allowed},
      {"3,1e999", "value '1e999' is out of range " + allowed}};
  for (const auto& [text, message] : refused) {
    CAPTURE(text);
    CHECK(refusal([&] { number_list(text, range, 2); }) == message);
  }
  // For an option, the option is named.
  try {
    parse_number_list("3,x", "sweep-v0", range, 2);
    FAIL("accepted");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == "option --sweep-v0: value 'x' is not a number " + allowed);
  }
}

TEST_CASE("number rule: sizes", "[numbers]") {
  using Size = std::pair<std::uint64_t, std::uint64_t>;
  CHECK(parse_size("1280x720", "R") == Size{1280, 720});
  CHECK(parse_size("016x16", "R") == Size{16, 16});
  CHECK(parse_size("0x10", "R") == Size{0, 10});  // 0 by 10: the size rule has no hexadecimal either
  check_refused(parse_size,
                {"", " 64x64", "64x64 ", "64 x64", "64X64", "64x", "x64", "+64x64", "64x-64", "64x64x2", "6.4e1x64", "64",
                 "64*64", "0x0x10"},
                "is not a size");
  check_refused(parse_size, {"99999999999999999999x16"}, "is out of range");
}
