// Driving the event-driven hard-sphere gas from code: 1000 spheres in a closed cube, in reduced
// units (m = kT = 1). The wall pressure (Eq. 36) meets the hard-sphere gas law, not the ideal one.
#include <springs/springs.hpp>

#include <cmath>
#include <cstdio>

using namespace springs;

int main() {
  const long per_axis = 10, n = per_axis * per_axis * per_axis;
  const double radius = 0.25, sigma = 2.0 * radius;  // sphere radius and contact distance [length]
  const double side = 20.0;                            // L_c: the cube the centres can reach [length]

  // Positions: one sphere per cell of a 10^3 grid, moved at random within its cell so that no two
  // overlap; velocities N(0, kT/m) per component, the centre-of-mass drift removed.
  Random random(7);
  ParticleSystem<3> start(n, 1.0);
  const double cell = side / per_axis, play = 0.5 * (cell - sigma);
  for (long i = 0; i < n; ++i) {
    const long c[3] = {i % per_axis, i / per_axis % per_axis, i / (per_axis * per_axis)};
    for (int d = 0; d < 3; ++d) {
      start.x(i, d) = -0.5 * side + (c[d] + 0.5) * cell + play * (2.0 * random.uniform() - 1.0);
      start.v(i, d) = random.normal();
    }
  }
  start.v.rowwise() -= start.centre_of_mass_velocity();

  // The walls stop a sphere's surface, so they stand a radius beyond the centres' cube.
  event_driven::HardSphereGas<3> gas(start, radius, event_driven::Box<3>::cube(side + 2.0 * radius));
  const double e0 = gas.kinetic_energy();
  const double duration = 3000.0;  // about 4e5 wall hits
  gas.advance_to(duration);

  // Eq. 36: the momentum delivered to the walls per time and area (the centres' walls, 6 L_c^2).
  double impulse = 0.0;
  for (double j : gas.tally().wall_impulse) impulse += j;
  const double pressure = impulse / (duration * 6.0 * side * side);
  const double kt = 2.0 * e0 / (3.0 * n), volume = side * side * side;
  const double ideal = n * kt / volume;
  // Hard spheres in a closed cube at low density: the second and third virial terms, B2 with the
  // N - 1 partners a sphere has and the part of its excluded volume a wall cuts off.
  const double b2 = 2.0 * 3.14159265358979323846 / 3.0 * sigma * sigma * sigma, b3 = 5.0 / 8.0 * b2 * b2;
  const double z = 1.0 + b2 * (n - 1) / volume * (1.0 - 1.5 * sigma / side) + b3 * (n / volume) * (n / volume);
  const double hard_spheres = ideal * z;

  // Each hit brings 2 m |v_perp|, whose flux-weighted spread is sqrt(4/pi - 1) = 0.52 of its mean,
  // and the hits come at random times (Poisson): a relative standard error sqrt(1.27 / hits).
  const double hits = static_cast<double>(gas.tally().wall_collisions);
  const double error = std::sqrt(1.27 / hits);
  const double drift = std::abs(gas.kinetic_energy() - e0) / e0;
  std::printf("springs %s: %lld pair and %.0f wall collisions; P = %.5f, ideal %.5f (ratio %.4f), "
              "hard spheres %.5f (ratio %.4f +- %.4f); E_k kept to %.2g\n",
              version, static_cast<long long>(gas.tally().pair_collisions), hits, pressure, ideal, pressure / ideal,
              hard_spheres, pressure / hard_spheres, error, drift);
  // Elastic collisions exchange normal velocity components exactly: E_k changes by round-off only.
  const bool kept = drift < 1e-11;
  // The hard-sphere law within 5 standard errors; the ideal law is 3.3 % (about 18 errors) below.
  const bool gas_law = std::abs(pressure / hard_spheres - 1.0) < 5.0 * error;
  return kept && gas_law ? 0 : 1;
}
