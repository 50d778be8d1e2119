// Exercise 2's two-body spring against closed forms: the damped decay time (part c) and the
// turning points and equilibrium length of the rotating spring (part d).
#include <springs/analysis/oscillation.hpp>
#include <springs/analysis/rotating_spring.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// Samples the spring length at every step of a leap-frog run.
struct LengthSeries {
  std::vector<double> t, length;
  double energy0 = 0.0;
};

LengthSeries run_two_body(const scenes::TwoBodyDefinition& d, double dt, double t_end) {
  auto model = scenes::make_two_body(d);
  LeapFrog integrator;
  RunSettings rs;
  rs.dt = dt;
  rs.steps = std::lround(t_end / dt);
  LengthSeries s;
  run_synchronized(model, integrator, rs, [&](long n, double t, const Matrix2& v) {
    if (n == 0) s.energy0 = model.energies(v).total();
    s.t.push_back(t);
    s.length.push_back((model.system.x.row(1) - model.system.x.row(0)).norm());
    return true;
  });
  return s;
}

}  // namespace

TEST_CASE("Two-body spring: period and amplitude of the undamped motion", "[two_body]") {
  const scenes::TwoBodyDefinition d;  // exercise 2: m = 1, ks = 10, L = 1, released 1.8 apart
  const auto s = run_two_body(d, 1e-3, 10.0);
  const auto extrema = analysis::find_extrema(s.t, s.length);
  // Leap-frog's phase error is (omega dt)^2/24 relative = 8e-7 at omega dt = 4.5e-3.
  CHECK_THAT(analysis::mean_period(extrema), WithinRel(scenes::two_body_period(d), 1e-5));
  // The length swings symmetrically about L between 1.8 and 0.2 (energy conservation).
  for (const auto& e : extrema) CHECK_THAT(std::abs(e.value - d.rest_length), WithinAbs(0.8, 1e-5));
}

TEST_CASE("Damped spring: the 10 % decay time agrees with the analytic value within the discretisation error",
          "[two_body][damping]") {
  scenes::TwoBodyDefinition d;
  d.kd = 0.5;
  const double analytic = analysis::damped_spring_decay_time(d.mass, d.kd, 0.1);  // ln(10) m/kd
  REQUIRE_THAT(analytic, WithinRel(4.605170185988091, 1e-15));
  const double gamma = d.kd / d.mass;
  double previous_error = 0.0;
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    const auto s = run_two_body(d, dt, 6.0);
    const auto m = analysis::measure_decay(s.t, s.length, d.rest_length, 0.1);
    const double error = m.time_to_fraction - analytic;
    INFO("dt = " << dt << ": decay time " << m.time_to_fraction << ", error " << error);
    // Leap-frog evaluates the damping force with v_{n-1/2}, half a step late: the decay rate is
    // wrong by a relative O(gamma dt); the decay time likewise. Allow 2 gamma dt.
    CHECK(std::abs(error) < 2.0 * gamma * dt * analytic);
    // ... and the error really is first order: halving dt halves it (+- 10 %).
    if (previous_error != 0.0) CHECK_THAT(previous_error / error, WithinAbs(2.0, 0.2));
    previous_error = error;
    // The fitted decay rate of the turning points is gamma to the same order.
    CHECK_THAT(m.decay_rate, WithinRel(gamma, 2.0 * gamma * dt));
  }
}

TEST_CASE("Rotating spring: turning points and equilibrium length from energy and angular momentum conservation",
          "[two_body][rotation]") {
  scenes::TwoBodyDefinition d;
  d.speed = 5.0;  // exercise 2d: opposite velocities +-5 perpendicular to the spring
  const auto s = run_two_body(d, 1e-3, 10.0);
  // J = 2 m (separation/2) speed = 9 about the centre of mass.
  analysis::RotatingSpring rot{d.mass, d.ks, d.rest_length, d.mass * d.separation * d.speed};
  const auto [lo, hi] = rot.turning_points(s.energy0);
  CHECK_THAT(lo, WithinAbs(d.separation, 1e-9));  // released with no radial velocity: a turning point
  const auto extrema = analysis::find_extrema(s.t, s.length);
  REQUIRE(extrema.size() >= 6);
  // Leap-frog's energy error at omega dt ~ 5e-3 is ~1e-5 relative; the turning points move by
  // the same relative amount, and the parabolic refinement of the sampled extremum is O(dt^3).
  for (const auto& e : extrema) CHECK_THAT(e.value, WithinAbs(e.maximum ? hi : lo, 1e-4));
  // The equilibrium length solves J^2/(mu l^3) = ks (l - L): check the closed form itself.
  const double leq = rot.equilibrium_length();
  const double mu = rot.reduced_mass();
  CHECK_THAT(rot.angular_momentum * rot.angular_momentum / (mu * std::pow(leq, 3)), WithinRel(d.ks * (leq - d.rest_length), 1e-12));
  CHECK(leq > d.rest_length);
  CHECK(lo < leq);
  CHECK(leq < hi);
}
