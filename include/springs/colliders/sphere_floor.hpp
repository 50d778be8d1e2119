#pragma once
/// \file sphere_floor.hpp
/// SphereFloor: the rough floor of the 3D slide (bonus exercise 1, section 3.6), rigid spheres
/// of radius R on a jittered square grid in the x-z plane, all at one height, with the elastic
/// reflection of sections 3.9.4-3.9.5 and O(1) candidate look-up from a cell grid.

#include <springs/colliders/circle_surface.hpp>
#include <springs/colliders/contact_rule.hpp>
#include <springs/colliders/rigid_contact.hpp>
#include <springs/particle_system.hpp>
#include <springs/random.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs {

/// Nx x Nz rigid spheres with centres (centre_x[k], centre_y, centre_z[k]); "up" is +y.
///
/// Contact by `rule`, as for CircleSurface but with the 3D normal. The mirror, the default: a
/// particle at x_a with dr = x_a - c, |dr| < R is inside; with n = dr/|dr|
///   v_new = v - 2 (v . n) n        if v . n < 0 (speed unchanged),
///   x_new = x_a + 2 (R - |dr|) n   (mirrored out),
/// deepest sphere first, up to max_passes passes; a particle still inside after them (possible
/// where spheres overlap) is lifted straight up onto the top of their union, so after apply() no
/// particle is inside a sphere (under every rule). Counts the reflections and sums the impulse
/// J = sum m (v_new - v).
///
/// Look-up: the centres are binned into square cells of side R in the x-z plane (compressed
/// rows: cell_start, cell_items). A sphere within R of a point has its centre in the point's cell
/// or one of the 8 around it, so a query visits 9 cells holding about 9/pitch^2 centres, however
/// large the floor (for any layout: the bins come from the actual centres).
struct SphereFloor : RigidBallContacts<SphereFloor> {
  static constexpr int max_passes = 4;

  std::vector<double> centre_x, centre_z;  ///< in-plane coordinates of each centre [length]
  double centre_y = 0.0;                   ///< height of every centre [length]
  double radius = 1.0;                     ///< R [length]
  long count_x = 0, count_z = 0;           ///< grid size
  ContactRule rule = ContactRule::mirror;  ///< how a contact is resolved (contact_rule.hpp)

  long contacts = 0;                  ///< reflections since the last reset_counters()
  long fallbacks = 0;                 ///< contacts the rule left to the mirror (past contact_cap) since the reset
  Vector3 impulse = Vector3::Zero();  ///< J = sum m delta v since the last reset [mass length/time]

  // The cell grid (built by build_cells()).
  double cell = 1.0;                  ///< cell side = R [length]
  double min_x = 0.0, min_z = 0.0;    ///< lowest centre coordinates: the corner of cell (0, 0) [length]
  double max_x = 0.0, max_z = 0.0;    ///< highest centre coordinates [length]
  long cells_x = 1, cells_z = 1;
  std::vector<Index> cell_start;      ///< items of cell c are cell_items[cell_start[c], cell_start[c+1])
  std::vector<Index> cell_items;      ///< sphere indices, grouped by cell

  void reset_counters() {
    contacts = 0;
    fallbacks = 0;
    impulse.setZero();
  }

  Index size() const { return static_cast<Index>(centre_x.size()); }
  /// y of the sphere tops, the highest points of the floor [length].
  double top() const { return centre_y + radius; }

