#pragma once
/// \file rotating_spring.hpp
/// Closed forms for two equal masses on a spring rotating about their centre of mass
/// (exercise 2d).
///
/// With the spring length l, reduced mass mu = m/2 and angular momentum about the centre of mass
/// J = mu l^2 omega (conserved: the spring force is central), the length obeys
///   mu l'' = J^2/(mu l^3) - ks (l - L)
/// i.e. motion in the effective potential U(l) = J^2/(2 mu l^2) + ks (l - L)^2 / 2.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace springs::analysis {

/// Parameters of the rotating two-body spring.
struct RotatingSpring {
  double mass = 1.0;              ///< mass of each particle m [mass]
  double ks = 10.0;               ///< spring constant [force/length]
  double rest_length = 1.0;       ///< L [length]
  double angular_momentum = 9.0;  ///< J about the centre of mass [mass length^2/time]

  double reduced_mass() const { return 0.5 * mass; }

  /// U(l) = J^2/(2 mu l^2) + ks (l - L)^2/2 [energy].
  double effective_potential(double l) const {
    const double mu = reduced_mass();
    return angular_momentum * angular_momentum / (2.0 * mu * l * l) + 0.5 * ks * (l - rest_length) * (l - rest_length);
  }

  /// The equilibrium length l_eq where U'(l) = 0: J^2/(mu l^3) = ks (l - L), i.e. the spring's
  /// tension supplies the centripetal force of the circular orbit. l_eq > L whenever J != 0.
  double equilibrium_length() const {
    const double mu = reduced_mass();
    auto g = [&](double l) { return angular_momentum * angular_momentum / (mu * l * l * l) - ks * (l - rest_length); };
    // g decreases monotonically for l > 0; bracket the root and bisect.
    double lo = rest_length, hi = rest_length;
    while (g(hi) > 0.0) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (g(mid) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  /// Angular velocity of the circular orbit at l: omega = J/(mu l^2) [1/time].
  double angular_velocity(double l) const { return angular_momentum / (reduced_mass() * l * l); }

  /// The two turning points l_min <= l_eq <= l_max of radial motion with energy E (U(l) = E).
  /// Throws if E is below the minimum of U.
  std::pair<double, double> turning_points(double energy) const {
    const double leq = equilibrium_length();
    if (energy < effective_potential(leq)) throw std::invalid_argument("energy below the effective potential minimum");
    auto root = [&](double a, double b) {  // U - E changes sign on [a, b]
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (a + b);
        const bool same = (effective_potential(mid) - energy > 0.0) == (effective_potential(a) - energy > 0.0);
        (same ? a : b) = mid;
      }
      return 0.5 * (a + b);
    };
    double lo = leq, hi = leq;
    while (effective_potential(lo) < energy) lo *= 0.5;
    while (effective_potential(hi) < energy) hi *= 2.0;
    return {root(lo, leq), root(leq, hi)};
  }
};

/// Time for a damped spring's amplitude to fall to `fraction` of its start, from
///   r'' + 2 (kd/m) r' + 2 (ks/m) r = 0   (exercise 2c, r = |x1 - x2| - L):
/// turning-point amplitudes decay as exp(-(kd/m) t), so t = ln(1/fraction) m / kd [time].
inline double damped_spring_decay_time(double mass, double kd, double fraction) {
  if (!(kd > 0.0)) return std::numeric_limits<double>::infinity();
  return std::log(1.0 / fraction) * mass / kd;
}

}  // namespace springs::analysis
