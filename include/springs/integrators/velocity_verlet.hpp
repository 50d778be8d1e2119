#pragma once
/// \file velocity_verlet.hpp
/// Velocity Verlet with synchronised velocities, second order with velocity-dependent damping.

#include <springs/integrators/detail/scratch.hpp>
#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// Velocity Verlet (kick-drift-kick):
///   V^{n+1/2} = V^n + (dt/2) M^{-1} F(X^n, V^n)
///   X^{n+1}   = X^n + dt V^{n+1/2}
///   V^{n+1}   = V^{n+1/2} + (dt/2) M^{-1} F(X^{n+1}, V^{n+1})
/// The last line is implicit in V^{n+1} when F depends on V (the spring damping of Eq. 5, drag).
/// Taking F(X^{n+1}, V^{n+1/2}) there instead, as plain Verlet codes do, errs by
/// (dt/2) C (V^{n+1} - V^{n+1/2}) = O(dt^2) per step and makes the method first order.
/// Here V^{n+1} in the force is replaced by the predictor
///   V* = V^{n+1/2} + (dt/2) M^{-1} F^n,
/// which differs from V^{n+1} by (dt/2) M^{-1} (F^{n+1} - F^n) = O(dt^2); the force then errs by
/// C O(dt^2), the velocity by O(dt^3) per step, and the method stays second order with one
/// force evaluation per step. (It is one step of the fixed-point iteration on the damping term,
/// started from an O(dt^2) guess instead of V^{n+1/2}.) The force kept for the next step's first
/// kick is F(X^{n+1}, V*), again an O(dt^3) error per step.
///
/// Undamped, the predictor drops out: exactly velocity Verlet, second order, symplectic and
/// time-reversible, stable for dt < 2/omega_max. With damping it is neither symplectic nor
/// reversible (the motion is not), and the predictor costs stability: from its amplification
/// matrix on the damped mode (stability.hpp) dt < 1.64/omega at c = 0.2 omega (leap-frog
/// 1.81/omega), dt < 1/c overdamped (leap-frog 2/c); for the ex4 part b object 0.00275 against
/// leap-frog's 0.00530. The price of second order with one explicit force evaluation.
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F(X^n, V*^n).
/// Scratch: one N x Dim buffer, allocated in start().
struct VelocityVerlet {
  static constexpr const char* name = "verlet";
  static constexpr int order = 2;
  static constexpr bool symplectic = true;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::trapezoid_predicted;
  static constexpr bool velocity_at_half_steps = false;

  template <class M>
  void start(M& model, double) {
    model.compute_forces();
    scratch_.resize(model.system.size(), M::dimension);
  }

  template <class M>
  void step(M& model, double dt) {
    auto& s = model.system;
    auto half_kick = scratch_.get<M::dimension>(0);
    half_kick.noalias() = (0.5 * dt) * (s.inverse_mass.asDiagonal() * s.f);  // (dt/2) M^{-1} F^n
    s.v += half_kick;                                                         // V^{n+1/2}
    s.x.noalias() += dt * s.v;                                                // X^{n+1}
    model.colliders.apply(s, dt);
    half_kick += s.v;  // V* = V^{n+1/2} + (dt/2) M^{-1} F^n
    s.v.swap(half_kick);  // element-wise: s.v = V*, half_kick = V^{n+1/2}
    model.compute_forces();  // F(X^{n+1}, V*)
    s.v.noalias() = half_kick + (0.5 * dt) * (s.inverse_mass.asDiagonal() * s.f);  // V^{n+1}
  }

  /// V^n is stored at the instant of X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }

 private:
  detail::Scratch<1> scratch_;
};

}  // namespace springs
