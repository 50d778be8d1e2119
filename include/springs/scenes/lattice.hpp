#pragma once
/// \file lattice.hpp
/// A regular lattice of particles joined to their nearest and diagonal neighbours by springs
/// (figure 6 and section 3.9.2 of the exercise), in 2D or 3D from one template.

#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::scenes {

/// A box of counts[0] x counts[1] (x counts[2]) particles at spacing L. In 2D counts = {Nc, Nr}:
/// columns along x, rows along y; a 3D lattice adds layers along z.
template <int Dim>
struct LatticeDefinition {
  std::array<long, Dim> counts{};                ///< particles along each axis, >= 1 each
  double spacing = 1.0;                          ///< L, distance between neighbours along an axis [length]
  double ks = 100.0;                             ///< spring constant of every spring [force/length]
  double kd = 0.0;                               ///< damping constant of every spring [force time/length]
  Vector<Dim> origin = Vector<Dim>::Zero();      ///< position of particle 0, the lowest corner [length]
};

/// The built lattice: positions at rest and the springs, every one at its rest length.
/// Particle of cell (i0, i1, ...) is i0 + counts[0] (i1 + counts[1] i2): row by row from the
/// bottom in 2D, so particles 0 .. Nc-1 are the bottom row.
template <int Dim>
struct Lattice {
  std::array<long, Dim> counts{};
  Matrix<Dim> positions;        ///< one row per particle [length]
  std::vector<Spring> springs;  ///< ready for SpringList::build(positions.rows(), springs)

  Index index(const std::array<long, Dim>& cell) const {
    Index i = 0;
    for (int d = Dim - 1; d >= 0; --d) i = i * counts[d] + cell[d];
    return i;
  }
};

/// The neighbour offsets of the lattice: every o in {-1, 0, 1}^Dim whose first non-zero component
/// is +1 (one of each pair o, -o, so each spring is made once). In 2D these are the four springs
/// of figure 6: (1,0) horizontal, (0,1) vertical, (1,1) and (1,-1) diagonal, with rest length
/// |o| L = L or sqrt(2) L. In 3D the same rule gives the 13 offsets of a box with face and body
/// diagonals (rest lengths L, sqrt(2) L, sqrt(3) L), which keeps a cube from shearing.
template <int Dim>
std::vector<std::array<int, Dim>> lattice_neighbour_offsets() {
  std::vector<std::array<int, Dim>> out;
  int total = 1;
  for (int d = 0; d < Dim; ++d) total *= 3;
  for (int code = 0; code < total; ++code) {
    std::array<int, Dim> o{};
    int rest = code;
    for (int d = 0; d < Dim; ++d) {
      o[d] = rest % 3 - 1;
      rest /= 3;
    }
    int first = 0;
    for (int d = 0; d < Dim && first == 0; ++d) first = o[d];
    if (first == 1) out.push_back(o);
  }
  return out;
}

/// Builds the lattice: particle cell c at origin + L c, and a spring from each particle to the
/// particle at c + o for every neighbour offset o that stays inside the box. A 2D Nr x Nc box has
/// Nr(Nc-1) + (Nr-1)Nc + 2(Nr-1)(Nc-1) springs: 94 for 4 x 8.
template <int Dim>
Lattice<Dim> make_lattice(const LatticeDefinition<Dim>& d) {
  Index n = 1;
  for (int k = 0; k < Dim; ++k) {
    if (d.counts[k] < 1) {
      throw std::invalid_argument("lattice: need at least one particle along axis " + std::to_string(k) + ", got " +
                                  std::to_string(d.counts[k]));
    }
    n *= d.counts[k];
  }
  if (!(d.spacing > 0.0) || !std::isfinite(d.spacing)) {
    throw std::invalid_argument("lattice: spacing must be > 0 and finite, got " + std::to_string(d.spacing));
  }
  Lattice<Dim> lat;
  lat.counts = d.counts;
  lat.positions.resize(n, Dim);
  const auto offsets = lattice_neighbour_offsets<Dim>();
  lat.springs.reserve(static_cast<std::size_t>(n) * offsets.size());
  for (Index i = 0; i < n; ++i) {
    std::array<long, Dim> cell{};
    Index rest = i;
    for (int k = 0; k < Dim; ++k) {
      cell[k] = static_cast<long>(rest % d.counts[k]);
      rest /= d.counts[k];
    }
    for (int k = 0; k < Dim; ++k) lat.positions(i, k) = d.origin[k] + d.spacing * static_cast<double>(cell[k]);
    for (const auto& o : offsets) {
      std::array<long, Dim> next{};
      bool inside = true;
      double length2 = 0.0;
      for (int k = 0; k < Dim; ++k) {
        next[k] = cell[k] + o[k];
        inside = inside && next[k] >= 0 && next[k] < d.counts[k];
        length2 += static_cast<double>(o[k] * o[k]);
      }
      if (inside) lat.springs.push_back(Spring{i, lat.index(next), d.spacing * std::sqrt(length2), d.ks, d.kd});
    }
  }
  return lat;
}

}  // namespace springs::scenes
