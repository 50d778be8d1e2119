#pragma once
/// \file backward_euler.hpp
/// Backward (implicit) Euler for stiff, strongly damped springs: Newton on the velocity change,
/// each Newton step solved by preconditioned conjugate gradients.

#include <springs/forces/force_jacobian.hpp>
#include <springs/integrators/detail/scratch.hpp>
#include <springs/integrators/force_quadrature.hpp>
#include <springs/particle_system.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace springs {

/// Backward Euler, Eqs. (14)-(15) with the right-hand side at the new time:
///   X^{n+1} = X^n + dt V^{n+1}
///   V^{n+1} = V^n + dt M^{-1} F(X^{n+1}, V^{n+1})
/// Unknown: the velocity change D = V^{n+1} - V^n, a root of
///   R(D) = M D - dt F(X^n + dt (V^n + D), V^n + D) = 0.
/// Newton: with K = -dF/dX and C = -dF/dV at the current iterate (ForceJacobian),
///   (M + dt C + dt^2 K) delta = -R(D),   D <- D + delta,
/// a symmetric positive definite system (K keeps the geometric stiffness of stretched springs
/// only) solved matrix-free by conjugate gradients with a Jacobi (diagonal) preconditioner.
/// Fixed particles (inverse mass 0) keep D = 0: their rows are left out of the system.
/// Newton starts from the explicit guess D = dt M^{-1} F^n and stops when
/// |R| <= newton_tolerance (|M D| + |dt F|), when |delta| <= newton_tolerance (|D| + |V^n|)
/// (the residual's round-off floor, eps ks |X| per spring, can lie above the first test), or
/// after max_newton_iterations; the state is then set from the last D. For linear springs
/// along their axis the Jacobian is exact and one Newton step solves the system to the CG
/// tolerance. Gravity is constant and the random force is treated explicitly (no Jacobian).
///
/// First order, not symplectic, not time-reversible. A- and L-stable: for any dt every mode
/// decays (|R(z)| = 1/|1 - z| < 1 for Re z <= 0, z = dt lambda), so it has no stability limit;
/// it damps every oscillation by a relative omega^2 dt^2/2 per step, so large steps are stable
/// but artificially dissipative: the method for ex4 part b and stiffer objects at large dt.
///
/// State between steps: system.x = X^n, system.v = V^n, system.f = F at the last Newton iterate.
/// Scratch (allocated in start()): eight N x Dim buffers and the Jacobian's per-spring data.
struct BackwardEuler {
  static constexpr const char* name = "backward-euler";
  static constexpr int order = 1;
  static constexpr bool symplectic = false;
  static constexpr bool unconditionally_stable = true;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::stages;
  static constexpr bool velocity_at_half_steps = false;

  double newton_tolerance = 1e-8;   ///< relative residual or update at which Newton stops [1]
  int max_newton_iterations = 20;   ///< Newton steps per time step at most
  double cg_tolerance = 1e-8;       ///< relative residual at which CG stops (an inexact Newton step) [1]
  long newton_iterations = 0;       ///< Newton steps taken so far (statistics)
  long cg_iterations = 0;           ///< CG iterations taken so far (statistics)

  template <class M>
  void start(M& model, double dt) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    scratch_.resize(s.size(), Dim);
    fixed_.clear();
    for (Index i = 0; i < s.size(); ++i) {
      if (s.is_fixed(i)) fixed_.push_back(i);
    }
    model.compute_forces();
    jacobian_.assemble(model.forces, s, dt * dt, dt);  // sizes its buffers once
  }

  template <class M>
  void step(M& model, double dt) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    auto x0 = scratch_.get<Dim>(0);
    auto v0 = scratch_.get<Dim>(1);
    auto change = scratch_.get<Dim>(2);  // D
    auto residual = scratch_.get<Dim>(3);
    x0 = s.x;
    v0 = s.v;
    change.noalias() = dt * (s.inverse_mass.asDiagonal() * s.f);
    bool small_update = false;
    for (int it = 0;; ++it) {
      s.v.noalias() = v0 + change;
      s.x.noalias() = x0 + dt * s.v;
      model.compute_forces();
      // -R = dt F - M D, zero on fixed particles
      residual.noalias() = dt * s.f - s.mass.asDiagonal() * change;
      for (Index i : fixed_) residual.row(i).setZero();
      const double scale = (s.mass.asDiagonal() * change).norm() + dt * s.f.norm();
      if (small_update || residual.norm() <= newton_tolerance * scale || it == max_newton_iterations) break;
      ++newton_iterations;
      jacobian_.assemble(model.forces, s, dt * dt, dt);
      solve(s, residual);  // residual <- delta
      change += residual;
      small_update = residual.norm() <= newton_tolerance * (change.norm() + v0.norm());
    }
    model.colliders.apply(s, dt);
  }

  /// V^n is stored at the instant of X^n.
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }

 private:
  /// Preconditioned conjugate gradients for A delta = b, A = M + W (W = dt C + dt^2 K from the
  /// Jacobian), P = diag(A): on return `b` holds delta. Every vector is zero on fixed rows.
  template <int Dim>
  void solve(const ParticleSystem<Dim>& s, Eigen::Map<Matrix<Dim>> b) {
    auto x = scratch_.get<Dim>(4);
    auto p = scratch_.get<Dim>(5);
    auto q = scratch_.get<Dim>(6);         // A p
    auto inv_diag = scratch_.get<Dim>(7);  // P^{-1}
    auto& r = b;                           // the residual b - A x, starting from x = 0
    inv_diag.colwise() = s.mass;
    jacobian_.add_diagonal(inv_diag);
    inv_diag = inv_diag.cwiseInverse();
    x.setZero();
    p = inv_diag.cwiseProduct(r);
    double rz = r.cwiseProduct(p).sum();
    const double stop = cg_tolerance * cg_tolerance * r.squaredNorm();
    const long limit = 2 * static_cast<long>(r.size()) + 10;
    for (long k = 0; k < limit && r.squaredNorm() > stop; ++k) {
      ++cg_iterations;
      q.noalias() = s.mass.asDiagonal() * p;
      jacobian_.add_product(p, q);
      for (Index i : fixed_) q.row(i).setZero();
      const double alpha = rz / p.cwiseProduct(q).sum();
      x += alpha * p;
      r -= alpha * q;
      const double rz_next = r.cwiseProduct(inv_diag.cwiseProduct(r)).sum();
      p = inv_diag.cwiseProduct(r) + (rz_next / rz) * p;
      rz = rz_next;
    }
    b = x;
  }

  detail::Scratch<8> scratch_;
  std::vector<Index> fixed_;
  ForceJacobian jacobian_;
};

}  // namespace springs
