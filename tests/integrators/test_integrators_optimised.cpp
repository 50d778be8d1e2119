// The optimised symplectic compositions (Blanes-Moan orders 4 and 6) and the Dormand-Prince
// 5(4) pair, fixed-step and adaptive: measured convergence orders against the oscillator's
// closed form, bounded energy over 10^4 periods, stability limits from the amplification
// matrix against direct runs, the adaptive method's tolerance on the oscillator and on the
// rotating spring's circular orbit, its deterministic step sequence and its contact handling.
#include <springs/constants.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/model.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/scenes/three_particles.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>

#include "support/oscillator.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using springs::testing::energy_series;
using springs::testing::error_ratio;
using springs::testing::global_error;
using springs::testing::Oscillator;
using springs::testing::peak_amplitude;

namespace {

/// Runs the adaptive integrator on `model` with outputs every `out` to time T; returns the
/// largest |observed - expected(t)| over all outputs.
template <class M, class I, class Expected>
double adaptive_worst_error(M& model, I& integrator, double out, double T, Expected&& error_at) {
  RunSettings rs;
  rs.dt = out;
  rs.steps = std::lround(T / out);
  double worst = 0.0;
  run(model, integrator, rs, [&](long, double t) {
    worst = std::max(worst, error_at(t));
    return true;
  });
  return worst;
}

/// Runs the ex3 sliding object (springs, gravity, damping, circle contacts: every part of the
/// control) with an adaptive integrator at tol 1e-6 for `outputs` output intervals of 0.01,
/// calling sample(model) at each.
template <class I, class Sample>
void slide_adaptive(I& integrator, long outputs, Sample&& sample) {
  auto model = scenes::make_sliding_object({});
  integrator.absolute_tolerance = integrator.relative_tolerance = 1e-6;
  RunSettings rs;
  rs.dt = 0.01;
  rs.steps = outputs;
  run(model, integrator, rs, [&](long, double) {
    sample(static_cast<const decltype(model)&>(model));
    return true;
  });
}

}  // namespace

TEST_CASE("Blanes-Moan compositions converge at orders 4 and 6, Dormand-Prince at fixed step at order 5",
          "[integrator][convergence][optimised]") {
  const Oscillator osc;  // omega = 2, T = 10
  // Symmetric methods: the error expansion has only even powers after the leading one, so the
  // ratio is 2^p (1 + O((omega dt)^2)); measured deviations are 0.7 % (order 4, omega dt = 0.2)
  // and 0.2 % (order 6, omega dt = 0.4): the bounds below are 2-4 times those.
  for (double dt : {0.1, 0.05}) CHECK_THAT(error_ratio<BlanesMoan4>(osc, dt), WithinAbs(16.0, 0.3));
  for (double dt : {0.2, 0.1}) CHECK_THAT(error_ratio<BlanesMoan6>(osc, dt), WithinAbs(64.0, 1.0));
  // The 5(4) pairs at fixed step. Their principal (h^5) error is small by design, so the next
  // term is large at these steps: for Dormand-Prince, R(z) = sum_{k<=5} z^k/k! + z^6/600 gives
  // the local error z^6/3600 (1 - 1.71 z) at z = i omega dt, an amplitude error followed by a
  // phase error one power higher. So e(dt) = C h^5 (1 + k h), and the ratio r(h) = e(h)/e(h/2)
  // = 32 (1 + x)/(1 + x/2), x = k h. Fitting x to r at one dt predicts r at dt/2:
  // 32 (1 + x/2)/(1 + x/4). With order 4 or 6 the fit would be off by 16 or more. The
  // model leaves out O(x^2) terms: measured deviations 0.3 (dopri5) and 0.3 (tsit5), allowed 1.
  const auto predicted_next_ratio = [](double r) {
    const double x = (r / 32.0 - 1.0) / (1.0 - r / 64.0);
    return 32.0 * (1.0 + 0.5 * x) / (1.0 + 0.25 * x);
  };
  const double dopri = error_ratio<DormandPrince5Fixed>(osc, 0.1);
  CHECK_THAT(error_ratio<DormandPrince5Fixed>(osc, 0.05), WithinAbs(predicted_next_ratio(dopri), 1.0));
  const double tsit = error_ratio<Tsitouras5Fixed>(osc, 0.05);
  CHECK_THAT(error_ratio<Tsitouras5Fixed>(osc, 0.025), WithinAbs(predicted_next_ratio(tsit), 1.0));
  // Tsitouras's smaller principal error: 3 to 4 times below Dormand-Prince at the same dt
  // (measured 3.3 and 4.7 at dt = 0.1 and 0.025).
  for (double dt : {0.1, 0.025}) CHECK(global_error<Tsitouras5Fixed>(osc, dt) < 0.5 * global_error<DormandPrince5Fixed>(osc, dt));
  // Still far above round-off (~1e-13 over 10^3 steps) at the smallest dt of each pair
  // (2.8e-11, 2.5e-10 and 1.2e-12 at 1250 steps).
  CHECK(global_error<BlanesMoan6>(osc, 0.1) > 1e-12);
  CHECK(global_error<DormandPrince5Fixed>(osc, 0.025) > 1e-11);
  CHECK(global_error<Tsitouras5Fixed>(osc, 0.0125) > 1e-12);
}

