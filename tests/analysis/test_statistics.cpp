// The straight-line fit and its confidence interval against an exact line.
#include <springs/analysis/statistics.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("The straight-line fit recovers an exact line and its confidence interval", "[friction]") {
  std::vector<double> t, v;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.01 * i);
    v.push_back(5.0 - 0.3 * t.back());
  }
  const auto f = analysis::estimate_friction(t, v, 2.0, 0.0);
  // Exact data: slope and intercept to rounding, residuals of order 1e-16.
  CHECK_THAT(f.mu, WithinRel(0.15, 1e-12));
  CHECK_THAT(f.fit.intercept, WithinRel(5.0, 1e-13));
  CHECK_THAT(f.fit.r_squared, WithinAbs(1.0, 1e-12));
  CHECK(f.mu_error < 1e-12);
  CHECK(f.trusted);
  // A window: only t >= 0.5 is fitted.
  CHECK_THAT(analysis::estimate_friction(t, v, 2.0, 0.5).t_begin, WithinAbs(0.5, 1e-15));
  CHECK(analysis::estimate_friction(t, v, 2.0, 0.5).fit.points == 51);
  // Student t quantiles: the table, and the expansion meeting the normal quantile.
  CHECK(analysis::student_t_975(1) == 12.706);
  CHECK_THAT(analysis::student_t_975(31), WithinAbs(2.0395, 2e-4));
  CHECK_THAT(analysis::student_t_975(100000), WithinAbs(1.95998, 1e-4));
  // Scattered points around a line: the 95 % interval contains the true slope.
  std::vector<double> x{1, 2, 3, 4, 5, 6}, y{2.1, 3.9, 6.2, 7.8, 10.1, 12.0};
  const auto ci = analysis::slope_interval_95(analysis::fit_line(x, y));
  CHECK(ci.low < 2.0);
  CHECK(ci.high > 2.0);
  CHECK(ci.excludes_zero());
}
