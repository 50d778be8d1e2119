#pragma once
/// \file modified_energy.hpp
/// Leap-frog's modified energy: the quantity the step keeps to O(dt^4) on smooth conservative
/// forces, so that a contact's effect on the energy can be told from the step's own O(dt^2)
/// oscillation (docs/contacts.md).

#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>
#include <springs/types.hpp>

namespace springs::analysis {

/// v.K v for the springs' stiffness matrix K = d^2 E_spring / dx^2 at s.x [energy/time^2]:
///   sum_springs ks [ (dv.n)^2 + (1 - L/r) (|dv|^2 - (dv.n)^2) ],
/// with r = |x_a - x_b|, n = (x_a - x_b)/r, dv = v_a - v_b (the Hessian of 1/2 ks (r - L)^2 is
/// ks [n n^T + (1 - L/r)(I - n n^T)] on the pair). Gravity's potential is linear: no term.
template <int Dim>
double spring_stiffness_form(const ParticleSystem<Dim>& s, const SpringList& springs, const Matrix<Dim>& v) {
  double q = 0.0;
  for (Index a = 0; a < springs.particle_count(); ++a) {
    for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const Index b = springs.other[kk];
      const Vector<Dim> d = s.x.row(a) - s.x.row(b);
      const double r = d.norm();
      const Vector<Dim> dv = v.row(a) - v.row(b);
      const double along = dv.dot(d) / r;
      q += springs.ks[kk] * (along * along + (1.0 - springs.rest_length[kk] / r) * (dv.squaredNorm() - along * along));
    }
  }
  return q;
}

/// The modified energy of leap-frog (velocity Verlet, kick-drift-kick) to second order,
///   E~ = E + dt^2 ( v.K v / 12 - sum_i |F_i|^2 / (24 m_i) ),
/// from the symmetric Baker-Campbell-Hausdorff expansion of the splitting (Hairer, Lubich and
/// Wanner, Geometric Numerical Integration, IX.8), at the synchronised velocity v and the force
/// s.f at s.x, `energy` the model's E = E_k + E_p + E_spring there. Check: for a harmonic
/// oscillator it is, up to a multiple of E, the invariant p^2 + w^2 q^2 (1 - dt^2 w^2/4) that
/// velocity Verlet keeps exactly. Springs and gravity only (no damping: then there is none).
template <int Dim>
double leapfrog_modified_energy(const ParticleSystem<Dim>& s, const SpringList& springs, const Matrix<Dim>& v,
                                double energy, double dt) {
  double f2 = 0.0;
  for (Index i = 0; i < s.size(); ++i) {
    if (!s.is_fixed(i)) f2 += s.f.row(i).squaredNorm() * s.inverse_mass[i];
  }
  return energy + dt * dt * (spring_stiffness_form(s, springs, v) / 12.0 - f2 / 24.0);
}

}  // namespace springs::analysis
