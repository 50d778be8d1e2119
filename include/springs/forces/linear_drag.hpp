#pragma once
/// \file linear_drag.hpp
/// Linear drag on each particle's absolute velocity, the -0.1 V term of exercise 1.

#include <springs/energies.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// f_i += -c v_i. Dissipative: adds no energy term.
struct LinearDrag {
  double coefficient = 0.1;  ///< drag coefficient c [mass/time]

  template <int Dim>
  void accumulate(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    f.noalias() -= coefficient * s.v;
  }

  template <int Dim>
  void add_energy(const ParticleSystem<Dim>&, Energies&) const {}
};

}  // namespace springs
