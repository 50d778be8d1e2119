// Exercises 3 and 4: the sliding experiment, its energy and friction, and its time step.
#include <springs/analysis/friction.hpp>
#include <springs/colliders/circle_surface.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/random.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// The experiment the apps run (leap-frog, dt fixed, no substeps), with exercise 3's settings.
experiments::SlideOutcome<2> slide(const scenes::SlidingObjectDefinition& d, double dt, double t_end) {
  experiments::SlideSettings s;
  s.step.dt = dt;
  s.step.substeps = 1;
  s.t_end = t_end;
  return experiments::run_slide<2, CircleSurface>(d, s, experiments::plan_slide_time_step<2, CircleSurface>(d, s));
}

}  // namespace

TEST_CASE("Same seed gives the same surface and run, and different seeds different surfaces", "[circle_surface][sliding]") {
  CircleSurfaceDefinition a, b;
  a.seed = 1;
  b.seed = 2;
  const auto sa = make_circle_surface(a);
  CHECK(make_circle_surface(a).centre_x == sa.centre_x);
  CHECK(make_circle_surface(b).centre_x != sa.centre_x);
  // Gaps are R (1 + 0.1 N(0,1)): none is off by more than 6 sd.
  for (std::size_t k = 1; k < sa.centre_x.size(); ++k) CHECK(std::abs(sa.centre_x[k] - sa.centre_x[k - 1] - 1.0) < 0.6);

  scenes::SlidingObjectDefinition d;
  const auto r1 = slide(d, 0.002, 2.0);
  const auto r2 = slide(d, 0.002, 2.0);
  // Bit for bit: same numbers, same order of operations.
  CHECK(r1.final.total() == r2.final.total());
  CHECK(r1.impulse == r2.impulse);
  CHECK(r1.friction.mu == r2.friction.mu);
  d.surface.seed = 2;
  CHECK(slide(d, 0.002, 2.0).impulse != r1.impulse);
}

TEST_CASE("Exercise 3 with kd = 0 keeps the total energy", "[sliding][energy]") {
  scenes::SlidingObjectDefinition d;  // the exercise's values, v0 = 5
  const auto r = slide(d, 0.002, 10.0);
  REQUIRE(r.run.time > 1.0);  // it slid for a while before leaving the 16 circles
  REQUIRE(r.end == "left_surface");
  // Collisions are elastic and kd = 0, so only the integrator and the contact rule change E_tot.
  // Leap-frog keeps a shadow energy within O((omega_max dt)^2) = (26.8 x 0.002)^2 = 2.9e-3 of
  // the vibrational energy, which stays below 15 % of the initial kinetic energy E_k0 here; a
  // mirror move (the exercise's rule) changes the potential by about m g v_n dt, the split step
  // (the default) errs by O(dt^2) per contact. Together at most about 5e-4 E_k0, so the bound
  // 2e-3 E_k0 has a margin of 4.
  CHECK(r.max_energy_drift < 2e-3 * r.initial.kinetic);
  // The ledger keeps the same books: E(t) - E(0) at every dt, relative to E(0).
  CHECK(r.ledger.balance() == std::string("E(t) - E(0)"));
  CHECK(r.ledger.max_relative_residual() * r.ledger.initial() == Approx(r.max_energy_drift).epsilon(1e-12));
  CHECK(r.ledger.kept());
  CHECK(r.ledger.samples() == std::lround(r.run.time / 0.002) + 1);
}

