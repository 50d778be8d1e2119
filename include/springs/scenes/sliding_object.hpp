#pragma once
/// \file sliding_object.hpp
/// Exercises 3 and 4 (sections 3.3-3.4) and bonus exercise 1 (section 3.6): a lattice object
/// sliding over a rough floor, in 2D (a row of circles) or 3D (a grid of spheres, or the 2D
/// circles extended along z as cylinders). "Up" is +y; the floor plane is x (2D) or x-z (3D).

#include <springs/colliders/circle_surface.hpp>
#include <springs/colliders/collider_set.hpp>
#include <springs/colliders/sphere_floor.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/interrupt.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/stability.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace springs::scenes {

/// The sliding object and its floor. Defaults are exercise 3's values (normalised units);
/// exercise 4a changes kd = 5, 4b m = 1, g = 10, ks = 1000, kd = 50, R = 0.75 L, v0 = 10.
struct SlidingObjectDefinition {
  long rows = 4;               ///< Nr, particles along y (height)
  long cols = 8;               ///< Nc, particles along the slide direction (length)
  long layers = 1;             ///< Nz, particles across the slide direction (depth); 1 in 2D
  double mass = 1.0;           ///< m of each particle [mass]
  double spacing = 1.0;        ///< L, rest length along an axis (diagonals sqrt(2) L, sqrt(3) L) [length]
  double ks = 100.0;           ///< kappa_s of every spring [force/length]
  double kd = 0.0;             ///< kappa_d of every spring [force time/length]
  double g = 1.0;              ///< gravitational acceleration, along -y [length/time^2]
  CircleSurfaceDefinition surface;  ///< 16 circles (or spheres along x), R = 1, gaps R (1 + 0.1 N(0,1)), seed 1
  long floor_depth = 8;        ///< spheres along z of a 3D sphere floor
  double direction = 0.0;      ///< slide direction in the floor plane, degrees from +x towards +z (2D: 0 or 180) [deg]
  double v0 = 5.0;             ///< initial speed of every particle along the direction [length/time]
  double vy0 = 0.0;            ///< initial vy of every particle [length/time]
  double spin = 0.0;           ///< initial angular velocity about the horizontal axis across the direction [1/time]
  double clearance = 1e-3;     ///< gap between the bottom layer and the floor tops at t = 0 [length]
  double drop_height = 0.0;    ///< extra height above the clearance, to drop the object (4c) [length]
  double start_x = std::numeric_limits<double>::quiet_NaN();  ///< x of the object's rear-centre point (2D: particle 0) at t = 0 [length]; NaN: as far back as the floor allows
};

template <int Dim, class Floor>
using SlidingModel = Model<Dim, ForceSet<SpringForce, Gravity>, ColliderSet<Floor>>;
/// Exercises 3 and 4.
using SlidingObjectModel = SlidingModel<2, CircleSurface>;

/// The floor's extent in the plane: the rectangle of its centres (a particle outside it has
/// nothing under it in that direction). Circles and cylinders are unbounded along z.
struct FloorFootprint {
  double lo[2] = {0.0, 0.0};  ///< lowest x and z [length]
  double hi[2] = {0.0, 0.0};  ///< highest x and z [length]
  bool contains(double x, double z) const { return x >= lo[0] && x <= hi[0] && z >= lo[1] && z <= hi[1]; }
};

inline FloorFootprint footprint(const CircleSurface& s) {
  const double inf = std::numeric_limits<double>::infinity();
  return {{s.first_x(), -inf}, {s.last_x(), inf}};
}
inline FloorFootprint footprint(const SphereFloor& s) { return {{s.min_x, s.min_z}, {s.max_x, s.max_z}}; }

/// The impulse the floor gave, as a Dim-vector (a cylinder gives none along z) [mass length/time].
template <int Dim>
Vector<Dim> floor_impulse(const CircleSurface& s) {
  Vector<Dim> j = Vector<Dim>::Zero();
  j.template head<2>() = s.impulse;
  return j;
}
template <int Dim>
Vector<Dim> floor_impulse(const SphereFloor& s) {
  static_assert(Dim == 3, "a sphere floor is 3D");
  return s.impulse;
}

inline void build_floor(const SlidingObjectDefinition& d, CircleSurface& f) { f = make_circle_surface(d.surface); }
inline void build_floor(const SlidingObjectDefinition& d, SphereFloor& f) { f = make_sphere_floor(d.surface, d.floor_depth); }

