#pragma once
/// \file explicit_euler.hpp
/// Euler's explicit method for the equations of motion, Eqs. (14)-(15), for comparison.

#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// Explicit Euler, Eqs. (14)-(15):
///   X^{n+1} = X^n + dt V^n                        (14)
///   V^{n+1} = V^n + dt M^{-1} F(X^n, V^n)         (15)
/// First order, not symplectic. For an undamped spring the energy grows by a factor
/// (1 + omega^2 dt^2) every step: unstable at every dt. With a damping rate c it is stable while
/// dt < c/omega^2.
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F^n.
struct ExplicitEuler {
  static constexpr const char* name = "euler";
  static constexpr int order = 1;
  static constexpr bool symplectic = false;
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
    s.x.noalias() += dt * s.v;                                   // Eq. (14)
    s.v.noalias() += dt * (s.inverse_mass.asDiagonal() * s.f);  // Eq. (15)
    model.colliders.apply(s, dt);
    model.compute_forces();
  }

  /// V^n is already at the same instant as X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }
};

}  // namespace springs