TEST_CASE("Blanes-Moan order 4 beats Forest-Ruth at equal force evaluations", "[integrator][optimised]") {
  const Oscillator osc;
  // Equal work: Blanes-Moan takes 6 evaluations per step, Forest-Ruth 3, so twice the step.
  // Both errors are C h^4 (orders checked above); their published effective errors differ by
  // more than a factor 100 at equal work (Blanes & Moan 2002, Table 2). Measured: 270.
  for (double dt : {0.2, 0.1}) {
    INFO("dt = " << dt);
    CHECK(global_error<ForestRuth>(osc, 0.5 * dt) > 100.0 * global_error<BlanesMoan4>(osc, dt));
  }
}

TEST_CASE("Blanes-Moan compositions keep the oscillator's energy bounded over 10^4 periods",
          "[integrator][energy][optimised]") {
  const Oscillator osc;
  const double dt = 0.1;  // omega dt = 0.2
  const long steps = std::lround(1e4 * 2 * pi / osc.omega() / dt);
  const double h = osc.omega() * dt;
  // A symplectic method of order p conserves a modified energy H + O(h^p) up to round-off, so
  // the energy error stays bounded, of order C h^p; the constants C are small for these
  // methods (their global errors above are 4500 and 10^5 times Forest-Ruth's): bounds h^4/100
  // and h^6/100, i.e. at most 1.6e-5 and 6.4e-7 (measured 4e-8 and 8e-11).
  struct Case {
    const char* name;
    std::vector<double> e;
    double bound;
  };
  const std::vector<Case> cases = {{"blanes-moan4", energy_series<BlanesMoan4>(osc, dt, steps, 7), std::pow(h, 4) / 100},
                                   {"blanes-moan6", energy_series<BlanesMoan6>(osc, dt, steps, 7), std::pow(h, 6) / 100}};
  for (const auto& c : cases) {
    INFO(c.name);
    double worst = 0.0;
    for (double x : c.e) worst = std::max(worst, std::abs(x - osc.energy()) / osc.energy());
    CHECK(worst < c.bound);
    // No drift: the mean of the last tenth equals the mean of the first tenth to 1e-3 of the
    // bound (a secular drift of the size of the bound over the run would show as 0.9 bound).
    const std::size_t tenth = c.e.size() / 10;
    double first = 0.0, last = 0.0;
    for (std::size_t i = 0; i < tenth; ++i) {
      first += c.e[i];
      last += c.e[c.e.size() - 1 - i];
    }
    CHECK(std::abs(last - first) / static_cast<double>(tenth) / osc.energy() < 1e-3 * c.bound + 1e-14);
  }
}

TEST_CASE("Stability limits of the new methods from their amplification matrices", "[stability][optimised]") {
  // Documented in blanes_moan.hpp, dormand_prince.hpp and stability.hpp; scan-and-bisect to
  // 1e-12, documented to 4 digits: 1e-3 relative.
  CHECK_THAT(stable_time_step<BlanesMoan4>(1.0, 0.0), WithinRel(5.027, 1e-3));
  CHECK_THAT(stable_time_step<BlanesMoan6>(1.0, 0.0), WithinRel(9.074, 1e-3));
  CHECK_THAT(stable_time_step<DormandPrince5Fixed>(1.0, 0.0), WithinRel(0.997, 1e-3));
  CHECK_THAT(stable_time_step<DormandPrince5Fixed>(0.0, 1.0), WithinRel(3.307, 1e-3));
  CHECK_THAT(stable_time_step<Tsitouras5Fixed>(1.0, 0.0), WithinRel(0.478, 1e-3));
  CHECK_THAT(stable_time_step<Tsitouras5Fixed>(0.0, 1.0), WithinRel(3.507, 1e-3));
  // The tableaus' stiffness caps are the real-axis ends of these regions (to 1 %).
  CHECK_THAT(detail::DormandPrince54Tableau::stability_radius, WithinRel(stable_time_step<DormandPrince5Fixed>(0.0, 1.0), 0.01));
  CHECK_THAT(detail::Tsitouras54Tableau::stability_radius, WithinRel(stable_time_step<Tsitouras5Fixed>(0.0, 1.0), 0.01));
  // The adaptive methods keep their own internal step stable: any output interval is allowed.
  CHECK(std::isinf(stable_time_step<DormandPrince5>(1.0, 0.0)));
  CHECK(std::isinf(stable_time_step(IntegratorKind::dopri5, 1.0, 0.0)));
  CHECK(std::isinf(stable_time_step(IntegratorKind::tsit5, 1.0, 0.0)));
}

