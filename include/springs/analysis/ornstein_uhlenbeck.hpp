#pragma once
/// \file ornstein_uhlenbeck.hpp
/// The stationary state of a particle under a random force and linear drag, stepped by the
/// leap-frog kick (exercise 1): a discrete Ornstein-Uhlenbeck process.

#include <cmath>

namespace springs::analysis {

/// Variance of one velocity component in the stationary state of
///   v_{n+1/2} = (1 - c dt/m) v_{n-1/2} + (dt/m) xi_n,   Var(xi) = sigma^2,
/// the leap-frog kick (Eq. 32) with drag c [mass/time] and a random force of variance sigma^2
/// [force^2]: Var(v) = sigma^2 dt / (m (2c - c^2 dt/m)) [length^2/time^2].
inline double stationary_velocity_variance(double sigma2, double c, double m, double dt) {
  return sigma2 * dt / (m * (2.0 * c - c * c * dt / m));
}

/// The variance of the mean of `series` independent stationary AR(1) series of n samples each,
/// over their variance [1]: (1/(series n)) [(1 + phi)/(1 - phi) - 2 phi (1 - phi^n)/(n (1 - phi)^2)].
/// Subtracting that sample mean lowers the measured variance by this fraction on average: near
/// phi = 1 the mean of a short series wanders with it (exercise 1: 7.7 % for 750 samples of three
/// particles at phi = 0.99), so a variance measured about its own mean is divided by 1 minus it.
inline double ar1_mean_variance_ratio(double phi, double n, double series) {
  const double q = 1.0 - phi;
  return ((1.0 + phi) / q - 2.0 * phi * (1.0 - std::pow(phi, n)) / (n * q * q)) / (series * n);
}

/// Standard error of the variance measured from n samples of a stationary AR(1) series
/// x_{n+1} = phi x_n + noise of variance `variance` (|phi| < 1), such as the velocity above with
/// phi = 1 - c dt/m. For a Gaussian series x^2 has autocorrelation phi^(2k), so the mean of x^2
/// over n samples has variance (2 variance^2 / n) (1 + phi^2) / (1 - phi^2). The leap-frog
/// velocity is a sum of about m/(c dt) kicks, Gaussian to a relative fourth cumulant of
/// kappa4(xi) (1 - phi^2)^2/(1 - phi^4) (-0.012 for exercise 1's uniform force), so the formula
/// holds to about a percent. Samples of independent series (particles, components) add to n.
/// The correlation is the model's (phi is exact), not fitted: a lag-1 estimate from a series only
/// a few correlation times long is biased low by about (1 + 3 phi)/n, which near phi = 1 would
/// shrink the error by tens of percent [variance's unit].
inline double ar1_variance_error(double variance, double phi, double n) {
  return variance * std::sqrt(2.0 * (1.0 + phi * phi) / (n * (1.0 - phi * phi)));
}

}  // namespace springs::analysis
