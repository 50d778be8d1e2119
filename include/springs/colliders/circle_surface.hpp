#pragma once
/// \file circle_surface.hpp
/// CircleSurface: the rough surface of exercises 3 and 4, a row of rigid circles along x
/// (figure 7), with the elastic reflection of sections 3.9.4-3.9.5 under a chosen contact rule.

#include <springs/colliders/contact_rule.hpp>
#include <springs/colliders/rigid_contact.hpp>
#include <springs/particle_system.hpp>
#include <springs/random.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace springs {

/// The two readings of "approximately the same distance R, but with a small random variation
/// (+0.1*R*randn)" (section 3.3):
///   gaps:      each gap is jittered, c_{k+1} = c_k + R (pitch + noise N(0,1)): the positions
///              accumulate the noise (a random walk about the regular grid);
///   positions: each centre is jittered about its regular place, c_k = c_0 + k R pitch + R noise N(0,1).
enum class FloorLayout { gaps, positions };

inline const char* floor_layout_name(FloorLayout l) { return l == FloorLayout::gaps ? "gaps" : "positions"; }

/// How to lay out the circles. Defaults are exercise 3's: 16 circles of radius R = L, centres
/// about R apart with gaps R (1 + 0.1 N(0,1)), all at one height.
struct CircleSurfaceDefinition {
  long count = 16;          ///< C, number of circles, >= 1
  double radius = 1.0;      ///< R [length]
  double pitch = 1.0;       ///< mean distance between neighbouring centres, in units of R [1]
  double noise = 0.1;       ///< standard deviation of each gap (or position), in units of R [1] (0: regular)
  FloorLayout layout = FloorLayout::gaps;  ///< which quantity the noise jitters
  double height = 0.0;      ///< y of every centre [length]
  double first_x = 0.0;     ///< x of the first centre [length]
  std::uint64_t seed = 1;   ///< seed of the gaps (springs::Random: the same numbers on every platform)
  ContactRule contact = default_contact_rule;  ///< how a particle's contact is resolved (contact_rule.hpp; split-step)
};

/// C rigid circles of radius R with centres (centre_x[k], centre_y), centre_x sorted. In 3D the
/// circles are cylinders along z: only the x and y components take part in a contact.
///
/// Contact (sections 3.9.4-3.9.5), by `rule` (contact_rule.hpp; the rules are written once for
/// every floor of rigid balls in rigid_contact.hpp). The mirror, the default: a particle at x_a
/// with dr = x_a - c, |dr| < R is inside. With the normal n = dr/|dr|:
///   v_new = v - 2 (v . n) n        if v . n < 0 (moving inward; speed unchanged),
///   x_new = x_a + 2 (R - |dr|) n   (mirrored out: as far outside as it was inside),
/// so a collision that happened between two steps is undone. A particle already moving outward
/// keeps its velocity and is only moved out. Where two circles overlap the mirrored particle can
/// land inside the neighbour; up to max_passes deepest-first passes resolve that, and a particle
/// still inside after them is lifted straight up onto the top of the union of the circles. So
/// after apply() no particle is inside a circle, under every rule.
///
/// With leap-frog the velocity changed is V^{n+1/2} (system.v between the drift and the next
/// kick); the position is X^{n+1}.
///
/// The circles near a particle are found by binary search on centre_x for |c_x - x| < R:
/// O(log C) plus the few candidates. The collider counts the reflections and sums the impulse
/// it gives, J = sum m (v_new - v), without allocating.
struct CircleSurface : RigidBallContacts<CircleSurface> {
  static constexpr int max_passes = 4;

  std::vector<double> centre_x;  ///< x of each centre, ascending [length]
  double centre_y = 0.0;         ///< y of every centre [length]
  double radius = 1.0;           ///< R [length]
  ContactRule rule = ContactRule::mirror;  ///< how a contact is resolved (contact_rule.hpp)

  long contacts = 0;                      ///< reflections since the last reset_counters()
  long fallbacks = 0;                     ///< contacts the rule left to the mirror (past contact_cap) since the reset
  Vector2 impulse = Vector2::Zero();      ///< J = sum m delta v since the last reset [mass length/time]

  void reset_counters() {
    contacts = 0;
    fallbacks = 0;
    impulse.setZero();
  }

  Index size() const { return static_cast<Index>(centre_x.size()); }
  double first_x() const { return centre_x.front(); }
  double last_x() const { return centre_x.back(); }
  /// y of the circle tops, the highest points of the surface [length].
  double top() const { return centre_y + radius; }

  /// The circles whose centre lies in [lo - R, hi + R] along x, as [begin, end) into centre_x.
  std::pair<Index, Index> candidates(double lo, double hi) const {
    const auto first = std::lower_bound(centre_x.begin(), centre_x.end(), lo - radius);
    const auto last = std::upper_bound(first, centre_x.end(), hi + radius);
    return {static_cast<Index>(first - centre_x.begin()), static_cast<Index>(last - centre_x.begin())};
  }
  /// The circles whose centre is within R of x along x.
  std::pair<Index, Index> candidates(double x) const { return candidates(x, x); }