TEMPLATE_TEST_CASE("The compositions' predicted limit separates bounded from growing runs",
                   "[stability][integrator][optimised]", BlanesMoan4, BlanesMoan6) {
  const Oscillator osc;  // undamped: the scenes these methods are for
  const double limit = stable_time_step<TestType>(osc.omega(), 0.0);
  INFO(TestType::name << ": limit " << limit);
  // As for the other integrators (test_integrator_family.cpp): bounded (< 20 A) at 0.99 of
  // the limit, past 1e3 A within 10^4 steps at 1.01 of it.
  CHECK(peak_amplitude<TestType>(osc, 0.99 * limit, 10000) < 20.0);
  CHECK(peak_amplitude<TestType>(osc, 1.01 * limit, 10000) >= 1e3);
}

TEMPLATE_TEST_CASE("Adaptive 5(4) pairs meet their tolerance on the oscillator at every output time",
                   "[integrator][adaptive]", DormandPrince5, Tsitouras5) {
  const Oscillator osc;
  const double T = 10.0;
  std::vector<double> errors;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    INFO("tol = " << tol);
    auto model = osc.model();
    TestType integrator;
    integrator.absolute_tolerance = integrator.relative_tolerance = tol;
    // Outputs every 0.01: most come from the dense output, between accepted steps.
    const double worst = adaptive_worst_error(model, integrator, 0.01, T,
                                              [&](double t) { return std::abs(model.system.x(1, 0) - osc.x(t)); });
    const auto& st = integrator.statistics();
    // Each accepted step's local error is at most tol (atol + rtol |y|) <= tol (1 + 1.3) in the
    // scaled norm (|x| <= 1.3, |v| <= 0.6); local errors add up at most linearly over the
    // accepted steps, and the dense output (order 4) errs by less than a step's error bound.
    CHECK(worst <= tol * 2.3 * static_cast<double>(st.accepted + 1));
    CHECK(st.accepted > 0);
    CHECK(st.accepted < 2000);  // dopri5 366, tsit5 323 at 1e-10
    // 6 force evaluations per attempted step (FSAL) plus start(): 1 + Hairer's first-step
    // estimate.
    CHECK(st.force_evaluations == 6 * (st.accepted + st.rejected) + 2);
    errors.push_back(worst);
  }
  // Tolerance proportionality: global error ~ tol^{5/5} for a 5(4) pair in local extrapolation
  // (the fifth-order solution carried, the fourth-order error controlled); per factor 100 in
  // tol the error falls 100 times, measured 110-130; allowed 30 to 300.
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    CHECK(errors[i] / errors[i + 1] > 30.0);
    CHECK(errors[i] / errors[i + 1] < 300.0);
  }
}

TEMPLATE_TEST_CASE("Adaptive 5(4) pairs meet their tolerance on the rotating spring's circular orbit",
                   "[integrator][adaptive][two_body]", DormandPrince5, Tsitouras5) {
  // Two unit masses at separation l on a spring (ks = 10, L = 1), each moving at v = omega l/2
  // perpendicular to it: with ks (l - L) = mu l omega^2 (mu = 1/2) the spring's tension is the
  // centripetal force and the orbit is exactly circular: x_2 - x_1 = l (cos omega t, sin omega t).
  scenes::TwoBodyDefinition d;
  d.separation = 1.5;
  const double omega = std::sqrt(d.ks * (d.separation - d.rest_length) / (0.5 * d.mass * d.separation));
  d.speed = omega * d.separation / 2.0;
  for (double tol : {1e-5, 1e-9}) {
    INFO("tol = " << tol);
    auto model = scenes::make_two_body(d);
    TestType integrator;
    integrator.absolute_tolerance = integrator.relative_tolerance = tol;
    const double worst = adaptive_worst_error(model, integrator, 0.05, 10.0, [&](double t) {
      const Vector2 expected(d.separation * std::cos(omega * t), d.separation * std::sin(omega * t));
      return (Vector2(model.system.x.row(1) - model.system.x.row(0)) - expected).norm();
    });
    // As on the oscillator: local errors <= tol (1 + |y|), |y| <= 2, summed over the steps;
    // the relative position takes two particles' errors: factor 2.
    CHECK(worst <= 2.0 * tol * 3.0 * static_cast<double>(integrator.statistics().accepted + 1));
    CHECK(worst > 0.0);
  }
}

