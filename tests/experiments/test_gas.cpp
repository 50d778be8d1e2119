// Bonus exercise 3: the gas law (part a) and the compression (part b) against theory, one gas
// and an ensemble of independent gases.
#include <springs/experiments/gas.hpp>
#include <springs/experiments/gas_ensemble.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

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
  // The walls cut the pair term, so the closed box's adiabat lies between the ideal and the bulk ones.
  CHECK(slow.ratio_adiabat_closed_box > 16.0);
  CHECK(slow.ratio_adiabat_closed_box < slow.ratio_adiabat_hard_spheres);
  s.wall_speed = 300.0;
  const auto fast = run_compression<3>(g, s);
  CHECK(fast.ratio > 1.2 * slow.ratio);
}

TEST_CASE("ensemble of gases: the spread between gases agrees with each run's own error, threads change nothing",
          "[gas]") {
  GasDefinition g;
  GasStudySettings s;
  s.part_b = false;
  s.law.min_blocks = 10;
  s.law.target_error = 0.01;
  const GasStudy first = run_gas_study<3>(g, s);
  std::vector<GasRun> runs, runs_two_threads;
  const GasEnsemble e = run_gas_ensemble<3>(g, s, first, 8, 1, runs);
  const GasEnsemble e2 = run_gas_ensemble<3>(g, s, first, 8, 2, runs_two_threads);
  REQUIRE(e.finished == 8);
  REQUIRE(e.converged == 8);
  CHECK(runs[3].seed == g.seed + 3);
  CHECK(e2.ratio_wall_to_ideal.estimate.value == e.ratio_wall_to_ideal.estimate.value);  // same gases, bit for bit
  // Each ratio uses its gas's own measured T, so the draws differ only in where the molecules
  // start: the spread over 8 gases (an error estimate with 7 dof, itself uncertain by
  // 1/sqrt(14) = 27 %) must match the runs' own block errors combined, within a factor 2.
  const double between = e.ratio_wall_to_ideal.estimate.error, within = e.ratio_wall_to_ideal.within_runs_error;
  CHECK(between < 2.0 * within);
  CHECK(between > 0.5 * within);
  // The closed-box hard-sphere law holds to ~1e-4 (test above): within 3 standard errors of 1.
  CHECK(std::abs(e.ratio_wall_to_finite_box.estimate.value - 1.0) < 3.0 * e.ratio_wall_to_finite_box.estimate.error + 1e-4);
  CHECK(e.ratio_virial_to_wall.runs == 8);
  CHECK(e.temperature_ratio.runs == 0);  // part (b) did not run
}

TEST_CASE("ensemble of gases: gases that miss --target-error are counted and left out of the converged mean", "[gas]") {
  GasDefinition g;
  GasStudySettings s;
  s.part_b = false;
  s.law.min_blocks = 20;
  s.law.max_blocks = 20;
  s.law.target_error = 1e-6;  // 20 blocks give ~1.5e-4: no gas converges
  const GasStudy first = run_gas_study<3>(g, s);
  std::vector<GasRun> runs;
  const GasEnsemble e = run_gas_ensemble<3>(g, s, first, 3, 2, runs);
  CHECK(e.finished == 3);
  CHECK(e.converged == 0);
  CHECK(e.ratio_wall_to_ideal.runs == 0);
  CHECK(e.ratio_wall_to_ideal_all.runs == 3);
  CHECK(e.ratio_wall_to_ideal_all.estimate.dof == 2);
}

TEST_CASE("ensemble of gases: a slow compression follows the closed box's adiabat, not the bulk one", "[gas]") {
  GasDefinition g;
  GasStudySettings s;
  s.part_a = false;
  s.compression.samples = 5;
  s.compression.wall_speed = 1.0;  // 0.003 of the thermal speed: quasi-static
  s.sweep_speeds = {300.0};
  const GasStudy first = run_gas_study<3>(g, s);
  std::vector<GasRun> runs;
  const GasEnsemble e = run_gas_ensemble<3>(g, s, first, 8, 2, runs);
  REQUIRE(e.temperature_ratio.runs == 8);
  const double mean = e.temperature_ratio.estimate.value, se = e.temperature_ratio.estimate.error;
  // The walls push against the closed box's pressure (its pair term cut by the walls): the
  // adiabat of that pressure, 16.261, within 3 standard errors of the 8 gases' mean (~0.004);
  // the bulk Carnahan-Starling adiabat, 16.287, lies more than 5 of them away.
  CHECK(std::abs(mean - e.ratio_adiabat_closed_box) < 3.0 * se);
  CHECK(std::abs(mean - e.ratio_adiabat_hard_spheres) > 5.0 * se);
  REQUIRE(e.sweep.size() == 1);
  CHECK(e.sweep[0].ratio.runs == 8);
  CHECK(e.sweep[0].ratio.estimate.value > 1.2 * mean);  // walls at the thermal speed heat more
}
