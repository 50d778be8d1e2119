#pragma once
/// \file model.hpp
/// Model<Dim, Forces, Colliders>: a system with the forces and colliders that act on it.

#include <springs/colliders/collider_set.hpp>
#include <springs/energies.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// What an integrator steps: the particle state, the force terms (a ForceSet) and the colliders
/// (a ColliderSet), all fixed at compile time.
template <int Dim, class Forces, class Colliders = NoColliders>
struct Model {
  static constexpr int dimension = Dim;
  using System = ParticleSystem<Dim>;

  System system;
  Forces forces;
  Colliders colliders;

  /// system.f = F(x, v) (Eq. 7).
  void compute_forces() { forces.compute(system, system.f); }

  /// Energies with kinetic energy from `velocity`, which must be at the same instant as x.
  Energies energies(const Matrix<Dim>& velocity) const {
    Energies e;
    e.kinetic = 0.5 * system.mass.dot(velocity.rowwise().squaredNorm());
    forces.add_energy(system, e);
    return e;
  }
};

}  // namespace springs