  /// Bins the centres into cells of side R (call after setting the centres).
  void build_cells() {
    cell = radius;
    min_x = *std::min_element(centre_x.begin(), centre_x.end());
    max_x = *std::max_element(centre_x.begin(), centre_x.end());
    min_z = *std::min_element(centre_z.begin(), centre_z.end());
    max_z = *std::max_element(centre_z.begin(), centre_z.end());
    cells_x = static_cast<long>(std::floor((max_x - min_x) / cell)) + 1;
    cells_z = static_cast<long>(std::floor((max_z - min_z) / cell)) + 1;
    cell_start.assign(static_cast<std::size_t>(cells_x * cells_z + 1), 0);
    std::vector<long> of(centre_x.size());
    for (std::size_t k = 0; k < centre_x.size(); ++k) {
      of[k] = cell_of(centre_x[k], min_x, cells_x) + cells_x * cell_of(centre_z[k], min_z, cells_z);
      ++cell_start[static_cast<std::size_t>(of[k]) + 1];
    }
    for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
    cell_items.assign(centre_x.size(), 0);
    std::vector<Index> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t k = 0; k < centre_x.size(); ++k) {
      cell_items[static_cast<std::size_t>(fill[static_cast<std::size_t>(of[k])]++)] = static_cast<Index>(k);
    }
  }

  /// Calls visit(k) for every sphere k whose centre lies in the 3 x 3 cells around (x, z): a
  /// superset of the spheres within R of the point in the plane.
  template <class Visit>
  void for_each_candidate(double x, double z, Visit&& visit) const {
    const long ix = cell_of(x, min_x, cells_x), iz = cell_of(z, min_z, cells_z);
    for_each_in_cells(ix - 1, ix + 1, iz - 1, iz + 1, visit);
  }

  /// Calls visit(k) for every sphere k whose centre lies in the cells [ix0, ix1] x [iz0, iz1],
  /// clipped to the grid (a point more than a cell outside it has no candidates: cell_of clamps
  /// it to -2 or n + 1).
  template <class Visit>
  void for_each_in_cells(long ix0, long ix1, long iz0, long iz1, Visit&& visit) const {
    for (long jz = std::max(0L, iz0); jz <= std::min(cells_z - 1, iz1); ++jz) {
      for (long jx = std::max(0L, ix0); jx <= std::min(cells_x - 1, ix1); ++jx) {
        const std::size_t c = static_cast<std::size_t>(jx + cells_x * jz);
        for (Index p = cell_start[c]; p < cell_start[c + 1]; ++p) visit(cell_items[static_cast<std::size_t>(p)]);
      }
    }
  }

  /// The sphere that (x, y, z) is deepest inside (smallest distance to the centre, < R), or -1.
  Index deepest_sphere(double x, double y, double z) const {
    const double dy = y - centre_y;
    double best = radius * radius;
    Index found = -1;
    for_each_candidate(x, z, [&](Index k) {
      const double dx = x - centre_x[static_cast<std::size_t>(k)], dz = z - centre_z[static_cast<std::size_t>(k)];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < best) {
        best = d2;
        found = k;
      }
    });
    return found;
  }

  bool is_inside(double x, double y, double z) const { return deepest_sphere(x, y, z) >= 0; }

  // The geometry the rules of RigidBallContacts use.
  template <int Dim>
  bool inside(const Vector<Dim>& p) const {
    return is_inside(p[0], p[1], p[2]);
  }
  template <int Dim>
  Vector<Dim> offset(const Vector<Dim>& p, Index k) const {
    const std::size_t kk = static_cast<std::size_t>(k);
    return Vector<Dim>(p[0] - centre_x[kk], p[1] - centre_y, p[2] - centre_z[kk]);
  }
  template <int Dim>
  Vector<Dim> in_plane(const Vector<Dim>& v) const {
    return v;
  }
  /// The spheres whose centre lies in the cells over [lo - R, hi + R] in x and z of the segment.
  template <int Dim, class Visit>
  void for_each_near(const Vector<Dim>& a, const Vector<Dim>& b, Visit&& visit) const {
    for_each_in_cells(cell_of(std::min(a[0], b[0]) - radius, min_x, cells_x),
                      cell_of(std::max(a[0], b[0]) + radius, min_x, cells_x),
                      cell_of(std::min(a[2], b[2]) - radius, min_z, cells_z),
                      cell_of(std::max(a[2], b[2]) + radius, min_z, cells_z), visit);
  }
  template <int Dim>
  void add_impulse(const Vector<Dim>& j) {
    impulse += j;
  }

  /// The mirror rule for particle i below the sphere tops, out of line (the test above the tops
  /// is the common case): deepest sphere first, up to max_passes, then the lift.
  template <int Dim>
  [[gnu::noinline]] void mirror_near(ParticleSystem<Dim>& s, Index i) {
    static_assert(Dim == 3, "a sphere floor is 3D");
    bool inside = false;
    for (int pass = 0; pass < max_passes; ++pass) {
      const Index k = deepest_sphere(s.x(i, 0), s.x(i, 1), s.x(i, 2));
      inside = k >= 0;
      if (!inside) break;
      resolve(s, i, k);
    }
    if (inside && is_inside(s.x(i, 0), s.x(i, 1), s.x(i, 2))) lift_onto_floor(s, i);
  }

 private:
  /// Cell index of coordinate u along an axis starting at lo with n cells, clamped to [-2, n + 1]
  /// (so that far-away points, even infinite ones, give an index without overflow).
  long cell_of(double u, double lo, long n) const {
    const double c = std::floor((u - lo) / cell);
    if (!(c > -2.0)) return -2;  // also NaN
    if (c > static_cast<double>(n + 1)) return n + 1;
    return static_cast<long>(c);
  }

  void resolve(ParticleSystem<3>& s, Index i, Index k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    const Vector3 dr(s.x(i, 0) - centre_x[kk], s.x(i, 1) - centre_y, s.x(i, 2) - centre_z[kk]);
    const double r = dr.norm();
    // At the centre itself the normal is undefined: push straight up.
    const Vector3 n = r > 0.0 ? Vector3(dr / r) : Vector3(0.0, 1.0, 0.0);
    const double vn = s.v.row(i).dot(n);
    if (vn < 0.0) {
      s.v.row(i) -= 2.0 * vn * n;
      impulse -= 2.0 * s.mass[i] * vn * n;
      ++contacts;
    }
    s.x.row(i) += 2.0 * (radius - r) * n;
  }

  /// Moves particle i up to y = max_k (c_y + sqrt(R^2 - dx_k^2 - dz_k^2)) over the spheres under
  /// it, plus a margin of 1e-9 R so that rounding does not leave it a hair inside.
  void lift_onto_floor(ParticleSystem<3>& s, Index i) const {
    const double x = s.x(i, 0), z = s.x(i, 2);
    double y = s.x(i, 1);
    for_each_candidate(x, z, [&](Index k) {
      const double dx = x - centre_x[static_cast<std::size_t>(k)], dz = z - centre_z[static_cast<std::size_t>(k)];
      y = std::max(y, centre_y + std::sqrt(std::max(0.0, radius * radius - dx * dx - dz * dz)));
    });
    s.x(i, 1) = y + 1e-9 * radius;
  }
};