TEST_CASE("The slide's energy books with damping close to the trapezoid rule's second order", "[sliding][energy][ledger]") {
  // A damped object spinning in free space (g = 0, well above the floor: no contact): the spin
  // stretches the springs, the damping (kd = 1) takes the vibration's energy. The same
  // trajectory (integrator step h = 5e-4) is booked at intervals I = 0.04, 0.02, 0.01 (dt with
  // 80, 40, 20 substeps), so the dissipated tallies differ by the trapezoid rule's error alone:
  // by Euler-Maclaurin D(I) - D_exact = (I^2/12) (P'(T) - P'(0)) + O(I^4), so
  // (D(I) - D(I/2)) / (D(I/2) - D(I/4)) = 4, order 2 (measured: log2 = 2.09 at T = 5; 0.15 allows
  // for the O(I^4) term and fails first order by far).
  const auto books = [](double interval) {
    scenes::SlidingObjectDefinition d;
    d.g = 0.0;
    d.v0 = 0.0;
    d.spin = 3.0;
    d.kd = 1.0;
    d.drop_height = 5.0;  // the corners sweep 3.8 from the centre; the floor is 6.5 below it
    experiments::SlideSettings s;
    s.step.dt = interval;
    s.step.substeps = std::lround(interval / 5e-4);
    s.t_end = 5.0;
    return experiments::run_slide<2, CircleSurface>(d, s, experiments::plan_slide_time_step<2, CircleSurface>(d, s));
  };
  const auto coarse = books(0.04), middle = books(0.02), fine = books(0.01);
  REQUIRE(fine.contacts == 0);
  REQUIRE(fine.run.time == Approx(5.0));
  CHECK(fine.ledger.dissipative());
  CHECK(fine.ledger.balance() == std::string("E(t) + dissipated(t) - E(0)"));
  const double order = std::log2((coarse.ledger.dissipated() - middle.ledger.dissipated()) /
                                 (middle.ledger.dissipated() - fine.ledger.dissipated()));
  CHECK(order == Approx(2.0).margin(0.15));
  // The dissipated energy is the energy lost: what is left of the residual is leap-frog's, whose
  // damping force F(X^n, V^{n-1/2}) sees velocities half a step old. For a vibration at omega
  // the power kd sdot^2 it applies is then off by at most 2 kd |sdot| |sddot| h/2 = omega h P,
  // so the books close to omega_max h D = 26.8 x 5e-4 x 131 = 1.75 (measured: 0.037); a power
  // booked at the wrong velocities (the half-step ones) or counted twice would be off by O(D).
  const double bound = fine.step.estimate.omega_max * 5e-4 * fine.ledger.dissipated();
  CHECK(fine.ledger.dissipated() > 0.1 * fine.ledger.initial());  // the damping did take energy
  CHECK(std::abs(fine.ledger.residual()) < bound);
  CHECK(fine.ledger.kept());
}

TEST_CASE("A smooth surface (two huge circles) gives a friction coefficient close to 0", "[sliding][friction]") {
  scenes::SlidingObjectDefinition d;
  d.surface.count = 2;
  d.surface.radius = 1e4;
  d.surface.noise = 0.0;
  const auto r = slide(d, 0.002, 4.0);
  const auto& f = r.friction;
  REQUIRE(f.fit.points > 1000);
  // On a circle of radius R the surface under the object, at distance x from the top, slopes by
  // x/R; gravity along it changes vx_cm by g x/R. The object starts with its centre 3.5 past the
  // top and moves at most 5 x 4 = 20, so x <= 23.5, |a| <= 23.5/1e4 g and |mu| <= 2.4e-3; the
  // rough surface gives mu ~ 0.15.
  CHECK(std::abs(f.mu) < 2.4e-3);
}

TEST_CASE("Part b's time step sits at the leap-frog limit of the damped springs, and the limit is real",
          "[sliding][stability]") {
  scenes::SlidingObjectDefinition d;
  d.g = 10.0;
  d.ks = 1000.0;
  d.kd = 50.0;
  d.surface.radius = 0.75;
  d.v0 = 10.0;
  const auto est = scenes::sliding_object_stability(scenes::make_sliding_object(d));
  CHECK(est.leapfrog_dt > 0.005);  // the exercise's dt = 0.005 is just inside...
  CHECK(est.leapfrog_dt < 0.0055); // ...by less than 10 %
  auto blows_up = [&](double dt) {
    auto m = scenes::make_sliding_object(d);
    LeapFrog lf;
    lf.start(m, dt);
    for (int n = 0; n < 400; ++n) {
      lf.step(m, dt);
      if (m.system.v.cwiseAbs().maxCoeff() > 1e4) return true;  // stop long before an overflow
    }
    return false;
  };
  CHECK_FALSE(blows_up(0.9 * est.leapfrog_dt));
  CHECK(blows_up(1.1 * est.leapfrog_dt));
}
