#pragma once
/// \file three_particles.hpp
/// Exercise 1 (section 3.1): three free particles under a random force and linear drag.

#include <springs/forces/force_set.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/forces/random_force.hpp>
#include <springs/model.hpp>

#include <cstdint>

namespace springs::scenes {

/// The preparatory exercise. Defaults are the exercise's values; the force is
///   F = amplitude (offset - rand(NP, 2)) - drag V  =  0.5 (0.5 - rand) - 0.1 V.
struct ThreeParticlesDefinition {
  double length = 1.0;        ///< L: x1 = (-L/2, 0), x2 = (L/2, 0), x3 = (0, L/2) [length]
  double v_ini = 0.01;        ///< v1 = (v_ini, 0), v2 = (0, -v_ini), v3 = (-v_ini/2, -v_ini/2) [length/time]
  double mass = 1.0;          ///< mass of each particle [mass]
  double amplitude = 0.5;     ///< random force scale [force]
  double offset = 0.5;        ///< subtracted from each random number [1]
  double drag = 0.1;          ///< linear drag coefficient [mass/time]
  RandomDistribution distribution = RandomDistribution::uniform;
  std::uint64_t seed = 1;     ///< seed of the random force
};

using ThreeParticlesModel = Model<2, ForceSet<RandomForce, LinearDrag>>;

inline ThreeParticlesModel make_three_particles(const ThreeParticlesDefinition& d) {
  ThreeParticlesModel m;
  m.system.resize(3, d.mass);
  const double L = d.length, v = d.v_ini;
  m.system.x << -L / 2, 0.0, L / 2, 0.0, 0.0, L / 2;
  m.system.v << v, 0.0, 0.0, -v, -v / 2, -v / 2;
  auto& random = m.forces.get<RandomForce>();
  random.amplitude = d.amplitude;
  random.offset = d.offset;
  random.distribution = d.distribution;
  random.random.seed(d.seed);
  m.forces.get<LinearDrag>().coefficient = d.drag;
  return m;
}

}  // namespace springs::scenes
