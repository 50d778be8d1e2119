// The diagnostics of a particle system against closed forms.
#include <springs/diagnostics.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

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
