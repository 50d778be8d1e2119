#pragma once
/// \file runge_kutta4.hpp
/// The classical fourth-order Runge-Kutta method on the first-order system X' = V, V' = M^{-1} F.

#include <springs/integrators/detail/scratch.hpp>
#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

namespace springs {

/// Classical RK4 on y = (X, V), y' = (V, M^{-1} F(X, V)):
///   k1 = g(y^n),  k2 = g(y^n + dt/2 k1),  k3 = g(y^n + dt/2 k2),  k4 = g(y^n + dt k3),
///   y^{n+1} = y^n + dt/6 (k1 + 2 k2 + 2 k3 + k4),
/// with the velocity-dependent damping evaluated at each stage's own V, so fourth order with
/// or without damping. Four force evaluations per step (k1 is the force kept from the last one).
/// Not symplectic, not time-reversible: on an undamped oscillator |R(i omega dt)|^2 =
/// 1 - (omega dt)^6/72 + (omega dt)^8/576 < 1, so the energy decays slowly, by a relative
/// (omega dt)^6/72 per step. Stable where |R(dt lambda)| <= 1 for the modes' eigenvalues
/// lambda: dt < 2 sqrt(2)/omega = 2.83/omega undamped (imaginary axis), dt < 2.785/c for an
/// overdamped mode (real axis), in between for a damped one (stability.hpp).
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F(X^n, V^n).
/// Scratch: four N x Dim buffers, allocated in start().
struct RungeKutta4 {
  static constexpr const char* name = "rk4";
  static constexpr int order = 4;
  static constexpr bool symplectic = false;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::stages;
  static constexpr bool velocity_at_half_steps = false;

  template <class M>
  void start(M& model, double) {
    model.compute_forces();
    scratch_.resize(model.system.size(), M::dimension);
  }

  template <class M>
  void step(M& model, double dt) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    auto x0 = scratch_.get<Dim>(0);
    auto v0 = scratch_.get<Dim>(1);
    auto sum_x = scratch_.get<Dim>(2);  // k1 + 2 k2 + 2 k3 for X
    auto sum_v = scratch_.get<Dim>(3);  // the same for V
    const auto a = [&s] { return s.inverse_mass.asDiagonal() * s.f; };  // M^{-1} F of the current stage
    x0 = s.x;
    v0 = s.v;
    // k1 = (V^n, a^n); stage 2 at y^n + dt/2 k1
    sum_x = s.v;
    sum_v.noalias() = a();
    s.x.noalias() = x0 + (0.5 * dt) * s.v;
    s.v.noalias() = v0 + (0.5 * dt) * a();
    model.compute_forces();
    // k2 = (V, a) of stage 2; stage 3 at y^n + dt/2 k2 (X first: it reads stage 2's V)
    sum_x.noalias() += 2.0 * s.v;
    sum_v.noalias() += 2.0 * a();
    s.x.noalias() = x0 + (0.5 * dt) * s.v;
    s.v.noalias() = v0 + (0.5 * dt) * a();
    model.compute_forces();
    // k3 of stage 3; stage 4 at y^n + dt k3
    sum_x.noalias() += 2.0 * s.v;
    sum_v.noalias() += 2.0 * a();
    s.x.noalias() = x0 + dt * s.v;
    s.v.noalias() = v0 + dt * a();
    model.compute_forces();
    // y^{n+1} = y^n + dt/6 (k1 + 2 k2 + 2 k3 + k4)
    s.x.noalias() = x0 + (dt / 6.0) * (sum_x + s.v);
    s.v.noalias() = v0 + (dt / 6.0) * (sum_v + a());
    model.colliders.apply(s, dt);
    model.compute_forces();
  }

  /// V^n is stored at the instant of X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }

 private:
  detail::Scratch<4> scratch_;
};

}  // namespace springs
