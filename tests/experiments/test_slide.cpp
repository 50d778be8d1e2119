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
  // Collisions are elastic and kd = 0, so only the integrator and the mirror moves change E_tot.
  // Leap-frog keeps a shadow energy within O((omega_max dt)^2) = (26.8 x 0.002)^2 = 2.9e-3 of
  // the vibrational energy, which stays below 15 % of the initial kinetic energy E_k0 here; each
  // mirror move changes the potential by about m g v_n dt. Together about 5e-4 E_k0, so the
  // bound 2e-3 E_k0 has a margin of 4 (measured: 1.4e-4 E_k0 here).
  CHECK(r.max_energy_drift < 2e-3 * r.initial.kinetic);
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
