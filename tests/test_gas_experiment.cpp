// Bonus exercise 3: the gas law (part a) and the compression (part b) against theory.
#include <springs/experiments/gas.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using namespace springs::analysis;
using namespace springs::experiments;
using namespace springs::scenes;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("gas theory: adiabats, virial coefficients and the Carnahan-Starling closed form", "[gas]") {
  // 64 times the volume: the ideal monatomic adiabat T V^(2/3) = const gives a factor 16.
  CHECK_THAT(adiabat_temperature_ratio<3>(50, 1e-12, 64.0, 1.0, true), WithinRel(16.0, 1e-15));
  // The Carnahan-Starling adiabat in closed form: (3/2) ln T + ln V - A(eta) = const with the
  // excess entropy A = (4 eta - 3 eta^2)/(1 - eta)^2; Simpson with 512 steps is good to ~1e-10.
  const long n = 100;
  const double r = 0.05, v0 = 8.0, v1 = 1.0;
  auto a = [](double eta) { return (4 * eta - 3 * eta * eta) / ((1 - eta) * (1 - eta)); };
  const double eta0 = packing_fraction<3>(n, r, v0), eta1 = packing_fraction<3>(n, r, v1);
  const double closed = std::exp((2.0 / 3.0) * (std::log(v0 / v1) + a(eta1) - a(eta0)));
  CHECK_THAT(adiabat_temperature_ratio<3>(n, r, v0, v1), WithinRel(closed, 1e-9));
  // Z = 1 + B2 n + ...: 4 eta at first order, B2 = 2 pi sigma^3 / 3 = 4 v_sphere.
  CHECK_THAT(second_virial<3>(2 * r) / sphere_volume<3>(r), WithinRel(4.0, 1e-15));
  CHECK_THAT((compressibility<3>(1e-6) - 1) / 1e-6, WithinRel(4.0, 1e-5));
  CHECK_THAT(compressibility<2>(0.0), WithinAbs(1.0, 0.0));
}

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

TEST_CASE("part a, dilute gas: wall pressure = N k T / V within 3 standard errors", "[gas]") {
  GasDefinition g;
  g.radius = 1e-12;  // eta ~ 1e-10: an ideal gas of centres
  GasLawSettings s;
  s.block_crossings = 10;
  s.target_error = 0.01;
  const auto r = run_gas_law<3>(g, s);
  REQUIRE(r.blocks >= 20);
  CHECK(std::abs(r.pressure_wall.mean / r.pressure_ideal - 1) < 3 * r.pressure_wall.error / r.pressure_ideal);
  CHECK(r.pressure_wall.error < 0.01 * r.pressure_ideal);
  CHECK(r.kinetic_energy_max_relative_change < 1e-13);  // no energy changes at static walls
}

TEST_CASE("part a, the exercise's air: wall and virial pressures agree, and match the finite-box hard-sphere law", "[gas]") {
  GasDefinition g;
  GasLawSettings s;
  s.target_error = 0.002;
  const auto r = run_gas_law<3>(g, s);
  const double combined = std::hypot(r.pressure_wall.error, r.pressure_virial.error);
  CHECK(std::abs(r.pressure_wall.mean - r.pressure_virial.mean) < 3 * combined);
  // The ideal law misses the excluded volume: 2.4 % at eta = 0.0067, many standard errors.
  CHECK(r.pressure_wall.mean - r.pressure_ideal > 5 * r.pressure_wall.error);
  // The low-density hard-sphere law with the walls' cut of the pair term (finite_box_compressibility)
  // is exact to O(eta^3, (sigma/L)^2) ~ 1e-4 relative: within 3 standard errors plus that.
  CHECK(std::abs(r.pressure_wall.mean - r.pressure_finite_box) < 3 * r.pressure_wall.error + 1e-4 * r.pressure_ideal);
  // Blocks twice as long give the same error (within its own 20-30 % scatter): blocks are independent.
  CHECK(r.pressure_wall_error_double_blocks < 1.6 * r.pressure_wall.error);
}

TEST_CASE("part b: slow compression follows the hard-sphere adiabat, fast compression heats more", "[gas]") {
  GasDefinition g;
  CompressionSettings s;
  s.samples = 20;
  s.wall_speed = 10.0;  // 0.03 of the thermal speed sqrt(kT/m) = 290 m/s: quasi-static
  const auto slow = run_compression<3>(g, s);
  CHECK_THAT(slow.ratio_adiabat_ideal, WithinRel(16.0, 1e-12));
  // Quasi-static: the ratio's excess over the adiabat is O(u / v) ~ 1 % at most, and N = 50
  // molecules' energy scatters by little since each particle's energy grows nearly smoothly.
  CHECK_THAT(slow.ratio, WithinRel(slow.ratio_adiabat_hard_spheres, 0.02));
  CHECK(slow.energy_balance_error < 1e-12);  // E_k(end) - E_k(0) = the walls' work
  s.wall_speed = 300.0;
  const auto fast = run_compression<3>(g, s);
  CHECK(fast.ratio > 1.2 * slow.ratio);
}
