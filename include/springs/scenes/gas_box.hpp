#pragma once
/// \file gas_box.hpp
/// The hard-sphere gas of bonus exercise 3 (section 3.8) as a scene: its definition, the box its
/// centres reach, and its initial state (spheres placed without overlap, velocities drawn).
/// SI units throughout: m, s, kg, J, K, Pa.
///
/// Volumes. Walls reflect a sphere's surface, so the centres reach a box of side L_c = L - 2 r,
/// with L the side between the walls. The ideal gas is a gas of centres, so every formula here
/// uses the centre volume V = L_c^Dim and the centre-box wall area A = L_c^(Dim-1); the
/// definition's pressure and temperature fix V = N k T / P, and L = V^(1/Dim) + 2 r.

#include <springs/analysis/hard_spheres.hpp>
#include <springs/particle_system.hpp>
#include <springs/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::scenes {

/// How the initial velocities are drawn.
enum class VelocityReading {
  maxwell_boltzmann,  ///< each component N(0, kT/m): the temperature T
  text                ///< the text's f(v) = c exp(-m v^2 / 3kT) taken literally: N(0, 3kT/2m), temperature 1.5 T
};

/// The gas: the exercise's air at 293 K and 1 atm by default.
struct GasDefinition {
  long particles = 50;           ///< N
  double radius = 4e-10;         ///< sphere radius r [m]
  double mass = 4.8e-26;         ///< molecule mass m [kg] (29 u, between N2 28 u and O2 32 u)
  double temperature = 293.0;    ///< T [K]
  double pressure = 101325.0;    ///< P [Pa] (1 atm); with T it sets the number density N/V = P/(kT)
  VelocityReading velocities = VelocityReading::maxwell_boltzmann;
  bool exact_temperature = false;  ///< rescale the drawn velocities to E_k = (Dim/2) N k T exactly
  std::uint64_t seed = 1;          ///< seed of the positions and velocities
};

/// The centre volume V = N k T / P that the definition's pressure and temperature ask for [m^Dim].
template <int Dim>
double centre_volume(const GasDefinition& g) {
  return static_cast<double>(g.particles) * analysis::boltzmann * g.temperature / g.pressure;
}
template <int Dim>
double centre_side(const GasDefinition& g) {
  return std::pow(centre_volume<Dim>(g), 1.0 / Dim);
}

/// Spheres per axis of the placement lattice: the smallest n with n^Dim >= N.
template <int Dim>
long lattice_per_axis(long particles) {
  long k = 1;
  while (std::pow(static_cast<double>(k), Dim) < static_cast<double>(particles)) ++k;
  return k;
}

/// The highest packing fraction initial_state can place N spheres at: a centre side of
/// n sigma, n = lattice_per_axis(N).
template <int Dim>
double placement_limit(long particles) {
  const double n = static_cast<double>(lattice_per_axis<Dim>(particles));
  return static_cast<double>(particles) * analysis::sphere_volume<Dim>(0.5) / std::pow(n, Dim);
}

/// Checks a definition (before any output): positive N, r, m, T, P, and a packing fraction the
/// spheres can be placed at in a centre box of side `centre_side_used`. Throws
/// std::invalid_argument with one line naming the value and the allowed range.
template <int Dim>
void validate(const GasDefinition& g, double centre_side_used) {
  auto positive = [](double x, const char* name, const char* unit) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      std::ostringstream m;
      m << name << " = " << x << " " << unit << " is not allowed (allowed: (0, inf))";
      throw std::invalid_argument(m.str());
    }
  };
  if (g.particles < 1) throw std::invalid_argument("particles = " + std::to_string(g.particles) + " is not allowed (allowed: [1, inf))");
  positive(g.radius, "radius", "m");
  positive(g.mass, "mass", "kg");
  positive(g.temperature, "temperature", "K");
  positive(g.pressure, "pressure", "Pa");
  const double eta = analysis::packing_fraction<Dim>(g.particles, g.radius, std::pow(centre_side_used, Dim));
  const double limit = placement_limit<Dim>(g.particles);
  if (!(eta <= limit)) {
    std::ostringstream m;
    m << "packing fraction " << eta << " (N = " << g.particles << ", r = " << g.radius << " m in a centre box of side "
      << centre_side_used << " m) is too high to place the spheres: at most " << limit << " for this N (a lattice of "
      << lattice_per_axis<Dim>(g.particles) << "^" << Dim << " sites one diameter apart); lower the pressure or the radius";
    throw std::invalid_argument(m.str());
  }
}

/// N spheres at random without overlap in the centre box [-s/2, s/2]^Dim, and their velocities.
/// Positions: N of the n^Dim sites of a cubic lattice of spacing a = s/n, chosen at random, each
/// displaced uniformly by up to (a - 2r)/2 per axis, so centres stay 2r apart (for the
/// exercise's air, a - 2r is 75 % of a). Velocities: N(0, kT/m) per component (or the
/// text's reading), the centre-of-mass drift removed, optionally rescaled to T exactly.
template <int Dim>
ParticleSystem<Dim> initial_state(const GasDefinition& g, double s) {
  validate<Dim>(g, s);
  Random rng(g.seed);
  const long n_axis = lattice_per_axis<Dim>(g.particles);
  const long sites = static_cast<long>(std::llround(std::pow(static_cast<double>(n_axis), Dim)));
  std::vector<long> order(static_cast<std::size_t>(sites));
  std::iota(order.begin(), order.end(), 0L);
  for (long k = sites - 1; k > 0; --k) {  // Fisher-Yates with the platform-independent uniform()
    const long j = std::min(k, static_cast<long>(rng.uniform() * static_cast<double>(k + 1)));
    std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(j)]);
  }
  const double a = s / static_cast<double>(n_axis);
  const double play = std::max(0.0, 0.5 * (a - 2.0 * g.radius));
  ParticleSystem<Dim> sys(g.particles, g.mass);
  for (long i = 0; i < g.particles; ++i) {
    long site = order[static_cast<std::size_t>(i)];
    for (int d = 0; d < Dim; ++d) {
      const long c = site % n_axis;
      site /= n_axis;
      sys.x(i, d) = -0.5 * s + (static_cast<double>(c) + 0.5) * a + play * (2.0 * rng.uniform() - 1.0);
    }
  }
  const double variance = (g.velocities == VelocityReading::text ? 1.5 : 1.0) * analysis::boltzmann * g.temperature / g.mass;
  const double sd = std::sqrt(variance);
  for (long i = 0; i < g.particles; ++i) {
    for (int d = 0; d < Dim; ++d) sys.v(i, d) = sd * rng.normal();
  }
  if (g.particles > 1) sys.v.rowwise() -= sys.centre_of_mass_velocity();
  if (g.exact_temperature) {
    const double ek = 0.5 * g.mass * sys.v.squaredNorm();
    const double target = 0.5 * Dim * static_cast<double>(g.particles) * analysis::boltzmann * g.temperature;
    if (ek > 0.0) sys.v *= std::sqrt(target / ek);
  }
  return sys;
}

}  // namespace springs::scenes
