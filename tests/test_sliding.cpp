// Exercises 3 and 4: lattice, circle surface, diagnostics, friction fit and the sliding scene.
#include <springs/analysis/friction.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/colliders/circle_surface.hpp>
#include <springs/diagnostics.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/random.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// The deepest circle by checking every circle: the reference for the binary-search look-up.
Index brute_force_deepest(const CircleSurface& s, double x, double y) {
  Index found = -1;
  double best = s.radius * s.radius;
  for (Index k = 0; k < s.size(); ++k) {
    const double dx = x - s.centre_x[static_cast<std::size_t>(k)], dy = y - s.centre_y;
    if (dx * dx + dy * dy < best) {
      best = dx * dx + dy * dy;
      found = k;
    }
  }
  return found;
}

/// The experiment the apps run (leap-frog, dt fixed, no substeps), with exercise 3's settings.
experiments::SlideOutcome<2> slide(const scenes::SlidingObjectDefinition& d, double dt, double t_end) {
  experiments::SlideSettings s;
  s.step.dt = dt;
  s.step.substeps = 1;
  s.t_end = t_end;
  return experiments::run_slide<2, CircleSurface>(d, s, experiments::plan_slide_time_step<2, CircleSurface>(d, s));
}

}  // namespace

TEST_CASE("The 4 x 8 lattice has 32 particles and 94 springs, all at rest length", "[lattice]") {
  scenes::LatticeDefinition<2> d;
  d.counts = {8, 4};
  const auto lat = scenes::make_lattice(d);
  REQUIRE(lat.positions.rows() == 32);
  REQUIRE(lat.springs.size() == 94);
  long diagonals = 0;
  for (const auto& s : lat.springs) {
    const double length = (lat.positions.row(s.from) - lat.positions.row(s.to)).norm();
    // Positions are small integers times L and rest lengths L or sqrt(2) L: equal to rounding.
    CHECK_THAT(length, WithinRel(s.rest_length, 1e-15));
    diagonals += s.rest_length > 1.0 ? 1 : 0;
  }
  CHECK(diagonals == 2 * 3 * 7);
  CHECK_NOTHROW(SpringList::build(32, lat.springs));  // no duplicates, no self-springs
  // The bottom row is particles 0..7, left to right.
  CHECK(lat.positions(7, 0) == 7.0);
  CHECK(lat.positions(7, 1) == 0.0);
  CHECK(lat.positions(8, 1) == 1.0);
}

TEST_CASE("Lattice spring counts follow the closed form in 2D and 3D", "[lattice]") {
  for (long r = 1; r <= 5; ++r) {
    for (long c = 1; c <= 5; ++c) {
      scenes::LatticeDefinition<2> d;
      d.counts = {c, r};
      const auto lat = scenes::make_lattice(d);
      CHECK(static_cast<long>(lat.springs.size()) == r * (c - 1) + (r - 1) * c + 2 * (r - 1) * (c - 1));
    }
  }
  // A 2 x 2 x 2 cube joins every pair of its 8 corners: 12 edges, 12 face and 4 body diagonals.
  scenes::LatticeDefinition<3> d3;
  d3.counts = {2, 2, 2};
  const auto cube = scenes::make_lattice(d3);
  CHECK(cube.springs.size() == 28);
  CHECK(scenes::lattice_neighbour_offsets<3>().size() == 13);
  CHECK_THROWS_AS(scenes::make_lattice(scenes::LatticeDefinition<2>{}), std::invalid_argument);  // counts 0
}

TEST_CASE("A reflection keeps the speed, mirrors the normal component and moves the particle out", "[circle_surface]") {
  CircleSurface surface;
  surface.centre_x = {0.0};
  surface.radius = 1.0;
  ParticleSystem2 s(1, 2.0);
  // dr = 0.9 at 30 degrees from the vertical: 0.1 inside.
  const double angle = 3.14159265358979323846 / 6;
  const Vector2 n(std::sin(angle), std::cos(angle));
  s.x.row(0) = 0.9 * n;
  s.v.row(0) << 3.0, -4.0;
  const Vector2 v_before = s.v.row(0);
  const double vn = v_before.dot(n);
  REQUIRE(vn < 0.0);
  surface.apply(s, 0.002);
  const Vector2 v_after = s.v.row(0);
  // One reflection: a handful of roundings on numbers of order 5.
  CHECK_THAT(v_after.norm(), WithinRel(5.0, 1e-14));
  CHECK_THAT(v_after.dot(n), WithinRel(-vn, 1e-14));
  const Vector2 t(n[1], -n[0]);
  CHECK_THAT(v_after.dot(t), WithinRel(v_before.dot(t), 1e-14));
  // Mirrored out: |dr| = R + (R - 0.9) = 1.1, along the same normal.
  CHECK_THAT(s.x.row(0).norm(), WithinRel(1.1, 1e-14));
  CHECK_THAT(Vector2(s.x.row(0)).dot(n), WithinRel(1.1, 1e-14));
  CHECK(surface.contacts == 1);
  // The impulse is m (v_after - v_before) = -2 m (v . n) n.
  CHECK_THAT(surface.impulse[0], WithinRel(-2.0 * 2.0 * vn * n[0], 1e-14));
  CHECK_THAT(surface.impulse[1], WithinRel(-2.0 * 2.0 * vn * n[1], 1e-14));
}