/// The unit slide direction e in the floor plane: (cos theta, 0) in 2D, (cos theta, 0, sin theta)
/// in 3D. In 2D theta must be 0 or 180 degrees (the floor plane is the x axis).
template <int Dim>
Vector<Dim> slide_direction(double degrees) {
  if (!std::isfinite(degrees)) throw std::invalid_argument("option --direction: value must be finite");
  const double a = degrees * 3.14159265358979323846 / 180.0;
  Vector<Dim> e = Vector<Dim>::Zero();
  if constexpr (Dim == 2) {
    if (std::remainder(degrees, 180.0) != 0.0) {
      throw std::invalid_argument("option --direction: value " + std::to_string(degrees) +
                                  " is not allowed in 2D (allowed: 0 or 180, the floor is the x axis)");
    }
    e[0] = std::remainder(degrees, 360.0) == 0.0 ? 1.0 : -1.0;
  } else {
    e[0] = std::cos(a);
    e[2] = std::sin(a);
  }
  return e;
}

/// Builds the object at t = 0: an Nc x Nr (x Nz) lattice at rest length, its length along the
/// slide direction e, its depth along e_perp = e_y x e (3D), its bottom layer clearance +
/// drop_height above the floor tops. It starts as far back along -e as the floor's footprint
/// allows with every particle over the floor (in 2D along +x: particle 0 above the first
/// centre), centred across, or with its rear-centre point at x = start_x when that is set;
/// throws std::invalid_argument when it does not fit the floor.
/// Every particle gets v = v0 e + vy0 e_y + spin e_perp x (x - X_cm).
template <int Dim, class Floor>
SlidingModel<Dim, Floor> make_sliding_object(const SlidingObjectDefinition& d) {
  static_assert(Dim == 2 || Dim == 3, "a sliding object is 2D or 3D");
  if (!(d.clearance >= 0.0) || !(d.drop_height >= 0.0)) {
    throw std::invalid_argument("sliding object: clearance and drop height must be >= 0");
  }
  if (Dim == 2 && d.layers != 1) throw std::invalid_argument("option --layers: must be 1 in 2D");
  SlidingModel<Dim, Floor> m;
  auto& floor = m.colliders.template get<Floor>();
  build_floor(d, floor);
  const Vector<Dim> e = slide_direction<Dim>(d.direction);
  Vector<Dim> across = Vector<Dim>::Zero();  // e_perp = (-e_z, 0, e_x): +z at theta = 0, so spin is about +z as in 2D
  if constexpr (Dim == 3) across << -e[2], 0.0, e[0];

  // Rear-centre point P = C - s e of the object's footprint; each particle's plane coordinates are
  // P_k + a e_k + b across_k with a in [0, A], b in [-W/2, W/2]; inside [lo_k, hi_k] is linear in s.
  const FloorFootprint fp = footprint(floor);
  const int axis[2] = {0, 2};
  const double A = static_cast<double>(d.cols - 1) * d.spacing;
  const double W = static_cast<double>(d.layers - 1) * d.spacing;
  double s_min = -std::numeric_limits<double>::infinity(), s_max = std::numeric_limits<double>::infinity();
  double centre[2] = {0.0, 0.0};
  bool fits = true;
  const double tol = 1e-9 * d.surface.radius;
  for (int k = 0; k < (Dim == 3 ? 2 : 1); ++k) {
    centre[k] = std::isfinite(fp.lo[k]) ? 0.5 * (fp.lo[k] + fp.hi[k]) : 0.0;
    const double ek = e[axis[k]], ck = across[axis[k]];
    for (double a : {0.0, A}) {
      for (double b : {-0.5 * W, 0.5 * W}) {
        const double f = centre[k] + a * ek + b * ck;  // coordinate at s = 0
        if (ek > 0.0) {
          s_max = std::min(s_max, (f - fp.lo[k]) / ek);
          s_min = std::max(s_min, (f - fp.hi[k]) / ek);
        } else if (ek < 0.0) {
          s_max = std::min(s_max, (f - fp.hi[k]) / ek);
          s_min = std::max(s_min, (f - fp.lo[k]) / ek);
        } else {
          fits = fits && f >= fp.lo[k] - tol && f <= fp.hi[k] + tol;
        }
      }
    }
  }
  if (!fits || !(s_max >= s_min - tol)) {
    throw std::invalid_argument("sliding object: the " + std::to_string(d.cols) + " x " + std::to_string(d.layers) +
                                " object (length x depth, spacing " + std::to_string(d.spacing) +
                                ") does not fit over the floor in the direction " + std::to_string(d.direction) +
                                " deg; use a larger floor (--circles" + (Dim == 3 ? ", --floor-depth" : "") +
                                ") or a smaller object");
  }
  const double s = std::isfinite(s_max) ? s_max : 0.0;
  Vector<Dim> rear = Vector<Dim>::Zero();
  rear[0] = centre[0] - s * e[0];
  if constexpr (Dim == 3) rear[2] = centre[1] - s * e[2];
  rear[1] = floor.top() + d.clearance + d.drop_height;
  if (!std::isnan(d.start_x)) {  // every particle must stay over the floor along x
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double a : {0.0, A}) {
      for (double b : {-0.5 * W, 0.5 * W}) {
        lo = std::min(lo, a * e[0] + b * across[0]);
        hi = std::max(hi, a * e[0] + b * across[0]);
      }
    }
    if (!(d.start_x >= fp.lo[0] - lo - tol && d.start_x <= fp.hi[0] - hi + tol)) {
      throw std::invalid_argument("option --start-x: value " + std::to_string(d.start_x) +
                                  " puts the object beyond the floor (allowed: [" + std::to_string(fp.lo[0] - lo) +
                                  ", " + std::to_string(fp.hi[0] - hi) + "])");
    }
    rear[0] = d.start_x;
  }

  LatticeDefinition<Dim> ld;
  if constexpr (Dim == 2) {
    ld.counts = {d.cols, d.rows};
  } else {
    ld.counts = {d.cols, d.rows, d.layers};
  }
  ld.spacing = d.spacing;
  ld.ks = d.ks;
  ld.kd = d.kd;
  // A signal ends the set-up of a large object (10^6 particles: seconds per stage) between stages.
  throw_if_interrupted();
  const Lattice<Dim> lattice = make_lattice(ld);
  throw_if_interrupted();
  const Index n = lattice.positions.rows();
  m.system.resize(n, d.mass);
  for (Index i = 0; i < n; ++i) {
    // Local (along, up, across) -> world.
    const double a = lattice.positions(i, 0), up = lattice.positions(i, 1);
    Vector<Dim> p = rear + a * e;
    p[1] += up;
    if constexpr (Dim == 3) p += (lattice.positions(i, 2) - 0.5 * W) * across;
    m.system.x.row(i) = p;
  }
  // omega = spin e_perp; in 2D e_perp = e_z and omega x r = spin (-r_y, r_x).
  const Vector<Dim> centre_of_mass = m.system.centre_of_mass();
  for (Index i = 0; i < n; ++i) {
    const Vector<Dim> r = m.system.x.row(i) - centre_of_mass;
    Vector<Dim> v = d.v0 * e;
    v[1] += d.vy0;
    if constexpr (Dim == 2) {
      v[0] -= d.spin * r[1];
      v[1] += d.spin * r[0];
    } else {
      const Vector3 w = d.spin * across;
      v += w.cross(r);
    }
    m.system.v.row(i) = v;
  }
  m.forces.template get<SpringForce>().springs = SpringList::build(n, lattice.springs);
  m.forces.template get<Gravity>().g = d.g;
  throw_if_interrupted();
  return m;
}