  /// The circle that (x, y) is deepest inside (smallest distance to the centre, < R), or -1.
  Index deepest_circle(double x, double y) const {
    const auto [begin, end] = candidates(x);
    const double dy = y - centre_y;
    double best = radius * radius;
    Index found = -1;
    for (Index k = begin; k < end; ++k) {
      const double dx = x - centre_x[static_cast<std::size_t>(k)];
      const double d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        found = k;
      }
    }
    return found;
  }

  bool is_inside(double x, double y) const { return deepest_circle(x, y) >= 0; }

  // The geometry the rules of RigidBallContacts use.
  template <int Dim>
  bool inside(const Vector<Dim>& p) const {
    return is_inside(p[0], p[1]);
  }
  /// p - c_k in the x-y plane (z, along the cylinders, is 0).
  template <int Dim>
  Vector<Dim> offset(const Vector<Dim>& p, Index k) const {
    Vector<Dim> d = Vector<Dim>::Zero();
    d[0] = p[0] - centre_x[static_cast<std::size_t>(k)];
    d[1] = p[1] - centre_y;
    return d;
  }
  template <int Dim>
  Vector<Dim> in_plane(const Vector<Dim>& v) const {
    Vector<Dim> w = Vector<Dim>::Zero();
    w.template head<2>() = v.template head<2>();
    return w;
  }
  template <int Dim, class Visit>
  void for_each_near(const Vector<Dim>& a, const Vector<Dim>& b, Visit&& visit) const {
    const auto [begin, end] = candidates(std::min(a[0], b[0]), std::max(a[0], b[0]));
    for (Index k = begin; k < end; ++k) visit(k);
  }
  template <int Dim>
  void add_impulse(const Vector<Dim>& j) {
    impulse += j.template head<2>();
  }

  /// The mirror rule for particle i below the circle tops, out of line (the test above the tops
  /// is the common case): deepest circle first, up to max_passes, then the lift.
  template <int Dim>
  [[gnu::noinline]] void mirror_near(ParticleSystem<Dim>& s, Index i) {
    bool inside = false;
    for (int pass = 0; pass < max_passes; ++pass) {
      const Index k = deepest_circle(s.x(i, 0), s.x(i, 1));
      inside = k >= 0;
      if (!inside) break;
      resolve(s, i, k);
    }
    if (inside && is_inside(s.x(i, 0), s.x(i, 1))) lift_onto_surface(s, i);
  }

 private:
  template <int Dim>
  void resolve(ParticleSystem<Dim>& s, Index i, Index k) {
    const double dx = s.x(i, 0) - centre_x[static_cast<std::size_t>(k)];
    const double dy = s.x(i, 1) - centre_y;
    const double dr = std::sqrt(dx * dx + dy * dy);
    // At the centre itself the normal is undefined: push straight up.
    const double nx = dr > 0.0 ? dx / dr : 0.0;
    const double ny = dr > 0.0 ? dy / dr : 1.0;
    const double vn = s.v(i, 0) * nx + s.v(i, 1) * ny;
    if (vn < 0.0) {
      s.v(i, 0) -= 2.0 * vn * nx;
      s.v(i, 1) -= 2.0 * vn * ny;
      impulse[0] -= 2.0 * s.mass[i] * vn * nx;
      impulse[1] -= 2.0 * s.mass[i] * vn * ny;
      ++contacts;
    }
    const double push = 2.0 * (radius - dr);
    s.x(i, 0) += push * nx;
    s.x(i, 1) += push * ny;
  }

  /// Moves particle i up to y = max_k (c_y + sqrt(R^2 - (x - c_k)^2)) over the circles within R
  /// of x, plus a margin of 1e-9 R so that rounding does not leave it a hair inside.
  template <int Dim>
  void lift_onto_surface(ParticleSystem<Dim>& s, Index i) const {
    const double x = s.x(i, 0);
    const auto [begin, end] = candidates(x);
    double y = s.x(i, 1);
    for (Index k = begin; k < end; ++k) {
      const double dx = x - centre_x[static_cast<std::size_t>(k)];
      y = std::max(y, centre_y + std::sqrt(std::max(0.0, radius * radius - dx * dx)));
    }
    s.x(i, 1) = y + 1e-9 * radius;
  }
};

/// One row of `count` jittered centres from `first` along one axis (FloorLayout), drawing one
/// N(0,1) per centre from `random` (gaps uses draw k for the gap after centre k, so its last
/// draw is unused and both layouts take the same numbers), sorted ascending (a gap below zero, possible only at very large
/// noise, reorders them).
inline std::vector<double> jittered_row(long count, double first, double radius, double pitch, double noise,
                                        FloorLayout layout, Random& random) {
  std::vector<double> c(static_cast<std::size_t>(count));
  double x = first;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (layout == FloorLayout::gaps) {
      c[k] = x;
      x += radius * (pitch + noise * random.normal());
    } else {
      c[k] = first + radius * (pitch * static_cast<double>(k) + noise * random.normal());
    }
  }
  std::sort(c.begin(), c.end());
  return c;
}

/// Checks the layout numbers shared by every floor; throws std::invalid_argument.
inline void check_floor_definition(const CircleSurfaceDefinition& d) {
  if (d.count < 1) throw std::invalid_argument("floor: need at least one circle, got " + std::to_string(d.count));
  if (!(d.radius > 0.0) || !std::isfinite(d.radius)) {
    throw std::invalid_argument("floor: radius must be > 0 and finite, got " + std::to_string(d.radius));
  }
  if (!(d.pitch >= 0.0) || !(d.noise >= 0.0)) throw std::invalid_argument("floor: pitch and noise must be >= 0");
}

/// Lays out the circles (jittered_row): with gaps c_0 = first_x, c_{k+1} = c_k + R (pitch + noise N(0,1)).
inline CircleSurface make_circle_surface(const CircleSurfaceDefinition& d) {
  check_floor_definition(d);
  CircleSurface surface;
  surface.radius = d.radius;
  surface.centre_y = d.height;
  surface.rule = d.contact;
  Random random(d.seed);
  surface.centre_x = jittered_row(d.count, d.first_x, d.radius, d.pitch, d.noise, d.layout, random);
  return surface;
}

}  // namespace springs
