// Bonus exercise 2: the marble's two-way contact against conservation laws.
#include <springs/colliders/marble_contact.hpp>
#include <springs/particle_system.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// A marble (index 0, mass M, radius R, at the origin) and one particle (index 1, mass m) inside
/// it at depth `depth` along the direction (theta, phi), approaching with relative speed u along
/// the normal and a tangential part.
ParticleSystem<3> pair(double M, double m, double R, double theta, double phi, double depth) {
  ParticleSystem<3> s(2, 1.0);
  s.set_mass(0, M);
  s.set_mass(1, m);
  const Vector3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
  Vector3 t = n.cross(Vector3(0.3, 0.1, 0.9)).normalized();
  s.x.row(0) = Vector3(0.2, -0.1, 0.4);
  s.x.row(1) = s.x.row(0) + (R - depth) * n;
  s.v.row(0) = Vector3(0.5, -1.0, 0.25);
  s.v.row(1) = s.v.row(0) - 2.0 * n + 0.7 * t;  // normal relative velocity -2 (approaching)
  return s;
}

}  // namespace

TEST_CASE("marble contact: momentum is conserved to round-off at every angle, energy with e = 1") {
  const double M = 2.0, m = 0.3, R = 0.25;
  for (double e : {1.0, 0.6, 0.0}) {
    for (int a = 0; a < 12; ++a) {
      for (int b = 0; b < 8; ++b) {
        const double theta = 3.14159265358979 * (a + 0.5) / 12.0, phi = 6.28318530717959 * b / 8.0;
        ParticleSystem<3> s = pair(M, m, R, theta, phi, 0.01);
        const Vector3 p0 = s.linear_momentum();
        const double ke0 = 0.5 * s.mass.dot(s.v.rowwise().squaredNorm());
        const Vector3 n = (s.x.row(1) - s.x.row(0)).normalized();
        const double u0 = (s.v.row(1) - s.v.row(0)).dot(n);
        const Vector3 tangential0 = (s.v.row(1) - s.v.row(0)) - u0 * n;
        const Vector3 cm0 = s.centre_of_mass();
        const ContactImpulse<3> c = resolve_marble_contact(s, 0, 1, R, e);
        REQUIRE(c.approached);
        // Equal and opposite impulses: the sum changes by round-off only, a few ulps of |P| ~ 1.
        CHECK((s.linear_momentum() - p0).norm() < 1e-14);
        // Overlap removal in proportion to the inverse masses keeps the centre of mass.
        CHECK((s.centre_of_mass() - cm0).norm() < 1e-15);
        // u' = -e u along n, tangential relative velocity unchanged (frictionless).
        const double u1 = (s.v.row(1) - s.v.row(0)).dot(n);
        CHECK_THAT(u1, WithinAbs(-e * u0, 1e-14));
        CHECK(((s.v.row(1) - s.v.row(0)) - u1 * n - tangential0).norm() < 1e-14);
        // Kinetic energy loses exactly 1/2 mu (1 - e^2) u^2, the normal relative kinetic energy
        // times (1 - e^2); nothing for e = 1.
        const double mu = 1.0 / (1.0 / m + 1.0 / M);
        const double ke1 = 0.5 * s.mass.dot(s.v.rowwise().squaredNorm());
        CHECK_THAT(ke0 - ke1, WithinAbs(0.5 * mu * (1.0 - e * e) * u0 * u0, 1e-14));
        CHECK_THAT(c.energy_lost, WithinAbs(0.5 * mu * (1.0 - e * e) * u0 * u0, 1e-14));
        // Mirrored out by (1 + e) x the depth: the pair ends (1 + e) 0.01 outside contact.
        CHECK_THAT((s.x.row(1) - s.x.row(0)).norm(), WithinAbs(R + e * 0.01, 1e-14));
      }
    }
  }
}

TEST_CASE("marble contact: a separating particle takes no impulse and is only moved out") {
  ParticleSystem<3> s = pair(2.0, 0.3, 0.25, 0.4, 1.0, 0.02);
  const Vector3 n = (s.x.row(1) - s.x.row(0)).normalized();
  s.v.row(1) = s.v.row(0) + 1.5 * n;
  const Matrix3 v0 = s.v;
  const ContactImpulse<3> c = resolve_marble_contact(s, 0, 1, 0.25, 1.0);
  CHECK(c.touched);
  CHECK_FALSE(c.approached);
  CHECK(s.v == v0);
  CHECK_THAT((s.x.row(1) - s.x.row(0)).norm(), WithinAbs(0.25, 1e-15));
}

TEST_CASE("marble contact: a fixed particle never moves and the marble bounces as from a wall") {
  for (double e : {1.0, 0.5}) {
    ParticleSystem<3> s = pair(2.0, 0.3, 0.25, 0.7, 2.0, 0.01);
    s.set_fixed(1);
    const Vector3 x1 = s.x.row(1);
    const Vector3 n = (s.x.row(1) - s.x.row(0)).normalized();
    s.v.row(0) = Vector3(0.3, 0.0, 0.0) + 2.0 * n;  // the marble runs into the particle
    const Vector3 v0 = s.v.row(0);
    resolve_marble_contact(s, 0, 1, 0.25, e);
    CHECK(s.x.row(1) == x1.transpose().transpose());
    CHECK(s.v.row(1).norm() == 0.0);
    // Wall reflection: the normal component becomes -e times itself, the tangential one stays.
    const Vector3 v1 = s.v.row(0);
    CHECK_THAT(v1.dot(n), WithinAbs(-e * v0.dot(n), 1e-14));
    CHECK((v1 - v1.dot(n) * n - (v0 - v0.dot(n) * n)).norm() < 1e-14);
    // The marble alone moved out, (1 + e) x the depth from the contact distance.
    CHECK_THAT((s.x.row(1) - s.x.row(0)).norm(), WithinAbs(0.25 + e * 0.01, 1e-14));
  }
}