/// Lays out count (along x, from d) x count_z (along z) spheres with the pitch, noise, layout
/// and seed of `d`, the grid's first centre at (first_x, height, 0):
///   positions: x_ij = first_x + R (pitch i + noise N),  z_ij = R (pitch j + noise N);
///   gaps:      x_ij = x_{i-1,j} + R (pitch + noise N) along each row, z_ij = z_{i,j-1} + R (pitch + noise N)
///              along each column;
/// drawing (N_x, N_z) for each sphere, row by row (j outer, i inner).
inline SphereFloor make_sphere_floor(const CircleSurfaceDefinition& d, long count_z) {
  check_floor_definition(d);
  if (count_z < 1) throw std::invalid_argument("sphere floor: need at least one row along z, got " + std::to_string(count_z));
  SphereFloor f;
  f.radius = d.radius;
  f.centre_y = d.height;
  f.rule = d.contact;
  f.count_x = d.count;
  f.count_z = count_z;
  const std::size_t n = static_cast<std::size_t>(d.count * count_z);
  f.centre_x.resize(n);
  f.centre_z.resize(n);
  Random random(d.seed);
  const double R = d.radius;
  for (long j = 0; j < count_z; ++j) {
    for (long i = 0; i < d.count; ++i) {
      const std::size_t k = static_cast<std::size_t>(i + d.count * j);
      const double nx = random.normal(), nz = random.normal();
      if (d.layout == FloorLayout::positions) {
        f.centre_x[k] = d.first_x + R * (d.pitch * static_cast<double>(i) + d.noise * nx);
        f.centre_z[k] = R * (d.pitch * static_cast<double>(j) + d.noise * nz);
      } else {
        f.centre_x[k] = i == 0 ? d.first_x : f.centre_x[k - 1] + R * (d.pitch + d.noise * nx);
        f.centre_z[k] = j == 0 ? 0.0 : f.centre_z[k - static_cast<std::size_t>(d.count)] + R * (d.pitch + d.noise * nz);
      }
    }
  }
  f.build_cells();
  return f;
}

}  // namespace springs
