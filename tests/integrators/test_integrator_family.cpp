// The integrator family on the harmonic oscillator, which has closed-form answers: global-error
// convergence orders (with and without damping), bounded energy of the symplectic methods over
// 10^4 periods, RK4's slow energy decay, and each method's stability limit from stability.hpp
// checked against a direct run just below and just above it.
#include <springs/constants.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/model.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>

#include "support/oscillator.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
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

/// Least-squares change of a series over its length, relative to `scale`.
double fitted_change(const std::vector<double>& y, double scale) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = static_cast<double>(i);
    st += t;
    sy += y[i];
    stt += t * t;
    sty += t * y[i];
  }
  return (n * sty - st * sy) / (n * stt - st * st) * n / scale;
}

}  // namespace

TEST_CASE("Global error converges at each integrator's documented order on the oscillator",
          "[integrator][convergence]") {
  Oscillator osc;  // omega = 2, T = 10
  // Halving dt divides the error by 2^order up to the next term of the error expansion, one
  // power of dt smaller; its relative size is about omega dt, so the tolerances below are a few
  // times omega dt at the larger dt of each pair.
  SECTION("first order: symplectic Euler (its V^n is leap-frog's V^{n-1/2}, an O(dt) offset)") {
    for (double dt : {0.005, 0.0025}) CHECK_THAT(error_ratio<SymplecticEuler>(osc, dt), WithinAbs(2.0, 0.05));
  }
  SECTION("second order: velocity Verlet") {
    for (double dt : {0.01, 0.005}) CHECK_THAT(error_ratio<VelocityVerlet>(osc, dt), WithinAbs(4.0, 0.1));
  }
  SECTION("fourth order: RK4 and Forest-Ruth") {
    // RK4's next term is relative omega dt = 0.04 at dt = 0.02: 16 +- 0.5. Forest-Ruth's
    // leading error is symmetric in dt (the next term is dt^2 smaller): 16 +- 0.1.
    for (double dt : {0.02, 0.01}) CHECK_THAT(error_ratio<RungeKutta4>(osc, dt), WithinAbs(16.0, 0.5));
    for (double dt : {0.04, 0.02}) CHECK_THAT(error_ratio<ForestRuth>(osc, dt), WithinAbs(16.0, 0.1));
    // Still far above round-off (x ~ 1, 1e3 steps: ~1e-13) at the smallest dt.
    CHECK(global_error<RungeKutta4>(osc, 0.005) > 1e-11);
  }
  SECTION("first order: backward Euler") {
    // Its amplitude decays as e^{-omega^2 dt T/2}: relative size omega^2 dt T / 2 = 0.04 at
    // dt = 0.002 for the next term, so 2 +- 0.05.
    for (double dt : {0.002, 0.001}) CHECK_THAT(error_ratio<BackwardEuler>(osc, dt), WithinAbs(2.0, 0.05));
  }
  SECTION("with damping kd > 0, Verlet stays second order and leap-frog drops to first") {
    osc.kd = 0.5;  // gamma = 0.25: the amplitude falls to e^{-2.5} by T
    for (double dt : {0.01, 0.005}) {
      INFO("dt = " << dt);
      CHECK_THAT(error_ratio<VelocityVerlet>(osc, dt), WithinAbs(4.0, 0.1));
      CHECK_THAT(error_ratio<LeapFrog>(osc, dt), WithinAbs(2.0, 0.05));
      CHECK_THAT(error_ratio<RungeKutta4>(osc, 4 * dt), WithinAbs(16.0, 0.5));
      // Forest-Ruth's kicks take the damping force from the velocity they start from: order 1.
      CHECK_THAT(error_ratio<ForestRuth>(osc, 4 * dt), WithinAbs(2.0, 0.05));
      CHECK_THAT(error_ratio<BackwardEuler>(osc, dt / 5), WithinAbs(2.0, 0.05));
    }
  }
}

TEST_CASE("Symplectic integrators keep the oscillator's energy bounded, with no drift, over 10^4 periods",
          "[integrator][energy]") {
  const Oscillator osc;
  const double dt = 0.1;  // omega dt = 0.2
  const long steps = std::lround(1e4 * 2 * pi / osc.omega() / dt);
  const double h = osc.omega() * dt;
  // Each conserves a modified energy H + O(dt^p) exactly up to round-off, so the measured
  // energy error oscillates with a bounded amplitude of order h^p: symplectic Euler (p = 1)
  // h/2, Verlet (p = 2) h^2/8 with synchronised velocities, Forest-Ruth (p = 4) of order h^4.
  // Each bound is twice that leading term; the lower bounds show the error is really there.
  struct Case {
    const char* name;
    std::vector<double> e;
    double bound;
  };
  const std::vector<Case> cases = {{"symplectic-euler", energy_series<SymplecticEuler>(osc, dt, steps, 7), h},
                                   {"verlet", energy_series<VelocityVerlet>(osc, dt, steps, 7), h * h / 4},
                                   {"forest-ruth", energy_series<ForestRuth>(osc, dt, steps, 7), std::pow(h, 4)}};
  for (const auto& c : cases) {
    INFO(c.name);
    double worst = 0.0;
    for (double x : c.e) worst = std::max(worst, std::abs(x - osc.energy()) / osc.energy());
    CHECK(worst < c.bound);
    CHECK(worst > 0.05 * c.bound);
    // No drift: the fitted change over the run is below 1e-4 of the bounded oscillation's
    // amplitude bound (a bounded oscillation over 3e4 samples fits a change of ~1/N of it).
    CHECK_THAT(fitted_change(c.e, osc.energy()), WithinAbs(0.0, 1e-4 * c.bound));
  }
}

