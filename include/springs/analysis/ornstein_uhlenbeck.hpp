#pragma once
/// \file ornstein_uhlenbeck.hpp
/// The stationary state of a particle under a random force and linear drag, stepped by the
/// leap-frog kick (exercise 1): a discrete Ornstein-Uhlenbeck process.

namespace springs::analysis {

/// Variance of one velocity component in the stationary state of
///   v_{n+1/2} = (1 - c dt/m) v_{n-1/2} + (dt/m) xi_n,   Var(xi) = sigma^2,
/// the leap-frog kick (Eq. 32) with drag c [mass/time] and a random force of variance sigma^2
/// [force^2]: Var(v) = sigma^2 dt / (m (2c - c^2 dt/m)) [length^2/time^2].
inline double stationary_velocity_variance(double sigma2, double c, double m, double dt) {
  return sigma2 * dt / (m * (2.0 * c - c * c * dt / m));
}

}  // namespace springs::analysis
