// The friction estimate and the straight-line fit under it (statistics.hpp) on an exact line, its
// two estimators on a slide whose normal force is not M g, mu over many floors (which runs count),
// and the split of the sliding phase into deceleration and creep.
#include <springs/analysis/friction.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/random.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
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

namespace {

// A slide with kicks: mass M, friction mu_true against a normal force that is `normal_share` of
// M g on average (the object sinks or rises over the phase), sampled every 0.002 for
// `duration` time units. Between kicks nothing acts but gravity; each kick (every ~0.1, jittered) gives the
// normal impulse of the time since the last one and the tangential impulse mu_true times it.
struct KickedSlide {
  std::vector<double> t, v, jt, jn;
};
KickedSlide kicked_slide(double mu_true, double normal_share, std::uint64_t seed, double duration = 1.5) {
  const double mass = 32.0, g = 1.0, dt = 0.002;
  KickedSlide s;
  Random random(seed);
  double v = 5.0, jt = 0.0, jn = 0.0, next_kick = 0.05, last_kick = 0.0;
  for (int i = 0; i * dt <= duration; ++i) {
    const double time = i * dt;
    if (time >= next_kick) {
      const double n = normal_share * mass * g * (time - last_kick);
      jn += n;
      jt -= mu_true * n;
      v -= mu_true * n / mass;
      last_kick = time;
      next_kick = time + 0.05 + 0.1 * random.uniform();
    }
    s.t.push_back(time);
    s.v.push_back(v);
    s.jt.push_back(jt);
    s.jn.push_back(jn);
  }
  return s;
}

}  // namespace

TEST_CASE("The impulse ratio is friction over the normal force; -a/g assumes the normal force M g", "[friction]") {
  // F_n = 0.8 M g: the impulse ratio recovers mu = 0.2, -a/g gives 0.8 x 0.2 = 0.16, and their
  // ratio is F_n/(M g). Tolerances: the kicks make v(t) a staircase, and a least-squares slope of
  // a staircase of ~15 jittered steps differs from the mean rate by a few per cent.
  const auto s = kicked_slide(0.2, 0.8, 11);
  const auto f = analysis::estimate_friction(s.t, s.v, s.jt, s.jn, 1.0, 0.0);
  CHECK(f.has_impulse);
  CHECK_THAT(f.mu, WithinRel(0.2, 0.03));
  CHECK(f.mu == f.impulse.value);
  CHECK_THAT(f.deceleration.value, WithinRel(0.16, 0.03));
  CHECK_THAT(f.normal_force_ratio(), WithinRel(0.8, 0.03));
  // The kicks make v(t) a random walk about its line, correlated over the whole phase: no
  // error from one slide (the floors' spread gives it, friction_over_floors).
  CHECK(f.dof == 0);
  CHECK_FALSE(f.trusted);
  // Stationary noise instead (a vibration: AR(1), 10 samples' correlation) over 40 time units:
  // enough blocks for an error, and the 95 % interval holds mu = 0.2 within 10 % of it.
  Random random(5);
  std::vector<double> t, v, jt, jn;
  double noise = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    noise = 0.9 * noise + 0.01 * random.normal();
    t.push_back(0.002 * i);
    v.push_back(5.0 - 0.2 * t.back() + noise);
    jt.push_back(32.0 * (v.back() - v.front()));  // J_t = M (v - v_start): the floor is the only horizontal force
    jn.push_back(32.0 * t.back());                // F_n = M g
  }
  const auto g = analysis::estimate_friction(t, v, jt, jn, 1.0, 0.0);
  CHECK(g.dof >= 7);
  CHECK(g.trusted);
  CHECK(g.headline().low_95() < 0.2);
  CHECK(g.headline().high_95() > 0.2);
  CHECK_THAT(g.normal_force_ratio(), WithinRel(1.0, 1e-9));
  // Without the impulse the headline is -a/g.
  const auto d = analysis::estimate_friction(s.t, s.v, 1.0, 0.0);
  CHECK_FALSE(d.has_impulse);
  CHECK(d.mu == d.deceleration.value);
  CHECK(d.normal_force_ratio() == 1.0);
}

TEST_CASE("mu over floors counts every measured run, reports the trusted ones apart, and needs two",
          "[friction]") {
  std::vector<analysis::FrictionFit> fits;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto s = kicked_slide(0.2, 1.0, seed);
    fits.push_back(analysis::estimate_friction(s.t, s.v, s.jt, s.jn, 1.0, 0.0));
  }
  // One run forced to be too short to measure (a sliding phase of 0.1), and one forced untrusted.
  const auto short_slide = kicked_slide(0.2, 1.0, 7);
  fits.push_back(analysis::estimate_friction(short_slide.t, short_slide.v, short_slide.jt, short_slide.jn, 1.0, 0.0, 0.1));
  REQUIRE_FALSE(fits.back().measured({}));
  fits[0].trusted = false;
  fits[1].trusted = true;
  fits[2].trusted = true;
  std::vector<const analysis::FrictionFit*> runs;
  for (const auto& f : fits) runs.push_back(&f);
  const auto o = analysis::friction_over_floors(runs);
  CHECK(o.runs == 7);
  CHECK(o.measured == 6);
  CHECK(o.trusted_runs == 2);
  double mean = 0.0, trusted_mean = 0.5 * (fits[1].mu + fits[2].mu);
  for (int k = 0; k < 6; ++k) mean += fits[static_cast<std::size_t>(k)].mu / 6.0;
  CHECK_THAT(o.headline().value, WithinRel(mean, 1e-12));        // every measured run, trusted or not
  CHECK_THAT(o.trusted_only.value, WithinRel(trusted_mean, 1e-12));  // the trusted ones apart
  CHECK(o.headline().dof == 5);
  CHECK_THAT(o.headline().value, WithinRel(0.2, 0.03));
  // A single measured run has no spread: no answer, and the reason.
  const auto one = analysis::friction_over_floors({&fits[0], &fits.back()});
  CHECK(one.measured == 1);
  CHECK_FALSE(one.trusted);
  CHECK(one.verdict.find("fewer than two runs") == 0);
}