TEST_CASE("RK4's oscillator energy decays slowly, by exactly |R(i omega dt)|^2 per step", "[integrator][rk4][energy]") {
  const Oscillator osc;
  const double dt = 0.1;
  const long steps = std::lround(1e4 * 2 * pi / osc.omega() / dt);
  const auto e = energy_series<RungeKutta4>(osc, dt, steps, steps);
  // RK4 multiplies the complex amplitude x - L + i v/omega by R(z) = 1 + z + z^2/2 + z^3/6 +
  // z^4/24 at z = i omega dt, so the energy by |R|^2 = 1 - h^6/72 + h^8/576 each step:
  // 0.99999911 at h = 0.2, a loss of 24 % over 10^4 periods (3.1e5 steps). Round-off adds
  // ~1e-16 per step: 1e-9 relative is a wide margin.
  const double h = osc.omega() * dt;
  const double per_step = 1.0 - std::pow(h, 6) / 72.0 + std::pow(h, 8) / 576.0;
  CHECK_THAT(e.back() / e.front(), WithinRel(std::pow(per_step, static_cast<double>(steps)), 1e-9));
  CHECK(e.back() < 0.8 * e.front());
}

TEST_CASE("Stability limits of every integrator match their closed forms", "[stability]") {
  const double omega = 2.0;
  // The scan-and-bisect converges to 1e-12; the amplification matrix's eigenvalues near a
  // double eigenvalue err by ~sqrt(eps), so 1e-6 is a safe tolerance.
  CHECK_THAT(stable_time_step<LeapFrog>(omega, 0.0), WithinRel(2.0 / omega, 1e-6));
  CHECK_THAT(stable_time_step<SymplecticEuler>(omega, 0.0), WithinRel(2.0 / omega, 1e-6));
  CHECK_THAT(stable_time_step<VelocityVerlet>(omega, 0.0), WithinRel(2.0 / omega, 1e-6));
  CHECK_THAT(stable_time_step<RungeKutta4>(omega, 0.0), WithinRel(2.0 * std::sqrt(2.0) / omega, 1e-6));
  CHECK(stable_time_step<ExplicitEuler>(omega, 0.0) == 0.0);
  CHECK(std::isinf(stable_time_step<BackwardEuler>(omega, 0.0)));
  for (double c : {0.1, 1.0, 3.0}) {
    INFO("c = " << c);
    CHECK_THAT(stable_time_step<LeapFrog>(omega, c),
               WithinRel((-c + std::sqrt(c * c + 4 * omega * omega)) / (omega * omega), 1e-6));
    CHECK_THAT(stable_time_step<ExplicitEuler>(omega, c), WithinRel(c / (omega * omega), 1e-6));
  }
  // Overdamped (omega = 0): the real-axis limits, 2/c for the Euler-like kicks and the root
  // 2.78529 of |1 - z + z^2/2 - z^3/6 + z^4/24| = 1 for RK4.
  CHECK_THAT(stable_time_step<LeapFrog>(0.0, 4.0), WithinRel(0.5, 1e-6));
  CHECK_THAT(stable_time_step<RungeKutta4>(0.0, 4.0), WithinRel(2.785293563 / 4.0, 1e-6));
}

TEMPLATE_TEST_CASE("The predicted stability limit separates bounded from growing runs", "[stability][integrator]",
                   LeapFrog, SymplecticEuler, VelocityVerlet, RungeKutta4, ForestRuth, ExplicitEuler) {
  // Undamped, underdamped and overdamped stiffest modes (c = kd/m against 2 omega = 4).
  for (double kd : {0.0, 1.0, 6.0}) {
    Oscillator osc;
    osc.kd = kd;
    const double limit = stable_time_step<TestType>(osc.omega(), osc.damping_rate());
    INFO(TestType::name << ", kd = " << kd << ": limit " << limit);
    if (limit == 0.0) continue;  // explicit Euler undamped: unstable at every dt
    // Below the limit every eigenvalue has |z| < 1; near the boundary they can be close to a
    // double one, where the amplitude still swings (leap-frog's synchronised reading), so the
    // bound is loose: 20 A. At 1.01 times the limit |z| - 1 is 1e-2 or more for a double root
    // (it grows as the square root of the distance), and smallest for explicit Euler's simple
    // root: |z|^2 = 1 + omega^2 dt (dt - c/omega^2) = 1.0025, so 10^4 steps grow it e^{12} times.
    CHECK(peak_amplitude<TestType>(osc, 0.99 * limit, 10000) < 20.0);
    CHECK(peak_amplitude<TestType>(osc, 1.01 * limit, 10000) >= 1e3);
  }
}
