// Hard-sphere collision kernels and single events of the event-driven driver against closed forms.
#include <springs/event_driven/collision_time.hpp>
#include <springs/event_driven/hard_sphere_gas.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using namespace springs::event_driven;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// Two spheres of radius r in a box far larger than they are, so no wall is near.
HardSphereGas<3> two_spheres(const Vector3& x1, const Vector3& v1, double m1, const Vector3& x2, const Vector3& v2,
                             double m2, double r) {
  ParticleSystem<3> s(2, 1.0);
  s.x.row(0) = x1;
  s.v.row(0) = v1;
  s.x.row(1) = x2;
  s.v.row(1) = v2;
  s.set_mass(0, m1);
  s.set_mass(1, m2);
  return HardSphereGas<3>(s, r, Box<3>::cube(100.0));
}

}  // namespace

TEST_CASE("pair contact time: the stable root, separating pairs, misses and round-off overlaps", "[gas]") {
  const double sigma = 1.0;
  // Head-on at distance 3 closing at 2: touch when the gap 3 - 1 is closed, t = 1.
  CHECK_THAT(pair_contact_time<3>(Vector3(-3, 0, 0), Vector3(2, 0, 0), sigma), WithinRel(1.0, 1e-15));
  // Separating or resting pairs never touch; a pair passing at impact parameter > sigma misses.
  CHECK(pair_contact_time<3>(Vector3(-3, 0, 0), Vector3(-2, 0, 0), sigma) == never);
  CHECK(pair_contact_time<3>(Vector3(-3, 0, 0), Vector3(0, 0, 0), sigma) == never);
  CHECK(pair_contact_time<3>(Vector3(-3, 1.5, 0), Vector3(1, 0, 0), sigma) == never);
  // Overlapping by round-off and approaching: at once.
  CHECK(pair_contact_time<3>(Vector3(-(1 - 1e-15), 0, 0), Vector3(1, 0, 0), sigma) == 0.0);
  // A grazing approach at impact parameter b = 1 - 1e-9 from far away (D = 1e6): the exact time is
  // D - sqrt(sigma^2 - b^2). In the textbook form the discriminant b^2 - ac = 2e-9 is the
  // difference of two numbers of size 1e12 and keeps no correct digit, and -B - sqrt(...) loses
  // more; the form used keeps full precision, so a relative 1e-14 (a few ulps) holds.
  const double b = 1.0 - 1e-9, big = 1e6;
  const double exact = big - std::sqrt(static_cast<long double>(sigma * sigma) - static_cast<long double>(b) * b);
  CHECK_THAT(pair_contact_time<3>(Vector3(-big, b, 0), Vector3(1, 0, 0), sigma), WithinRel(exact, 1e-14));
}

TEST_CASE("head-on collision of equal and unequal masses: 1D elastic closed form, momentum and energy", "[gas]") {
  const double r = 0.5;
  for (const double m2 : {1.0, 3.0, 0.25}) {
    const double m1 = 1.0, v1 = 2.0, v2 = -0.5;
    auto gas = two_spheres(Vector3(-5, 0, 0), Vector3(v1, 0, 0), m1, Vector3(5, 0, 0), Vector3(v2, 0, 0), m2, r);
    const double p0 = m1 * v1 + m2 * v2, e0 = gas.kinetic_energy();
    const Event e = gas.next_collision();
    REQUIRE(e.kind == EventKind::pair);
    // Contact when the gap 10 - 2r = 9 is closed at 2.5.
    CHECK_THAT(e.time, WithinRel(9.0 / 2.5, 1e-15));
    // v1' = ((m1 - m2) v1 + 2 m2 v2) / (m1 + m2), v2' = ((m2 - m1) v2 + 2 m1 v1) / (m1 + m2).
    const double v1_after = ((m1 - m2) * v1 + 2 * m2 * v2) / (m1 + m2);
    const double v2_after = ((m2 - m1) * v2 + 2 * m1 * v1) / (m1 + m2);
    const Matrix3 v = gas.system().v;
    // Round-off: a few operations on numbers of size 2, so 1e-15 absolute.
    CHECK_THAT(v(0, 0), WithinAbs(v1_after, 1e-15));
    CHECK_THAT(v(1, 0), WithinAbs(v2_after, 1e-15));
    CHECK(v(0, 1) == 0.0);
    CHECK_THAT(m1 * v(0, 0) + m2 * v(1, 0), WithinAbs(p0, 1e-15));
    CHECK_THAT(gas.kinetic_energy(), WithinRel(e0, 1e-15));
    // The pair is now separating: its next event is a wall, not each other. The wall receives
    // 2 m |v_x| with the mass of the sphere that hit it (sphere 1 for m2 = 0.25, 0 otherwise).
    const Event w = gas.next_collision();
    REQUIRE(w.kind == EventKind::wall);
    const double m = w.particle == 0 ? m1 : m2, speed = std::abs(w.particle == 0 ? v1_after : v2_after);
    CHECK_THAT(gas.tally().wall_impulse[static_cast<std::size_t>(w.other)], WithinRel(2.0 * m * speed, 1e-15));
  }
}

