#pragma once
/// \file forest_ruth.hpp
/// The fourth-order symplectic composition of Forest and Ruth (Yoshida's triple jump).

#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

#include <cmath>

namespace springs {

/// Forest-Ruth / Yoshida: three velocity-Verlet steps of dt w1, dt w0, dt w1 with
///   w1 = 1/(2 - 2^{1/3}) = 1.3512,  w0 = 1 - 2 w1 = -1.7024,
/// which cancels the dt^3 error of the symmetric Verlet step. Written out with the half kicks
/// of neighbouring substeps merged (first force of each substep = last force of the one before):
///   kick w1/2, drift w1, kick (w1+w0)/2, drift w0, kick (w0+w1)/2, drift w1, kick w1/2,
/// a kick c being V += c dt M^{-1} F(X, V) and a drift d being X += d dt V; three force
/// evaluations per step. Fourth order, symplectic and time-reversible for position-only forces.
/// Stable for undamped springs while dt < 1.5734/omega_max (its amplification matrix on the
/// undamped mode, stability.hpp): the middle substep runs backwards with |w0| > 1, so the limit
/// per step is below Verlet's 2/omega although a step costs three force evaluations.
///
/// For undamped scenes. With damping each kick takes F(X, V) at the velocity it starts from,
/// as leap-frog does, so the damping term is only first order accurate (use rk4 or verlet for
/// damped scenes), and its limit falls to 0.98/omega at c = omega.
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F at X^n and the velocity
/// before the last half kick (the same thing undamped).
struct ForestRuth {
  static constexpr const char* name = "forest-ruth";
  static constexpr int order = 4;
  static constexpr bool symplectic = true;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::stages;
  static constexpr bool velocity_at_half_steps = false;

  template <class M>
  void start(M& model, double) {
    model.compute_forces();
  }

  template <class M>
  void step(M& model, double dt) {
    const double w1 = 1.0 / (2.0 - std::cbrt(2.0));
    const double w0 = 1.0 - 2.0 * w1;
    auto& s = model.system;
    const auto kick = [&](double c) { s.v.noalias() += (c * dt) * (s.inverse_mass.asDiagonal() * s.f); };
    kick(0.5 * w1);
    s.x.noalias() += (w1 * dt) * s.v;
    model.compute_forces();
    kick(0.5 * (w1 + w0));
    s.x.noalias() += (w0 * dt) * s.v;
    model.compute_forces();
    kick(0.5 * (w0 + w1));
    s.x.noalias() += (w1 * dt) * s.v;
    model.colliders.apply(s, dt);
    model.compute_forces();
    kick(0.5 * w1);
  }

  /// V^n is stored at the instant of X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }
};

}  // namespace springs
