// The friction estimate and the straight-line fit under it (statistics.hpp) on an exact line, and
// the split of the sliding phase into deceleration and creep.
#include <springs/analysis/friction.hpp>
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

TEST_CASE("The end of the decelerating phase is found, and a straight line has none", "[friction]") {
  std::vector<double> t, v, line;
  for (int i = 0; i <= 2000; ++i) {
    t.push_back(0.01 * i);
    // Deceleration at -0.5 until t = 8, then a creep at 1 with a slope of -0.01.
    v.push_back(t.back() < 8.0 ? 5.0 - 0.5 * t.back() : 1.0 - 0.01 * (t.back() - 8.0));
    line.push_back(5.0 - 0.2 * t.back());
  }
  const auto p = analysis::split_sliding_phases(t, v, 0.0);
  REQUIRE(p.creeping);
  CHECK_THAT(p.t_break, WithinAbs(7.99, 0.011));  // the last sample before 8, to one sample
  CHECK_THAT(p.deceleration_slope, WithinRel(-0.5, 1e-9));
  CHECK_THAT(p.creep_slope, WithinRel(-0.01, 1e-6));
  CHECK_THAT(p.creep_duration, WithinAbs(12.0, 0.011));
  CHECK_THAT(p.creep_mean_speed, WithinRel(0.94, 1e-3));  // 1 - 0.01 x 6, the mid-creep value
  CHECK_THAT(analysis::estimate_friction(t, v, 1.0, 0.0, p.t_break).mu, WithinRel(0.5, 1e-9));
  const auto q = analysis::split_sliding_phases(t, line, 0.0);
  CHECK_FALSE(q.creeping);
  CHECK(q.t_break == t.back());
  // A flat tail at 4 of the 5 it started with is a pause between reflections, not a creep.
  std::vector<double> fast;
  for (double x : t) fast.push_back(x < 2.0 ? 5.0 - 0.5 * x : 4.0);
  CHECK_FALSE(analysis::split_sliding_phases(t, fast, 0.0).creeping);
}
