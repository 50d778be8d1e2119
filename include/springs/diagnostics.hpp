#pragma once
/// \file diagnostics.hpp
/// Quantities derived from the state for the analysis of a run: the split of the kinetic energy
/// into the motion of the centre of mass and the motion relative to it (exercise 3: the heat).

#include <springs/particle_system.hpp>

namespace springs {

/// Kinetic energy of the centre-of-mass motion, E_cm = 1/2 M |V_cm|^2 [energy], with V_cm the
/// mass-weighted mean of `v` (which must be at the same instant as x, see
/// Integrator::synchronized_velocity).
template <int Dim>
double translational_kinetic_energy(const ParticleSystem<Dim>& s, const Matrix<Dim>& v) {
  return 0.5 * s.total_mass() * s.centre_of_mass_velocity(v).squaredNorm();
}

/// Internal kinetic energy, the kinetic energy relative to the centre of mass [energy]:
///   E_int = 1/2 sum m_i |v_i - V_cm|^2  (= E_k - E_cm, by the definition of V_cm).
/// It holds the rotation and the vibrations of the particles: in exercise 3, where the collisions
/// are elastic and kd = 0, the energy that friction takes from the sliding motion ends up here and
/// in the springs. Summed directly (not as E_k - E_cm) so that it has no cancellation error.
template <int Dim>
double internal_kinetic_energy(const ParticleSystem<Dim>& s, const Matrix<Dim>& v) {
  const Vector<Dim> vc = s.centre_of_mass_velocity(v);
  double e = 0.0;
  for (Index i = 0; i < s.size(); ++i) e += s.mass[i] * (v.row(i) - vc).squaredNorm();
  return 0.5 * e;
}

}  // namespace springs
