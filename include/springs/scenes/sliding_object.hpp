#pragma once
/// \file sliding_object.hpp
/// Exercises 3 and 4 (sections 3.3-3.4): a 2D lattice object sliding over a row of circles.

#include <springs/colliders/circle_surface.hpp>
#include <springs/colliders/collider_set.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/stability.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace springs::scenes {

/// The sliding object and its surface. Defaults are exercise 3's values (normalised units);
/// exercise 4a changes kd = 5, 4b m = 1, g = 10, ks = 1000, kd = 50, R = 0.75 L, v0 = 10.
struct SlidingObjectDefinition {
  long rows = 4;               ///< Nr, particles along y
  long cols = 8;               ///< Nc, particles along x
  double mass = 1.0;           ///< m of each particle [mass]
  double spacing = 1.0;        ///< L, horizontal and vertical rest length (diagonals sqrt(2) L) [length]
  double ks = 100.0;           ///< kappa_s of every spring [force/length]
  double kd = 0.0;             ///< kappa_d of every spring [force time/length]
  double g = 1.0;              ///< gravitational acceleration, along -y [length/time^2]
  CircleSurfaceDefinition surface;  ///< 16 circles, R = 1, gaps R (1 + 0.1 N(0,1)), seed 1
  double v0 = 5.0;             ///< initial vx of every particle [length/time]
  double vy0 = 0.0;            ///< initial vy of every particle [length/time]
  double spin = 0.0;           ///< initial angular velocity about the centre of mass, counter-clockwise [1/time]
  double clearance = 1e-3;     ///< gap between the bottom row and the circle tops at t = 0 [length]
  double drop_height = 0.0;    ///< extra height above the clearance, to drop the object (4c) [length]
};

using SlidingObjectModel = Model<2, ForceSet<SpringForce, Gravity>, ColliderSet<CircleSurface>>;

/// Builds the object at t = 0: an Nr x Nc lattice at rest length whose bottom-left particle sits
/// above the first circle centre, the bottom row clearance + drop_height above the circle tops;
/// every particle with v = (v0, vy0) + spin e_z x (x - X_cm).
inline SlidingObjectModel make_sliding_object(const SlidingObjectDefinition& d) {
  if (!(d.clearance >= 0.0) || !(d.drop_height >= 0.0)) {
    throw std::invalid_argument("sliding object: clearance and drop height must be >= 0");
  }
  SlidingObjectModel m;
  auto& surface = m.colliders.get<CircleSurface>();
  surface = make_circle_surface(d.surface);
  LatticeDefinition<2> ld;
  ld.counts = {d.cols, d.rows};
  ld.spacing = d.spacing;
  ld.ks = d.ks;
  ld.kd = d.kd;
  ld.origin << surface.first_x(), surface.top() + d.clearance + d.drop_height;
  const Lattice<2> lattice = make_lattice(ld);
  const Index n = lattice.positions.rows();
  m.system.resize(n, d.mass);
  m.system.x = lattice.positions;
  const Vector2 centre = m.system.centre_of_mass();
  for (Index i = 0; i < n; ++i) {
    const Vector2 r = m.system.x.row(i) - centre;
    m.system.v.row(i) << d.v0 - d.spin * r[1], d.vy0 + d.spin * r[0];
  }
  m.forces.get<SpringForce>().springs = SpringList::build(n, lattice.springs);
  m.forces.get<Gravity>().g = d.g;
  return m;
}

/// Stability of the object's springs at rest (the circles are rigid, so only the springs set it).
inline StabilityEstimate sliding_object_stability(const SlidingObjectModel& m) {
  return estimate_stability(m.system, m.forces.get<SpringForce>().springs);
}

/// Where the slide stands.
enum class SlideState {
  sliding,       ///< on the surface and moving
  left_surface,  ///< the leading particle passed the last circle centre in the direction of motion
  stopped,       ///< the centre of mass, having moved, slowed below the stop speed
};

inline const char* slide_state_name(SlideState s) {
  switch (s) {
    case SlideState::sliding: return "sliding";
    case SlideState::left_surface: return "left_surface";
    case SlideState::stopped: return "stopped";
  }
  return "?";
}

/// Judges the slide from the positions and the centre-of-mass velocity v_cm (at the instant of
/// x). "About to leave": moving right, the rightmost particle is past the last centre (beyond it
/// nothing holds the object up); moving left, the leftmost is before the first. `moving` is set
/// once |v_cm| >= stop_speed, so an object dropped from rest is not "stopped" at t = 0.
inline SlideState slide_state(const SlidingObjectModel& m, const Vector2& v_cm, double stop_speed, bool& moving) {
  const auto& surface = m.colliders.get<CircleSurface>();
  const double speed = v_cm.norm();
  if (speed >= stop_speed) moving = true;
  if (v_cm[0] > 0.0 && m.system.x.col(0).maxCoeff() > surface.last_x()) return SlideState::left_surface;
  if (v_cm[0] < 0.0 && m.system.x.col(0).minCoeff() < surface.first_x()) return SlideState::left_surface;
  if (moving && speed < stop_speed) return SlideState::stopped;
  return SlideState::sliding;
}

}  // namespace springs::scenes
