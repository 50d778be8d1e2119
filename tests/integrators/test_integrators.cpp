// Leap-frog and explicit Euler on systems with closed-form answers: the harmonic oscillator
// (one spring on a fixed particle), conservation laws of free spring systems, time reversal.
#include <springs/constants.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/model.hpp>
#include <springs/simulation.hpp>

#include "support/oscillator.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using springs::testing::energy_series;
using springs::testing::global_error;
using springs::testing::Oscillator;

namespace {

template <int Dim>
using SpringModel = Model<Dim, ForceSet<SpringForce>>;


}  // namespace

TEMPLATE_TEST_CASE_SIG("Leap-frog keeps the oscillator's energy bounded with no secular drift over 10^4 periods",
                       "[integrator][leapfrog][energy]", ((int Dim), Dim), 2, 3) {
  const Oscillator osc;
  const double dt = 0.05;  // omega dt = 0.1
  const long per_period = std::lround(2 * pi / osc.omega() / dt);
  const long periods = 10000;
  auto model = osc.model<Dim>();
  const auto e = energy_series(model, LeapFrog{}, dt, per_period * periods, 7);
  // Leap-frog conserves a modified energy; the energy measured with the synchronised velocity
  // v_n = (v_{n-1/2} + v_{n+1/2})/2 differs from it by a bounded oscillation of relative size
  // (omega dt)^2 / 4 = 2.5e-3. Bound it by (omega dt)^2 / 2.
  const double bound = 0.5 * std::pow(osc.omega() * dt, 2);
  double worst = 0.0;
  for (double x : e) worst = std::max(worst, std::abs(x - osc.energy()) / osc.energy());
  CHECK(worst < bound);
  CHECK(worst > 0.1 * bound);  // the error is really of that order: the check can fail
  // No drift: the least-squares slope of E(t) times the run's length is below 1e-6 E. A
  // bounded oscillation of relative amplitude a over N periods gives a fitted change of about
  // a/N = 2.5e-7; Euler at the same dt would change the energy by a factor e^{omega^2 dt T}.
  double st = 0, se = 0, stt = 0, ste = 0;
  const double n = static_cast<double>(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double t = static_cast<double>(i);
    st += t;
    se += e[i];
    stt += t * t;
    ste += t * e[i];
  }
  const double slope = (n * ste - st * se) / (n * stt - st * st);  // per sample
  CHECK_THAT(slope * n / osc.energy(), WithinAbs(0.0, 1e-6));
}

TEST_CASE("Explicit Euler's oscillator energy grows by exactly (1 + omega^2 dt^2) per step",
          "[integrator][euler][energy]") {
  const Oscillator osc;
  const double dt = 0.01;
  const long steps = 5000;
  auto model = osc.model<2>();
  const auto e = energy_series(model, ExplicitEuler{}, dt, steps, steps);
  REQUIRE(e.size() == 2);
  // Euler's update matrix [[1, dt], [-omega^2 dt, 1]] multiplies the energy
  // (v^2 + omega^2 x^2)/2 by 1 + omega^2 dt^2 each step; here (1.0004)^5000 = 7.39.
  const double expected = std::pow(1.0 + std::pow(osc.omega() * dt, 2), steps);
  CHECK_THAT(e.back() / e.front(), WithinRel(expected, 1e-9));
  CHECK(e.back() > 7.0 * e.front());
}

TEST_CASE("Global error converges at order 2 for leap-frog and order 1 for explicit Euler",
          "[integrator][convergence]") {
  const Oscillator osc;
  const double T = 10.0;
  // Halving dt divides the error by 2^order, up to the next term of the error expansion.
  // Leap-frog: relative size (omega dt)^2 <= 4e-4 at dt <= 0.01, so the ratio is 4 +- 0.1.
  for (double dt : {0.01, 0.005}) {
    const double ratio = global_error<LeapFrog>(osc, dt, T) / global_error<LeapFrog>(osc, dt / 2, T);
    INFO("leap-frog, dt = " << dt << ": error ratio " << ratio);
    CHECK_THAT(ratio, WithinAbs(4.0, 0.1));
  }
  // Euler: its amplitude grows by e^{omega^2 dt T / 2}, so the next term is of relative size
  // omega^2 dt T / 2 = 0.04 at dt = 0.002: the ratio is 2 +- 0.05 for dt <= 0.002.
  for (double dt : {0.002, 0.001}) {
    const double ratio = global_error<ExplicitEuler>(osc, dt, T) / global_error<ExplicitEuler>(osc, dt / 2, T);
    INFO("Euler, dt = " << dt << ": error ratio " << ratio);
    CHECK_THAT(ratio, WithinAbs(2.0, 0.05));
  }
}

