#pragma once
/// \file symplectic_euler.hpp
/// Symplectic (semi-implicit) Euler: leap-frog's kick-drift with the velocity read at integer steps.

#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// Symplectic Euler (kick, then drift with the new velocity):
///   V^{n+1} = V^n + dt M^{-1} F(X^n, V^n)
///   X^{n+1} = X^n + dt V^{n+1}
/// The same map as leap-frog, Eqs. (32)-(33), but started from V^0 itself (no half step back)
/// and with V read as the velocity at the same instant as X: that reading costs an O(dt)
/// offset, so the method is first order. Symplectic for position-only forces (it is the
/// composition of two shears), not time-reversible (its adjoint drifts first).
/// Stability: the map is leap-frog's, so dt < 2/omega_max undamped and
/// dt^2 omega^2 + 2 dt c < 4 with damping rate c (stability.hpp).
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F(X^n, V^n).
struct SymplecticEuler {
  static constexpr const char* name = "symplectic-euler";
  static constexpr int order = 1;
  static constexpr bool symplectic = true;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::left_sum;
  static constexpr bool velocity_at_half_steps = false;

  template <class M>
  void start(M& model, double) {
    model.compute_forces();
  }

  template <class M>
  void step(M& model, double dt) {
    auto& s = model.system;
    s.v.noalias() += dt * (s.inverse_mass.asDiagonal() * s.f);  // kick
    s.x.noalias() += dt * s.v;                                   // drift
    model.colliders.apply(s, dt);
    model.compute_forces();
  }

  /// V^n is stored at the instant of X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }
};

}  // namespace springs
