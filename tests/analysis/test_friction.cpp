// The split of the sliding phase into deceleration and creep, and the friction fit over it.
#include <springs/analysis/friction.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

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
