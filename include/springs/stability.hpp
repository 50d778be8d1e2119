#pragma once
/// \file stability.hpp
/// The largest stable time step of every integrator, from the highest frequency of the springs
/// linearised about the current configuration and the damping rate of that mode.

#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_jacobian.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/interrupt.hpp>
#include <springs/model.hpp>
#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace springs {

/// The stiffest mode of a spring system and the time steps it allows.
struct StabilityEstimate {
  double omega_max = 0.0;     ///< highest angular frequency of the undamped springs [1/time]
  double damping_rate = 0.0;  ///< c of that mode: its damping force per velocity per mass [1/time]
  double leapfrog_dt = std::numeric_limits<double>::infinity();  ///< leap-frog limit [time]
  double euler_dt = 0.0;      ///< explicit Euler limit [time]; 0 = unstable at every dt
};

namespace detail {

/// y = K u (use_damping false) or y = C u (true) for the springs linearised about x, with the
/// exact geometric stiffness (SpringJacobian, GeometricStiffness::full).
template <int Dim>
void apply_spring_matrix(const ParticleSystem<Dim>& s, const SpringList& springs, const Matrix<Dim>& u,
                         Matrix<Dim>& y, bool use_damping) {
  SpringJacobian jacobian;
  jacobian.assemble(springs, s, use_damping ? 0.0 : 1.0, use_damping ? 1.0 : 0.0, GeometricStiffness::full);
  y.setZero();
  jacobian.add_product(springs, u, y);
}

}  // namespace detail

/// Power iteration on M^{-1/2} K M^{-1/2} (fixed particles excluded) for omega_max^2, then the
/// Rayleigh quotient of the damping matrix on the same mode for its damping rate c, and from
/// them the time-step limits:
///   leap-frog (force from V^{n-1/2}): stable while dt^2 omega^2 + 2 dt c < 4, so
///     dt_max = (-c + sqrt(c^2 + 4 omega^2)) / omega^2   (= 2/omega without damping);
///   explicit Euler: |1 + dt lambda| < 1 for lambda = -c/2 +- i sqrt(omega^2 - c^2/4) gives
///     dt_max = c / omega^2   (0 without damping: unstable at every dt).
/// With several modes the stiffest one limits dt when c grows with omega^2 (kd/ks the same for
/// every spring, as in every scene here).
template <int Dim>
StabilityEstimate estimate_stability(const ParticleSystem<Dim>& s, const SpringList& springs,
                                     int max_iterations = 500, double tolerance = 1e-9) {
  StabilityEstimate est;
  const Index n = s.size();
  if (springs.empty() || n == 0) return est;
  const ScalarArray inv_sqrt_m = s.inverse_mass.cwiseSqrt();
  Matrix<Dim> u(n, Dim), y(n, Dim), z(n, Dim);
  // Deterministic start vector with components in all directions.
  for (Index i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) u(i, d) = std::sin(1.0 + 12.9898 * static_cast<double>(i) + 78.233 * d);
  }
  u = inv_sqrt_m.asDiagonal() * u;
  double lambda = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    throw_if_interrupted();  // an iteration of a 10^6-particle net takes ~0.05 s; 500 of them, half a minute
    const double norm = u.norm();
    if (!(norm > 0.0)) return est;
    u /= norm;
    z = inv_sqrt_m.asDiagonal() * u;
    detail::apply_spring_matrix(s, springs, z, y, false);
    y = inv_sqrt_m.asDiagonal() * y;
    const double next = u.cwiseProduct(y).sum();  // Rayleigh quotient u^T A u
    u = y;
    if (std::abs(next - lambda) <= tolerance * std::abs(next)) {
      lambda = next;
      break;
    }
    lambda = next;
  }
  const double omega2 = std::abs(lambda);
  if (!(omega2 > 0.0)) return est;
  u /= u.norm();
  z = inv_sqrt_m.asDiagonal() * u;
  detail::apply_spring_matrix(s, springs, z, y, true);
  const double c = z.cwiseProduct(y).sum();  // u^T M^{-1/2} C M^{-1/2} u
  est.omega_max = std::sqrt(omega2);
  est.damping_rate = c;
  est.leapfrog_dt = (-c + std::sqrt(c * c + 4.0 * omega2)) / omega2;
  est.euler_dt = c / omega2;
  return est;
}

