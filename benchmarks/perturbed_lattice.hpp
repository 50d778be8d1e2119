#pragma once
// The lattice both benchmarks step: the ex3 object's shape at any size, with every position moved
// by up to 0.05 L (a fixed seed) so that each spring is stretched or compressed.
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>

#include <random>

namespace springs::benchmarks {

using LatticeModel = Model<2, ForceSet<SpringForce, Gravity>>;

/// cols x rows particles of mass 1 at spacing L = 1, ks = 100 and damping kd [force time/length],
/// gravity g [length/time^2], at rest.
inline LatticeModel perturbed_lattice(long cols, long rows, double kd, double g) {
  scenes::LatticeDefinition<2> d;
  d.counts = {cols, rows};
  d.ks = 100.0;
  d.kd = kd;
  const auto lattice = scenes::make_lattice(d);
  LatticeModel m;
  m.system.resize(lattice.positions.rows(), 1.0);
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  m.system.x = lattice.positions;
  for (Index i = 0; i < m.system.x.size(); ++i) m.system.x.data()[i] += u(gen);
  m.forces.get<SpringForce>().springs = SpringList::build(m.system.size(), lattice.springs);
  m.forces.get<Gravity>().g = g;
  return m;
}

}  // namespace springs::benchmarks
