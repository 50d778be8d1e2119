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