namespace detail {

/// F = -m (omega^2 x + c v) on every particle: the damped mode x'' + c x' + omega^2 x = 0 that
/// the linearised springs reduce to along their stiffest eigenvector.
struct ModeForce {
  double omega2 = 0.0;  ///< omega^2 [1/time^2]
  double c = 0.0;       ///< damping rate [1/time]

  template <int Dim>
  void accumulate(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    f.noalias() -= s.mass.asDiagonal() * (omega2 * s.x + c * s.v);
  }
  template <int Dim>
  void add_energy(const ParticleSystem<Dim>&, Energies&) const {}
};

/// det(x I - A) of a 3 x 3 matrix, from the entries of x I - A: near an eigenvalue they are
/// small, so the residual is accurate where the expanded polynomial's coefficients are not.
inline double characteristic_value(const Eigen::Matrix3d& a, double x) {
  const Eigen::Matrix3d m = x * Eigen::Matrix3d::Identity() - a;
  return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
         m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

/// A real eigenvalue estimate x of `a` refined by Newton steps on det(x I - A), whose derivative
/// is the sum of the principal 2 x 2 minors of x I - A; kept only while the residual falls.
inline double polish_real_eigenvalue(const Eigen::Matrix3d& a, double x) {
  double px = characteristic_value(a, x);
  for (int it = 0; it < 4 && px != 0.0; ++it) {
    const Eigen::Matrix3d m = x * Eigen::Matrix3d::Identity() - a;
    const double dp = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0) +
                      m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    if (dp == 0.0) break;
    const double y = x - px / dp;
    const double py = characteristic_value(a, y);
    if (!(std::abs(py) < std::abs(px))) break;
    x = y;
    px = py;
  }
  return x;
}

/// Spectral radius max |lambda_i| of a real 3 x 3 matrix from its characteristic polynomial
/// lambda^3 + a2 lambda^2 + a1 lambda + a0 (a2 = -tr A, a1 = the sum of the principal 2 x 2
/// minors, a0 = -det A): a real root r by bisection on the Cauchy bound |lambda| <= 1 + max|a_i|
/// (a real cubic has one), then the quotient lambda^2 + b1 lambda + b0 by synthetic division,
/// whose complex pair has |lambda|^2 = b0; real roots are polished on det(lambda I - A) itself,
/// so two close real eigenvalues (an overdamped mode at small dt: 1 and 1 - c dt) come out
/// as accurate as a QR eigensolver's rather than eps / (their distance). A fraction of a QR
/// eigensolver's compile time: this is compiled in every build that estimates a stable dt.
inline double spectral_radius(const Eigen::Matrix3d& a) {
  const double a2 = -a.trace();
  const double a1 = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0) + a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0) +
                    a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  const double a0 = -characteristic_value(a, 0.0) * -1.0;
  const auto p = [&](double x) { return ((x + a2) * x + a1) * x + a0; };
  double lo = -(1.0 + std::max({std::abs(a2), std::abs(a1), std::abs(a0)}));
  double hi = -lo;  // p(lo) < 0 < p(hi)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (p(mid) <= 0.0 ? lo : hi) = mid;
  }
  const double r = polish_real_eigenvalue(a, 0.5 * (lo + hi));
  const double b1 = a2 + r, b0 = a1 + r * b1;
  const double disc = b1 * b1 - 4.0 * b0;
  double pair;
  if (disc < 0.0) {
    pair = std::sqrt(b0);
  } else {
    const double q = -0.5 * (b1 + std::copysign(std::sqrt(disc), b1));  // no cancellation
    pair = std::abs(polish_real_eigenvalue(a, q));
    if (q != 0.0) pair = std::max(pair, std::abs(polish_real_eigenvalue(a, b0 / q)));
  }
  return std::max(std::abs(r), pair);
}

