#pragma once
/// \file composition.hpp
/// SymmetricComposition<Coefficients>: a symmetric kick-drift-kick splitting (a symplectic
/// Runge-Kutta-Nystrom method) given by its coefficient table.

#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

#include <array>
#include <cstddef>

namespace springs {

/// One step of a symmetric BAB splitting with kick coefficients b_1..b_K and drift coefficients
/// a_1..a_{K-1} (K = Coefficients::kicks, both sequences palindromic):
///   kick b_1, drift a_1, kick b_2, ..., drift a_{K-1}, kick b_K,
/// a kick b being V += b dt M^{-1} F(X, V) and a drift a being X += a dt V. The last kick of a
/// step and the first of the next one act at the same X, so the force of the last kick is kept
/// (system.f) for the next step's first: K - 1 force evaluations per step. Consistency needs
/// sum b = sum a = 1; the order conditions beyond that are the coefficient table's (each table
/// names its source). Every kick and drift is an exact flow of a part of a separable
/// Hamiltonian, so the method is symplectic, and palindromic coefficients make it
/// time-reversible (even order). Velocity Verlet is K = 2, b = (1/2, 1/2), a = (1).
///
/// For undamped scenes: with damping each kick takes F(X, V) at the velocity it starts from,
/// so the damping term is only first order accurate. The stability limit on an undamped mode
/// is a property of the coefficients (stability.hpp, from the amplification matrix).
/// Colliders act after the last drift, as in every integrator here.
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F at X^n (and at the
/// velocity before the last kick: the same thing undamped).
template <class Coefficients>
struct SymmetricComposition {
  static constexpr const char* name = Coefficients::name;
  static constexpr int order = Coefficients::order;
  static constexpr bool symplectic = true;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::stages;
  static constexpr bool velocity_at_half_steps = false;
  static constexpr std::size_t kicks = Coefficients::kick.size();
  static_assert(Coefficients::drift.size() + 1 == kicks, "a BAB splitting has one drift fewer than kicks");

  template <class M>
  void start(M& model, double) {
    model.compute_forces();
  }

  template <class M>
  void step(M& model, double dt) {
    auto& s = model.system;
    const auto kick = [&](double b) { s.v.noalias() += (b * dt) * (s.inverse_mass.asDiagonal() * s.f); };
    kick(Coefficients::kick[0]);
    for (std::size_t i = 0; i + 1 < kicks; ++i) {
      s.x.noalias() += (Coefficients::drift[i] * dt) * s.v;
      if (i + 2 == kicks) model.colliders.apply(s, dt);
      model.compute_forces();
      kick(Coefficients::kick[i + 1]);
    }
  }

  /// V^n is stored at the instant of X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }
};

}  // namespace springs
