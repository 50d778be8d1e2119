#pragma once
/// \file spring_force.hpp
/// The damped spring force of Eq. (5), accumulated over a CSR SpringList.

#include <springs/energies.hpp>
#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>

#include <cmath>

namespace springs {

/// Damped Hooke springs, Eq. (5):
///   f_ab = -[ ks (|r| - L) + kd (rdot . r)/|r| ] r/|r|,   r = x_a - x_b,  rdot = v_a - v_b,
/// and f_ba = -f_ab (Newton's third law). Energy 1/2 ks (|r| - L)^2 per spring.
/// A spring of zero length has no direction: the force is then NaN and the run stops there.
struct SpringForce {
  SpringList springs;

  template <int Dim>
  void accumulate(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    const Index n = springs.particle_count();
    const Index* offsets = springs.offsets.data();
    const Index* other = springs.other.data();
    const double* rest = springs.rest_length.data();
    const double* ks = springs.ks.data();
    const double* kd = springs.kd.data();
    for (Index a = 0; a < n; ++a) {
      const Vector<Dim> xa = s.x.row(a);
      const Vector<Dim> va = s.v.row(a);
      Vector<Dim> fa = Vector<Dim>::Zero();
      for (Index k = offsets[a]; k < offsets[a + 1]; ++k) {
        const Index b = other[k];
        const Vector<Dim> r = xa - s.x.row(b);
        const Vector<Dim> rdot = va - s.v.row(b);
        const double length = r.norm();
        // magnitude/|r| so that f_ab = -(magnitude/|r|) r  [force/length]
        const double scale = (ks[k] * (length - rest[k]) + kd[k] * rdot.dot(r) / length) / length;
        const Vector<Dim> fab = -scale * r;
        fa += fab;
        f.row(b) -= fab;
      }
      f.row(a) += fa;
    }
  }

  template <int Dim>
  void add_energy(const ParticleSystem<Dim>& s, Energies& e) const {
    e.spring += energy(s);
  }

  /// E_spring = sum 1/2 ks (|r| - L)^2 [energy].
  template <int Dim>
  double energy(const ParticleSystem<Dim>& s) const {
    double total = 0.0;
    for (Index a = 0; a < springs.particle_count(); ++a) {
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const double stretch = (s.x.row(a) - s.x.row(springs.other[k])).norm() - springs.rest_length[k];
        total += 0.5 * springs.ks[k] * stretch * stretch;
      }
    }
    return total;
  }
};

}  // namespace springs