TEST_CASE("glancing collision: contact normal, exchanged normal component, kept tangential one", "[gas]") {
  // Sphere 0 flies along +x at speed V past sphere 1 at rest, impact parameter b < sigma.
  const double r = 0.5, sigma = 2 * r, b = 0.6, V = 3.0, D = 4.0;
  auto gas = two_spheres(Vector3(-D, b, 0), Vector3(V, 0, 0), 1.0, Vector3(0, 0, 0), Vector3(0, 0, 0), 1.0, r);
  const double e0 = gas.kinetic_energy();
  const Event e = gas.next_collision();
  REQUIRE(e.kind == EventKind::pair);
  // Contact at x separation -sqrt(sigma^2 - b^2): t = (D - sqrt(sigma^2 - b^2)) / V.
  const double s = std::sqrt(sigma * sigma - b * b);
  CHECK_THAT(e.time, WithinRel((D - s) / V, 1e-15));
  // n = (-s, b, 0)/sigma; equal masses: v0' = v0 - (v0.n) n, v1' = (v0.n) n.
  const Vector3 n(-s / sigma, b / sigma, 0);
  const Vector3 v0(V, 0, 0);
  const Vector3 v0_after = v0 - v0.dot(n) * n, v1_after = v0.dot(n) * n;
  const Matrix3 v = gas.system().v;
  CHECK((Vector3(v.row(0)) - v0_after).norm() < 1e-15 * V);
  CHECK((Vector3(v.row(1)) - v1_after).norm() < 1e-15 * V);
  // The two leave at right angles (equal masses, one at rest).
  CHECK_THAT(v.row(0).dot(v.row(1)), WithinAbs(0.0, 1e-14));
  CHECK((v.row(0) + v.row(1) - v0).norm() < 1e-15 * V);
  CHECK_THAT(gas.kinetic_energy(), WithinRel(e0, 1e-15));
  // The spheres touch at the event: |dr| = sigma to round-off (positions of size 4: 1e-15).
  CHECK_THAT((gas.position(0) - gas.position(1)).norm(), WithinAbs(sigma, 1e-14));
}

TEST_CASE("a sphere between two walls closing at u gains exactly what the reflections predict", "[gas]") {
  // One sphere moving along x between walls at -L/2 + u t and L/2 - u t. Each hit on a wall moving
  // towards it at u turns |v| into |v| + 2u (v' = 2w - v). Replay the hits in closed form: the
  // centre's reachable planes are at +-(L/2 - r - u t).
  const double L = 1.0, r = 0.01, u = 0.01, v0 = 1.0, t_end = 20.0;
  ParticleSystem<3> s(1, 2.0);
  s.v.row(0) << v0, 0, 0;
  HardSphereGas<3> gas(s, r, Box<3>::shrinking_cube(L, u));
  double x = 0.0, v = v0, t = 0.0;
  long hits = 0;
  for (;;) {
    // Time to the plane ahead: x + v dt = sign(v) (L/2 - r - u (t + dt)).
    const double sign = v > 0 ? 1.0 : -1.0;
    const double dt = (sign * (0.5 * L - r - u * t) - x) / (v + sign * u);
    if (t + dt > t_end) break;
    t += dt;
    x += v * dt;
    v = -(v + 2 * sign * u);  // speed up by 2u and turn
    ++hits;
  }
  gas.advance_to(t_end);
  REQUIRE(hits > 10);
  CHECK(gas.tally().wall_collisions == hits);
  // Speed after n hits is v0 + 2 n u exactly; the driver's is that to round-off.
  CHECK_THAT(std::abs(gas.system().v(0, 0)), WithinRel(v0 + 2.0 * u * hits, 1e-14));
  double work = 0.0;
  for (double w : gas.tally().wall_work) work += w;
  CHECK_THAT(gas.kinetic_energy() - 0.5 * 2.0 * v0 * v0, WithinRel(work, 1e-12));
  CHECK_THAT(work, WithinRel(0.5 * 2.0 * ((v0 + 2 * u * hits) * (v0 + 2 * u * hits) - v0 * v0), 1e-12));
}
