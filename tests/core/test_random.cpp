// The seeded generator: reproducible streams with the right distributions.
#include <springs/random.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;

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
