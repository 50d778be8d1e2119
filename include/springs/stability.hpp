#pragma once
/// \file stability.hpp
/// The largest stable time step of the explicit integrators, from the highest frequency of the
/// springs linearised about the current configuration.

#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>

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

/// y = K u for the springs linearised about x, with per-spring stiffness (a 3x3 or 2x2 block)
///   K_s = ks [ n n^T + (1 - L/|r|) (I - n n^T) ],   n = r/|r|,
/// axial stiffness plus the geometric stiffness of a spring under tension. With use_damping the
/// damping matrix C_s = kd n n^T is applied instead.
template <int Dim>
void apply_spring_matrix(const ParticleSystem<Dim>& s, const SpringList& springs, const Matrix<Dim>& u,
                         Matrix<Dim>& y, bool use_damping) {
  y.setZero();
  for (Index a = 0; a < springs.particle_count(); ++a) {
    for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
      const Index b = springs.other[k];
      const Vector<Dim> r = s.x.row(a) - s.x.row(b);
      const double length = r.norm();
      const Vector<Dim> n = r / length;
      const Vector<Dim> du = u.row(a) - u.row(b);
      const double axial = n.dot(du);
      Vector<Dim> t;
      if (use_damping) {
        t = springs.kd[k] * axial * n;
      } else {
        const double geometric = 1.0 - springs.rest_length[k] / length;
        t = springs.ks[k] * (axial * n + geometric * (du - axial * n));
      }
      y.row(a) += t;
      y.row(b) -= t;
    }
  }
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

}  // namespace springs