TEMPLATE_TEST_CASE("Adaptive 5(4) pairs take the same steps, to the bit, on the same inputs", "[integrator][adaptive]",
                   DormandPrince5, Tsitouras5) {
  const auto run_once = [](std::vector<double>& states, AdaptiveStatistics& stats) {
    TestType integrator;
    slide_adaptive(integrator, 100, [&](const scenes::SlidingObjectModel& model) {
      states.insert(states.end(), model.system.x.data(), model.system.x.data() + model.system.x.size());
      states.insert(states.end(), model.system.v.data(), model.system.v.data() + model.system.v.size());
    });
    stats = integrator.statistics();
  };
  std::vector<double> a, b;
  AdaptiveStatistics sa, sb;
  run_once(a, sa);
  run_once(b, sb);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  CHECK(sa.accepted == sb.accepted);
  CHECK(sa.rejected == sb.rejected);
  CHECK(sa.force_evaluations == sb.force_evaluations);
}

TEMPLATE_TEST_CASE("Adaptive 5(4) pairs resolve contacts on the output grid and report them", "[integrator][adaptive]",
                   DormandPrince5, Tsitouras5) {
  TestType integrator;
  double sum = 0.0;
  slide_adaptive(integrator, 200, [&](const scenes::SlidingObjectModel& model) { sum += model.system.x.sum(); });
  const auto& st = integrator.statistics();
  INFO("accepted " << st.accepted << ", contact steps " << st.contact_steps << ", contact rejections "
                   << st.contact_rejected << ", largest step " << st.largest_step);
  // The object rests on the circles: contacts happen, and every step that ends in one is at
  // most the output interval (steps in which a contact appeared were rejected and retried).
  CHECK(st.contact_steps > 0);
  CHECK(st.accepted >= st.contact_steps);
  CHECK(st.largest_contact_step <= 0.01 * (1.0 + 1e-12));
  CHECK(st.force_evaluations > 0);
  CHECK(std::isfinite(sum));
}

TEMPLATE_TEST_CASE("Adaptive 5(4) pairs stop with a clear error on ex1's random force", "[integrator][adaptive]",
                   DormandPrince5, Tsitouras5) {
  // The random force is drawn afresh at every evaluation: no step size meets a tolerance, so the
  // step shrinks until max_steps_per_output (here 1000) and the run stops, naming the cause.
  auto model = scenes::make_three_particles({});
  TestType integrator;
  integrator.max_steps_per_output = 1000;
  RunSettings rs;
  rs.dt = 0.1;
  rs.steps = 10;
  CHECK_THROWS_AS(run(model, integrator, rs, [](long, double) { return true; }), SimulationError);
  CHECK_THROWS_WITH(run(model, integrator, rs, [](long, double) { return true; }),
                    Catch::Matchers::Contains("not smooth in time") && Catch::Matchers::Contains("fixed-step"));
}

TEST_CASE("The new integrators are chosen by name; the fixed-step list leaves the adaptive ones out", "[integrator]") {
  CHECK(parse_integrator("blanes-moan4") == IntegratorKind::blanes_moan4);
  CHECK(parse_integrator("blanes-moan6") == IntegratorKind::blanes_moan6);
  CHECK(parse_integrator("dopri5") == IntegratorKind::dopri5);
  CHECK(parse_integrator("tsit5") == IntegratorKind::tsit5);
  CHECK(with_integrator(IntegratorKind::blanes_moan6, [](auto i) { return decltype(i)::order; }) == 6);
  const auto fixed = fixed_step_integrator_names();
  CHECK(fixed.size() + 2 == integrator_names().size());
  CHECK(std::find(fixed.begin(), fixed.end(), "tsit5") == fixed.end());
  CHECK(std::find(fixed.begin(), fixed.end(), "blanes-moan4") != fixed.end());
}