/// Exercises 3 and 4: the 2D object over the circles.
inline SlidingObjectModel make_sliding_object(const SlidingObjectDefinition& d) {
  return make_sliding_object<2, CircleSurface>(d);
}

/// Stability of the object's springs at rest (the floor is rigid, so only the springs set it).
template <int Dim, class Floor>
StabilityEstimate sliding_object_stability(const SlidingModel<Dim, Floor>& m) {
  return estimate_stability(m.system, m.forces.template get<SpringForce>().springs);
}

/// Where the slide stands.
enum class SlideState {
  sliding,       ///< on the floor and moving
  left_surface,  ///< the leading particle in the direction of motion passed the floor's footprint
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
/// x), for any direction of motion. "About to leave": the particle furthest along the horizontal
/// part h of v_cm is outside the floor's footprint (beyond it nothing holds the object up; in 2D
/// moving right: the rightmost particle is past the last centre). `moving` is set once
/// |v_cm| >= stop_speed, so an object dropped from rest is not "stopped" at t = 0.
template <int Dim, class Floor>
SlideState slide_state(const SlidingModel<Dim, Floor>& m, const Vector<Dim>& v_cm, double stop_speed, bool& moving) {
  const auto& floor = m.colliders.template get<Floor>();
  const double speed = v_cm.norm();
  if (speed >= stop_speed) moving = true;
  Vector<Dim> h = v_cm;
  h[1] = 0.0;
  if (h.squaredNorm() > 0.0) {
    Index lead = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (Index i = 0; i < m.system.size(); ++i) {
      const double along = m.system.x.row(i).dot(h);
      if (along > best) {
        best = along;
        lead = i;
      }
    }
    const double z = Dim == 3 ? m.system.x(lead, Dim - 1) : 0.0;
    if (!footprint(floor).contains(m.system.x(lead, 0), z)) return SlideState::left_surface;
  }
  if (moving && speed < stop_speed) return SlideState::stopped;
  return SlideState::sliding;
}

}  // namespace springs::scenes
