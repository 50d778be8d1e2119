#pragma once
/// \file box.hpp
/// Box<Dim>: the rectangular container of the hard-sphere gas, whose 2 Dim walls are planes that
/// may each move at a constant speed along their normal (compression, part b of bonus exercise 3).
/// SI units in the gas scene: positions [m], velocities [m/s], times [s].

#include <springs/types.hpp>

#include <stdexcept>
#include <string>

namespace springs::event_driven {

/// Wall k = 2 d is the lower wall of axis d, k = 2 d + 1 the upper one. The walls' positions are
///   lower_d(t) = lower[d] + lower_velocity[d] t,   upper_d(t) = upper[d] + upper_velocity[d] t.
template <int Dim>
struct Box {
  static constexpr int wall_count = 2 * Dim;

  Vector<Dim> lower = Vector<Dim>::Zero();           ///< lower wall planes at t = 0 [m]
  Vector<Dim> upper = Vector<Dim>::Ones();           ///< upper wall planes at t = 0 [m]
  Vector<Dim> lower_velocity = Vector<Dim>::Zero();  ///< lower walls' velocity along +axis [m/s]
  Vector<Dim> upper_velocity = Vector<Dim>::Zero();  ///< upper walls' velocity along +axis [m/s]

  /// A static cube of side `side` centred at the origin.
  static Box cube(double side) { return shrinking_cube(side, 0.0); }

  /// A cube of side `side` at t = 0, centred at the origin, whose every wall moves inward at
  /// `speed`: the side is side - 2 speed t.
  static Box shrinking_cube(double side, double speed) {
    if (!(side > 0.0)) throw std::invalid_argument("Box: the side must be positive, got " + std::to_string(side));
    Box b;
    b.lower.setConstant(-0.5 * side);
    b.upper.setConstant(0.5 * side);
    b.lower_velocity.setConstant(speed);
    b.upper_velocity.setConstant(-speed);
    return b;
  }

  double lower_at(int d, double t) const { return lower[d] + lower_velocity[d] * t; }
  double upper_at(int d, double t) const { return upper[d] + upper_velocity[d] * t; }
  double side(int d, double t) const { return upper_at(d, t) - lower_at(d, t); }

  /// Position and velocity of wall k at time t, and its outward normal's sign (-1 lower, +1 upper).
  double wall_position(int k, double t) const { return k % 2 ? upper_at(k / 2, t) : lower_at(k / 2, t); }
  double wall_velocity(int k) const { return k % 2 ? upper_velocity[k / 2] : lower_velocity[k / 2]; }

  /// Area of wall k at time t [m^2] (in 2D, its length [m]).
  double wall_area(int k, double t) const {
    double a = 1.0;
    for (int d = 0; d < Dim; ++d) {
      if (d != k / 2) a *= side(d, t);
    }
    return a;
  }

  double volume(double t) const {
    double v = 1.0;
    for (int d = 0; d < Dim; ++d) v *= side(d, t);
    return v;
  }
};

}  // namespace springs::event_driven
