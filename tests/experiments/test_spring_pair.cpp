// Exercise 2's parts as the app runs them: each answer's discretisation error, estimated by
// step halving, against its actual error from the closed form.
#include <springs/experiments/spring_pair.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;

namespace {

/// The estimate explains the actual error: the estimate is the leading term of the error, so
/// the two agree to the next term's relative size, O(dt) here; a factor of 1.5 either way
/// allows that and a sampled measurement's own error (turning points, crossings) while failing
/// an estimate off by the factor 2 a wrong order would make.
void check_explains(double numeric, double error, double analytic) {
  const double actual = std::abs(numeric - analytic);
  INFO("numeric " << numeric << ", analytic " << analytic << ", actual error " << actual << ", estimated " << error);
  CHECK(actual <= 1.5 * error);
  CHECK(actual >= error / 1.5);
}

}  // namespace

TEST_CASE("exercise 2: the period's error estimate explains its difference from 2 pi / sqrt(2 ks/m)",
          "[experiments][spring_pair]") {
  const scenes::TwoBodyDefinition body;  // the exercise's values
  experiments::SpringPairSettings s;     // leap-frog, dt = 1e-3, 10 time units
  const auto r = experiments::run_motion(body, s, nullptr);
  check_explains(r.period_numeric, r.period_error, r.period_analytic);
  // Leap-frog's phase error is second order.
  CHECK(std::abs(r.period_order - 2.0) < 0.2);
}

TEST_CASE("exercise 2: the decay time's error estimate explains its difference from ln(10) m/kd",
          "[experiments][spring_pair]") {
  const scenes::TwoBodyDefinition body;
  experiments::SpringPairSettings s;
  s.decay_dts = {0.001, 0.01};
  const auto r = experiments::run_decay(body, s, nullptr, nullptr);
  REQUIRE(r.by_dt.size() == 2);
  for (const auto& p : r.by_dt) {
    INFO("dt = " << p.dt);
    check_explains(p.decay_time, p.decay_time_error, r.decay_time_analytic);
  }
}

TEST_CASE("exercise 2: the rotating spring's equilibrium length error explains its difference from the closed form",
          "[experiments][spring_pair]") {
  const scenes::TwoBodyDefinition body;
  experiments::SpringPairSettings s;
  const auto r = experiments::run_rotation(body, s, nullptr);
  check_explains(r.equilibrium_length_numeric, r.equilibrium_length_error, r.equilibrium_length_analytic);
}

TEST_CASE("exercise 2: an adaptive integrator's answers carry no step-halving estimate", "[experiments][spring_pair]") {
  // dopri5's dt is its output interval; its error is set by the tolerance, so halving dt would
  // measure the sampling, not the method: the error is 0 (printed "no error estimate").
  const scenes::TwoBodyDefinition body;
  experiments::SpringPairSettings s;
  s.integrator = IntegratorKind::dopri5;
  s.t_end = 3.0;
  const auto r = experiments::run_motion(body, s, nullptr);
  CHECK(r.period_error == 0.0);
  CHECK(std::abs(r.period_numeric - r.period_analytic) < 1e-4 * r.period_analytic);
}
