#pragma once
// The lattice the benchmarks step: the ex3 object's shape (2D) or the ex4 object's (3D) at any
// size, with every position moved by up to 0.05 L (a fixed seed) so that each spring is stretched
// or compressed.
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>

#include <array>
#include <random>

namespace springs::benchmarks {

template <int Dim>
using GravityLatticeModel = Model<Dim, ForceSet<SpringForce, Gravity>>;
using LatticeModel = GravityLatticeModel<2>;

/// A lattice of `counts` particles of mass 1 at spacing L = 1 (make_lattice: 4 springs per cell
/// in 2D, 13 neighbour offsets in 3D), ks = 100 and damping kd [force time/length], gravity g
/// [length/time^2], at rest.
template <int Dim>
GravityLatticeModel<Dim> perturbed_lattice(const std::array<long, Dim>& counts, double kd, double g) {
  scenes::LatticeDefinition<Dim> d;
  d.counts = counts;
  d.ks = 100.0;
  d.kd = kd;
  const auto lattice = scenes::make_lattice(d);
  GravityLatticeModel<Dim> m;
  m.system.resize(lattice.positions.rows(), 1.0);
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  m.system.x = lattice.positions;
  for (Index i = 0; i < m.system.x.size(); ++i) m.system.x.data()[i] += u(gen);
  m.forces.template get<SpringForce>().springs = SpringList::build(m.system.size(), lattice.springs);
  m.forces.template get<Gravity>().g = g;
  return m;
}

/// The 2D lattice of cols x rows particles.
inline LatticeModel perturbed_lattice(long cols, long rows, double kd, double g) {
  return perturbed_lattice<2>({cols, rows}, kd, g);
}

}  // namespace springs::benchmarks
