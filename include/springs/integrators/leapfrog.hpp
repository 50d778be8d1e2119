#pragma once
/// \file leapfrog.hpp
/// The leap-frog integrator of the exercise, Eqs. (32)-(33).

#include <springs/integrators/force_quadrature.hpp>
#include <springs/integrators/fused_step.hpp>
#include <springs/integrators/split_step.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// Leap-frog (kick-drift), Eqs. (32)-(33):
///   V^{n+1/2} = V^{n-1/2} + dt M^{-1} F^n        (32, kick)
///   X^{n+1}   = X^n + dt V^{n+1/2}               (33, drift)
/// with F^n = F(X^n, V^{n-1/2}) (the exercise's approximation for velocity-dependent forces) and
/// the start-up half backward Euler step V^{-1/2} = V^0 - (dt/2) M^{-1} F(X^0, V^0).
///
/// Second order, symplectic and time-reversible for forces that depend on position only; with
/// damping (force from V^{n-1/2}) it is first order in the damping term. Stable for undamped
/// springs while dt < 2/omega_max; with a damping rate c of that mode, while
/// dt^2 omega^2 + 2 dt c < 4 (see stability.hpp).
///
/// State between steps: system.x = X^n, system.v = V^{n-1/2}, system.f = F^n (force first,
/// computed at the end of the previous step, so each step costs one force evaluation).
struct LeapFrog {
  static constexpr const char* name = "leapfrog";
  static constexpr int order = 2;
  static constexpr bool symplectic = true;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::trapezoid;
  static constexpr bool velocity_at_half_steps = true;

  template <class M>
  void start(M& model, double dt) {
    auto& s = model.system;
    model.compute_forces();
    s.v.noalias() -= (0.5 * dt) * (s.inverse_mass.asDiagonal() * s.f);
  }

  /// A model whose colliders' rule is split-step takes the step split at its contacts
  /// (detail::split_leapfrog_step). A model of springs (and gravity), without colliders or with
  /// per-particle ones (CircleSurface, SphereFloor), whose springs take the diagonal kernel steps
  /// in one fused sweep (detail::FusedLeapFrog); the same bits as the passes below.
  template <class M>
  void step(M& model, double dt) {
    if constexpr (detail::SplitsSteps<M>::value) {
      if (model.colliders.template splits_steps<M::dimension>()) {
        detail::split_leapfrog_step(model, dt);
        return;
      }
    }
    if constexpr (detail::FusedLeapFrog<M>::applies) {
      if (detail::FusedLeapFrog<M>::step(model, dt)) return;
    }
    auto& s = model.system;
    s.v.noalias() += dt * (s.inverse_mass.asDiagonal() * s.f);  // Eq. (32)
    s.x.noalias() += dt * s.v;                                   // Eq. (33)
    model.colliders.apply(s, dt);
    model.compute_forces();
  }

  /// V^n = V^{n-1/2} + (dt/2) M^{-1} F^n: the mean of V^{n-1/2} and V^{n+1/2}, i.e. the
  /// velocity at the same instant as X^n, as the report instructions ask ("velocity and
  /// position have an offset of half a time step: adjust that before computing the energy").
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double dt, Matrix<Dim>& out) const {
    out.noalias() = s.v + (0.5 * dt) * (s.inverse_mass.asDiagonal() * s.f);
  }
};

}  // namespace springs
