// The circle surface of exercise 3: reflections, the look-up against brute force, and its two
// layouts.
#include <springs/colliders/circle_surface.hpp>
#include <springs/random.hpp>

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

}  // namespace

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
  d.contact = ContactRule::mirror;  // the exercise's rule, which resolves particles found inside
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

TEST_CASE("The two layouts: positions jitter about the grid, gaps accumulate the noise", "[circle_surface]") {
  // Over 100 seeds, the mean squared offset of centre 399 from 399 R: with positions it is the
  // noise variance 0.01 R^2 (sd of the mean 0.0014); with gaps the random walk's 399 x 0.01 = 3.99
  // (sd of the mean 0.56).
  double positions = 0.0, gaps = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    CircleSurfaceDefinition d;
    d.count = 400;
    d.seed = seed;
    d.layout = FloorLayout::positions;
    positions += std::pow(make_circle_surface(d).centre_x.back() - 399.0, 2) / 100.0;
    d.layout = FloorLayout::gaps;
    gaps += std::pow(make_circle_surface(d).centre_x.back() - 399.0, 2) / 100.0;
  }
  CHECK(positions < 0.02);  // 7 sd above 0.01
  CHECK(gaps > 2.0);        // 3.5 sd below 3.99
  // Without noise both are the regular grid.
  CircleSurfaceDefinition d;
  d.noise = 0.0;
  const auto a = make_circle_surface(d).centre_x;
  d.layout = FloorLayout::positions;
  CHECK(make_circle_surface(d).centre_x == a);
}