TEST_CASE("A particle already moving outward is moved out but not reflected", "[circle_surface]") {
  CircleSurface surface;
  surface.centre_x = {0.0};
  surface.radius = 1.0;
  ParticleSystem2 s(1);
  s.x.row(0) << 0.0, 0.95;
  s.v.row(0) << 1.0, 0.5;
  surface.apply(s, 0.002);
  CHECK(s.v(0, 0) == 1.0);
  CHECK(s.v(0, 1) == 0.5);
  CHECK_THAT(s.x(0, 1), WithinAbs(1.05, 1e-15));
  CHECK(surface.contacts == 0);
}

TEST_CASE("After apply no particle is inside a circle, even in the overlaps", "[circle_surface]") {
  CircleSurfaceDefinition d;
  d.count = 16;
  CircleSurface surface = make_circle_surface(d);
  Random random(7);
  ParticleSystem2 s(2000);
  for (Index i = 0; i < s.size(); ++i) {
    // Anywhere in the upper half of the circle row, where the object can be; mostly inside.
    s.x.row(i) << surface.first_x() + random.uniform() * (surface.last_x() - surface.first_x()),
        surface.centre_y + random.uniform() * surface.radius;
    s.v.row(i) << random.normal(), random.normal();
  }
  long inside_before = 0;
  for (Index i = 0; i < s.size(); ++i) inside_before += surface.is_inside(s.x(i, 0), s.x(i, 1)) ? 1 : 0;
  REQUIRE(inside_before > 1000);
  surface.apply(s, 0.002);
  long inside_after = 0;
  for (Index i = 0; i < s.size(); ++i) inside_after += brute_force_deepest(surface, s.x(i, 0), s.x(i, 1)) >= 0 ? 1 : 0;
  CHECK(inside_after == 0);
}

TEST_CASE("The circle look-up finds the same contacts as a brute-force search", "[circle_surface]") {
  for (double noise : {0.0, 0.1, 0.5}) {
    CircleSurfaceDefinition d;
    d.count = 50;
    d.noise = noise;
    d.seed = 3;
    const CircleSurface surface = make_circle_surface(d);
    Random random(11);
    long contacts = 0;
    for (int k = 0; k < 20000; ++k) {
      const double x = surface.first_x() - 2.0 + random.uniform() * (surface.last_x() - surface.first_x() + 4.0);
      const double y = surface.centre_y + (2.0 * random.uniform() - 1.0) * 1.2 * surface.radius;
      const Index fast = surface.deepest_circle(x, y);
      REQUIRE(fast == brute_force_deepest(surface, x, y));
      contacts += fast >= 0 ? 1 : 0;
    }
    CHECK(contacts > 5000);  // the comparison covered many contacts, not only misses
  }
}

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

TEST_CASE("Internal kinetic energy is zero for a translation and 1/2 I omega^2 for a rotation", "[diagnostics]") {
  ParticleSystem2 s(4, 1.5);
  s.x << -1, -1, 1, -1, 1, 1, -1, 1;
  Matrix2 v(4, 2);
  v.rowwise() = Vector2(3.0, -2.0);
  CHECK_THAT(internal_kinetic_energy(s, v), WithinAbs(0.0, 1e-14));
  CHECK_THAT(translational_kinetic_energy(s, v), WithinRel(0.5 * 6.0 * 13.0, 1e-15));
  const double omega = 0.7;  // v = omega e_z x r, plus the translation
  for (Index i = 0; i < 4; ++i) v.row(i) += Vector2(-omega * s.x(i, 1), omega * s.x(i, 0));
  const double inertia = 4 * 1.5 * 2.0;  // sum m |r|^2
  CHECK_THAT(internal_kinetic_energy(s, v), WithinRel(0.5 * inertia * omega * omega, 1e-14));
}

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
