#pragma once
/// \file two_body.hpp
/// Exercise 2 (section 3.2): two particles and one spring, in outer space (no gravity).

#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace springs::scenes {

/// The two-body spring. Defaults are the exercise's values.
struct TwoBodyDefinition {
  double mass = 1.0;         ///< mass of each particle m [mass]
  double ks = 10.0;          ///< spring constant kappa_s [force/length]
  double kd = 0.0;           ///< damping constant kappa_d [force time/length] (0.5 in part c)
  double rest_length = 1.0;  ///< spring rest length L [length]
  double separation = 1.8;   ///< initial distance, particle 1 at (0,0), particle 2 at (separation,0) [length]
  double speed = 0.0;        ///< initial speed along -y for particle 1 and +y for particle 2 (5 in part d) [length/time]
};

using TwoBodyModel = Model<2, ForceSet<SpringForce>>;

/// Builds the system at t = 0: both particles on the x-axis, velocities perpendicular to it.
inline TwoBodyModel make_two_body(const TwoBodyDefinition& d) {
  if (!(d.separation > 0.0)) throw std::invalid_argument("separation must be > 0, got " + std::to_string(d.separation));
  TwoBodyModel m;
  m.system.resize(2, d.mass);
  m.system.x.row(1) << d.separation, 0.0;
  m.system.v.row(0) << 0.0, -d.speed;
  m.system.v.row(1) << 0.0, d.speed;
  m.forces.get<SpringForce>().springs = SpringList::build(2, {Spring{0, 1, d.rest_length, d.ks, d.kd}});
  return m;
}

/// Angular frequency of the undamped relative motion, omega0 = sqrt(2 ks/m) [1/time]
/// (reduced mass m/2), and its period [time].
inline double two_body_omega(const TwoBodyDefinition& d) { return std::sqrt(2.0 * d.ks / d.mass); }
inline double two_body_period(const TwoBodyDefinition& d) { return 2.0 * 3.14159265358979323846 / two_body_omega(d); }

}  // namespace springs::scenes
