// Bonus exercise 3's gas box: the initial state places the spheres without overlap and draws
// the velocities it is asked for.
#include <springs/analysis/hard_spheres.hpp>
#include <springs/scenes/gas_box.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using namespace springs::analysis;
using namespace springs::scenes;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("placement: no overlap, inside the box, drift removed; too dense is refused with the limit", "[gas]") {
  GasDefinition g;
  const double side = centre_side<3>(g);
  const auto s = initial_state<3>(g, side);
  for (Index i = 0; i < s.size(); ++i) {
    CHECK(s.x.row(i).cwiseAbs().maxCoeff() <= 0.5 * side);
    for (Index j = 0; j < i; ++j) CHECK((s.x.row(i) - s.x.row(j)).norm() >= 2 * g.radius);
  }
  CHECK(s.centre_of_mass_velocity().norm() < 1e-12 * std::sqrt(boltzmann * g.temperature / g.mass));
  // The text's reading draws variance 3kT/2m: with the same numbers, 1.5 times the temperature.
  GasDefinition text = g;
  text.velocities = VelocityReading::text;
  const double ek = 0.5 * g.mass * s.v.squaredNorm();
  const double ek_text = 0.5 * g.mass * initial_state<3>(text, side).v.squaredNorm();
  CHECK_THAT(ek_text / ek, WithinRel(1.5, 1e-12));
  GasDefinition exact = g;
  exact.exact_temperature = true;
  CHECK_THAT(temperature_of<3>(0.5 * g.mass * initial_state<3>(exact, side).v.squaredNorm(), g.particles),
             WithinRel(g.temperature, 1e-12));
  // 50 spheres fill a 4^3 lattice at most: eta_max = 50 pi / (6 * 64) = 0.409.
  CHECK_THAT(placement_limit<3>(50), WithinRel(50 * pi / 384, 1e-15));
  GasDefinition dense = g;
  dense.pressure = 1e10;
  CHECK_THROWS_WITH(initial_state<3>(dense, centre_side<3>(dense)), Catch::Contains("too high to place the spheres: at most 0.409"));
}