/// The amplification matrix of one step of the integrator `I` on the mode at time step dt.
/// Every integrator's state between steps is (x, v, f) and its step is linear in it for a
/// linear force, so stepping the three unit states of one particle gives the 3 x 3 matrix of
/// the integrator's own code, not of a transcription of it.
template <class I>
Eigen::Matrix3d amplification_matrix(double omega, double c, double dt) {
  Model<2, ForceSet<ModeForce>> model;
  model.system.resize(1, 1.0);
  model.forces.get<ModeForce>() = ModeForce{omega * omega, c};
  I integrator;
  integrator.start(model, dt);
  Eigen::Matrix3d a;
  for (int j = 0; j < 3; ++j) {
    auto& s = model.system;
    s.x.setZero();
    s.v.setZero();
    s.f.setZero();
    s.x(0, 0) = j == 0 ? 1.0 : 0.0;
    s.v(0, 0) = j == 1 ? 1.0 : 0.0;
    s.f(0, 0) = j == 2 ? 1.0 : 0.0;
    integrator.step(model, dt);
    a.col(j) << s.x(0, 0), s.v(0, 0), s.f(0, 0);
  }
  return a;
}

/// Spectral radius of one step of the integrator `I` on the mode at time step dt.
template <class I>
double mode_amplification(double omega, double c, double dt) {
  return spectral_radius(amplification_matrix<I>(omega, c, dt));
}

}  // namespace detail

/// Largest dt at which integrator `I` is stable on the mode x'' + c x' + omega^2 x = 0: the
/// first dt where the spectral radius of its amplification matrix exceeds 1 (by more than
/// 1e-12, for round-off), found by a geometric scan in rate*dt = max(omega, c) dt from 1e-4 to
/// 1e3 in steps of 2 %, then bisection. Returns 0 when unstable already at rate*dt = 1e-4
/// (explicit Euler undamped), infinity for unconditionally stable methods or when
/// omega = c = 0. The results, undamped (c = 0) and overdamped (omega = 0), checked by the tests:
///   leapfrog, symplectic-euler, verlet:  2/omega;  with damping leap-frog's closed form
///       (-c + sqrt(c^2 + 4 omega^2))/omega^2, verlet slightly different (its predictor);
///   euler:        0 undamped, c/omega^2 damped (c < 2 omega), 2/c overdamped;
///   rk4:          2 sqrt(2)/omega = 2.828/omega undamped, 2.785/c overdamped;
///   forest-ruth:  1.573/omega undamped;
///   blanes-moan4: 5.027/omega undamped (6 force evaluations: 0.84/omega per evaluation);
///   blanes-moan6: 9.074/omega undamped (11 evaluations: 0.82/omega per evaluation);
///   dopri5-fixed: 0.997/omega undamped (|R(iy)| = 1 + 3e-3 at y = 1.5: weakly unstable beyond),
///       3.307/c overdamped;
///   tsit5-fixed:  0.478/omega undamped, 3.507/c overdamped;
///   backward-euler and the adaptive dopri5, tsit5: infinity (they keep their internal step inside
///       the stability region itself, embedded_runge_kutta.hpp, so any output interval is fine).
template <class I>
double stable_time_step(double omega, double c) {
  if constexpr (I::unconditionally_stable || is_adaptive_v<I>) {
    return std::numeric_limits<double>::infinity();
  } else {
    const double rate = std::max(omega, c);
    if (!(rate > 0.0)) return std::numeric_limits<double>::infinity();
    // In units of 1/rate (every integrator commutes with a change of time unit), so that the
    // amplification matrix has entries of order 1 and its eigenvalues are accurate to ~eps.
    const double w = omega / rate, d = c / rate;
    const auto stable = [&](double h) { return detail::mode_amplification<I>(w, d, h) <= 1.0 + 1e-12; };
    double lo = 1e-4;
    if (!stable(lo)) return 0.0;
    double hi = lo;
    while (stable(hi)) {
      lo = hi;
      hi *= 1.02;
      if (hi > 1e3) return std::numeric_limits<double>::infinity();
    }
    for (int it = 0; it < 60 && hi - lo > 1e-12 * lo; ++it) {
      const double mid = 0.5 * (lo + hi);
      (stable(mid) ? lo : hi) = mid;
    }
    return lo / rate;
  }
}

/// stable_time_step of integrator `kind` on the mode (omega, c) [time].
inline double stable_time_step(IntegratorKind kind, double omega, double c) {
  return with_integrator(kind, [&](auto integrator) { return stable_time_step<decltype(integrator)>(omega, c); });
}

/// stable_time_step of integrator `kind` on the stiffest mode of an estimate [time].
inline double stable_time_step(IntegratorKind kind, const StabilityEstimate& e) {
  return stable_time_step(kind, e.omega_max, e.damping_rate);
}

}  // namespace springs
