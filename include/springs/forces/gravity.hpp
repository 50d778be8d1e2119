#pragma once
/// \file gravity.hpp
/// Uniform gravity along -y (the last coordinate in 2D, y in 3D as well: "up" is +y).

#include <springs/energies.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// f_i += -m_i g e_y;  E_p = sum m_i g y_i  (section 2.1.2, "external forces, like gravity (m g)").
struct Gravity {
  double g = 1.0;  ///< gravitational acceleration [length/time^2], acting along -y

  template <int Dim>
  void accumulate(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    f.col(1) -= g * s.mass;
  }

  template <int Dim>
  void add_energy(const ParticleSystem<Dim>& s, Energies& e) const {
    e.potential += g * s.mass.dot(s.x.col(1));
  }
};

}  // namespace springs
