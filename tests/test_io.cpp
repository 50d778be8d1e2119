// Output formats: CSV header and rows, JSON summaries, number formatting; the seeded generator.
#include <springs/io/csv_writer.hpp>
#include <springs/io/json.hpp>
#include <springs/random.hpp>
#include <springs/version.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace springs;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("CSV: a header with units, one exact row per call, complete after close", "[io][csv]") {
  const std::string path = "test_io_series.csv";
  {
    io::CsvWriter csv(path, {"t [time]", "E_tot [energy]"});
    csv.row({0.0, 3.2});
    csv.row({0.1, 1.0 / 3.0});
    CHECK(csv.row_count() == 2);
    CHECK_THROWS_WITH(csv.row({1.0}), Contains("row has 1 values, header has 2"));
  }
  // Shortest round-trip formatting: 1/3 reads back as the same double.
  CHECK(slurp(path) == "t [time],E_tot [energy]\n0,3.2\n0.1,0.3333333333333333\n");
  std::remove(path.c_str());
  CHECK_THROWS_WITH(io::CsvWriter("/nonexistent-dir/x.csv", {"a"}), Contains("cannot open /nonexistent-dir/x.csv"));
}

TEST_CASE("CSV rows written before a failure stay on disk", "[io][csv]") {
  const std::string path = "test_io_partial.csv";
  try {
    io::CsvWriter csv(path, {"t [time]"});
    csv.row({1.0});
    throw std::runtime_error("the run blew up");
  } catch (const std::runtime_error&) {
  }
  CHECK(slurp(path) == "t [time]\n1\n");
  std::remove(path.c_str());
}

TEST_CASE("JSON: ordered members, nested values, exact numbers, null for non-finite", "[io][json]") {
  io::Json j;
  j["name"] = "ex2 \"spring\"";
  j["dt"] = 0.001;
  auto& r = j["results"];  // stays valid while members are added after it
  j["later"] = true;
  r["values"] = std::vector<double>{1.0, 0.5};
  r["bad"] = std::nan("");
  r["list"].push_back(io::Json::array()).push_back(nullptr);
  CHECK(j.dump() ==
        "{\n"
        "  \"name\": \"ex2 \\\"spring\\\"\",\n"
        "  \"dt\": 0.001,\n"
        "  \"results\": {\n"
        "    \"values\": [1, 0.5],\n"
        "    \"bad\": null,\n"
        "    \"list\": [\n"
        "      [null]\n"
        "    ]\n"
        "  },\n"
        "  \"later\": true\n"
        "}\n");
  CHECK(j.find("dt")->number() == 0.001);
  CHECK(j.find("missing") == nullptr);
}

TEST_CASE("Random: the same seed gives the same numbers, with the right distributions", "[random]") {
  Random a(42), b(42), c(43);
  for (int i = 0; i < 10; ++i) {
    const double x = a.uniform();
    CHECK(x == b.uniform());
    CHECK(x != c.uniform());
  }
  // mt19937_64 is specified by the standard: its 10000th output from the default seed 5489 is
  // 9981545732273789042, so uniform() = (that >> 11) * 2^-53 on every platform.
  Random d(5489);
  double u = 0.0;
  for (int i = 0; i < 10000; ++i) u = d.uniform();
  CHECK(u == static_cast<double>(9981545732273789042ULL >> 11) * 0x1.0p-53);
  // Moments over n = 10^6 draws: the standard error of the mean is sigma/sqrt(n) (2.9e-4 for
  // U(0,1), 1e-3 for N(0,1)); allow 5 standard errors. The variance has standard error
  // sigma^2 sqrt(2/n) (1.4e-3 for N(0,1)).
  Random r(7);
  const int n = 1000000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.uniform(), y = r.normal();
    REQUIRE(x >= 0.0);
    REQUIRE(x < 1.0);
    su += x;
    su2 += x * x;
    sn += y;
    sn2 += y * y;
  }
  CHECK_THAT(su / n, WithinAbs(0.5, 5 * 2.9e-4));
  CHECK_THAT(su2 / n - (su / n) * (su / n), WithinAbs(1.0 / 12.0, 5 * 0.3e-4 * 3));
  CHECK_THAT(sn / n, WithinAbs(0.0, 5e-3));
  CHECK_THAT(sn2 / n, WithinAbs(1.0, 5 * 1.4e-3));
}

TEST_CASE("The library version matches the CMake project version", "[version]") {
  CHECK(std::string(springs::version) == SPRINGS_PROJECT_VERSION);
}
