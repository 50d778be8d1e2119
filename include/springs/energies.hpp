#pragma once
/// \file energies.hpp
/// The energy bookkeeping of section 2.1.2:  E_tot = E_k + E_p + E_spring.

namespace springs {

/// Energies of a system at one instant [energy = mass length^2/time^2].
struct Energies {
  double kinetic = 0.0;    ///< E_k = sum 1/2 m |v|^2
  double potential = 0.0;  ///< E_p, potential energy of external fields (gravity: sum m g y)
  double spring = 0.0;     ///< E_spring = sum 1/2 ks (|r| - L)^2
  double total() const { return kinetic + potential + spring; }
};

/// The energies as four columns of a time series, E_k, E_p, E_spring, E_tot
/// (springs/io/describe.hpp): a row type describes them with describe(f, energies).
template <class F>
void describe(F& f, const Energies& e) {
  f.field("E_k", e.kinetic, "energy", "kinetic energy, sum 1/2 m |v|^2");
  f.field("E_p", e.potential, "energy", "potential energy in gravity, sum m g y (0 without gravity)");
  f.field("E_spring", e.spring, "energy", "spring energy, sum 1/2 ks (|r| - L)^2");
  f.field("E_tot", e.total(), "energy", "E_k + E_p + E_spring");
}

}  // namespace springs
