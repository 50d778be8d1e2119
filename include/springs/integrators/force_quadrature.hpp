#pragma once
/// \file force_quadrature.hpp
/// ForceQuadrature: how a step's velocity update weighs the force over the step, as seen by an
/// observer that has only the force system.f holds between steps.

namespace springs {

/// Every integrator states its own as `static constexpr ForceQuadrature force_quadrature`. An
/// observer that sums a force over the steps (an impulse, a work) with the same quadrature
/// replays the integrator's own sum, so its books close to round-off; with any other quadrature
/// they close to the method's accuracy only. F^n is system.f after step n.
enum class ForceQuadrature {
  left_sum,   ///< dt F^n over step n -> n+1, the force at the step's start (euler, symplectic-euler)
  trapezoid,  ///< dt (F^n + F^{n+1})/2 (leap-frog, with its velocities synchronised)
  /// dt (F^n + F^{n+1})/2, with the velocity-dependent forces in F taken at a predicted velocity,
  /// not at the stored system.v (verlet): a force the observer recomputes from system.v (a drag)
  /// is replayed exactly only when it is zero
  trapezoid_predicted,
  /// forces at points the observer does not see: inner stages (rk4, forest-ruth, blanes-moan,
  /// dopri5, tsit5) or Newton iterates (backward-euler)
  stages
};

}  // namespace springs