namespace {

/// Three particles of different masses joined by three springs, off rest length and moving:
/// a closed system with nothing but central pair forces.
template <int Dim>
SpringModel<Dim> triangle() {
  SpringModel<Dim> m;
  m.system.resize(3, 1.0);
  m.system.set_mass(1, 2.0);
  m.system.set_mass(2, 0.5);
  m.system.x.row(0).setZero();
  m.system.x(1, 0) = 1.3;
  m.system.x(2, 1) = 0.8;
  m.system.v(0, 1) = 0.7;
  m.system.v(1, 0) = -0.4;
  m.system.v(2, 0) = 0.9;
  if constexpr (Dim == 3) {
    m.system.x(2, 2) = 0.3;
    m.system.v(1, 2) = 0.5;
  }
  m.forces.template get<SpringForce>().springs =
      SpringList::build(3, {Spring{0, 1, 1.0, 30.0, 0.0}, Spring{1, 2, 1.1, 20.0, 0.0}, Spring{0, 2, 0.9, 25.0, 0.0}});
  return m;
}

double magnitude(double x) { return std::abs(x); }
double magnitude(const Vector3& x) { return x.norm(); }

}  // namespace

TEMPLATE_TEST_CASE_SIG("Leap-frog conserves linear and angular momentum of a free spring system to round-off",
                       "[integrator][leapfrog][momentum]", ((int Dim), Dim), 2, 3) {
  auto model = triangle<Dim>();
  LeapFrog integrator;
  const double dt = 1e-3;
  integrator.start(model, dt);
  // In the half-step form P = sum m v_{n-1/2} and J = sum m x_n x v_{n-1/2} (about the centre of
  // mass) are conserved exactly in exact arithmetic: the kick adds sum f = 0 and the torque of
  // central pair forces, sum x_n x f_n = 0; the drift adds dt v_{n+1/2} x v_{n+1/2} = 0.
  const Vector<Dim> p0 = model.system.linear_momentum();
  const auto j0 = model.system.angular_momentum();
  for (int n = 0; n < 20000; ++n) integrator.step(model, dt);
  // Round-off: each step adds about 1e-16 relative error; 2e4 steps as a random walk give ~1e-14.
  CHECK((model.system.linear_momentum() - p0).norm() < 1e-12);
  CHECK(magnitude(model.system.angular_momentum() - j0) < 1e-12 * magnitude(j0));
  CHECK(magnitude(j0) > 0.1);
}

TEMPLATE_TEST_CASE_SIG("Undamped leap-frog is time-reversible to round-off", "[integrator][leapfrog][reversibility]",
                       ((int Dim), Dim), 2, 3) {
  auto model = triangle<Dim>();
  const Matrix<Dim> x0 = model.system.x;
  const Matrix<Dim> v0 = model.system.v;
  LeapFrog integrator;
  const double dt = 2e-3;
  const int n = 5000;
  integrator.start(model, dt);
  for (int i = 0; i < n; ++i) integrator.step(model, dt);
  CHECK((model.system.x - x0).norm() > 0.1);  // it really went somewhere
  // Reverse the synchronised velocity v_N and start again: the half-step velocity becomes
  // -v_{N+1/2}, and each step then retraces one step of the forward run.
  Matrix<Dim> v_n(3, Dim);
  integrator.synchronized_velocity(model.system, dt, v_n);
  model.system.v = -v_n;
  integrator.start(model, dt);
  for (int i = 0; i < n; ++i) integrator.step(model, dt);
  integrator.synchronized_velocity(model.system, dt, v_n);
  // Leap-frog is reversible in exact arithmetic; round-off grows at most linearly with the
  // number of steps here (1e4 steps * 1e-16 * a chaotic-free amplification of order 10).
  CHECK((model.system.x - x0).norm() < 1e-10);
  CHECK((v_n + v0).norm() < 1e-10);
}

TEST_CASE("Integrators are chosen by name and report their order", "[integrator]") {
  CHECK(parse_integrator("leapfrog") == IntegratorKind::leapfrog);
  CHECK(parse_integrator("euler") == IntegratorKind::euler);
  CHECK_THROWS_WITH(parse_integrator("rk5"), Catch::Matchers::Contains("unknown integrator 'rk5'") &&
                                                 Catch::Matchers::Contains("leapfrog, euler"));
  CHECK(with_integrator(IntegratorKind::leapfrog, [](auto i) { return decltype(i)::order; }) == 2);
  CHECK(with_integrator(IntegratorKind::euler, [](auto i) { return decltype(i)::order; }) == 1);
}
