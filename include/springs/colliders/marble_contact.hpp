#pragma once
/// \file marble_contact.hpp
/// MarbleContact: two-way, frictionless contact between a rigid sphere (the marble, one particle
/// of the system with a radius) and the particles of a regular net (bonus exercise 2, section 3.7).

#include <springs/particle_system.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace springs {

/// What one marble-particle contact did, for the ledgers.
template <int Dim>
struct ContactImpulse {
  Vector<Dim> normal = Vector<Dim>::Zero();  ///< n, from the marble's centre to the particle
  bool touched = false;    ///< the particle was inside the sphere
  bool approached = false; ///< ... and approaching it, so an impulse was applied
  double impulse = 0.0;    ///< |j| [mass length/time], along n on the particle, -n on the marble
  double energy_lost = 0.0;///< kinetic energy removed, 1/2 mu (1 - e^2) u^2 [energy]
  double approach_speed = 0.0; ///< -u = -(v_p - V) . n before the impulse [length/time]
};

/// One marble-particle contact: particle p (inverse mass w_p, 0 if fixed) inside the sphere of
/// radius R about the marble m (inverse mass W), |x_p - X| < R. With n = (x_p - X)/|x_p - X| and
/// u = (v_p - V) . n the normal relative velocity, an approaching pair (u < 0) gets the impulse
///   j = -(1 + e) u / (w_p + W)        (particle: v_p += j w_p n;  marble: V -= j W n),
/// after which u' = -e u. Momentum m_p v_p + M V is unchanged (equal and opposite impulses), and
/// the kinetic energy drops by 1/2 mu (1 - e^2) u^2 with the reduced mass mu = 1/(w_p + W):
/// none for e = 1. The overlap d = R - |x_p - X| is then removed by moving the two along n in
/// proportion to their inverse masses (x_p += d w_p/(w_p+W) n, X -= d W/(w_p+W) n), which keeps
/// their centre of mass in place. A fixed particle (w_p = 0) neither moves nor takes impulse:
/// the marble bounces off it as off a wall. Generic in Dim: the pair physics has no dimension.
template <int Dim>
ContactImpulse<Dim> resolve_marble_contact(ParticleSystem<Dim>& s, Index marble, Index p, double radius,
                                      double restitution) {
  ContactImpulse<Dim> c;
  const Vector<Dim> d = s.x.row(p) - s.x.row(marble);
  const double dist2 = d.squaredNorm();
  if (!(dist2 < radius * radius) || !(dist2 > 0.0)) return c;
  c.touched = true;
  const double dist = std::sqrt(dist2);
  const Vector<Dim> n = d / dist;
  c.normal = n;
  const double wp = s.inverse_mass[p];
  const double wm = s.inverse_mass[marble];
  const double w = wp + wm;
  if (!(w > 0.0)) return c;
  const double u = (s.v.row(p) - s.v.row(marble)).dot(n);
  if (u < 0.0) {
    const double j = -(1.0 + restitution) * u / w;
    s.v.row(p) += (j * wp) * n;
    s.v.row(marble) -= (j * wm) * n;
    c.approached = true;
    c.impulse = j;
    c.energy_lost = 0.5 * (1.0 - restitution * restitution) * u * u / w;
    c.approach_speed = -u;
  }
  // Mirrored out: an approaching pair ends (1 + e) d apart from contact, as if it had collided
  // between the steps (the reflection of section 3.9.4 for e = 1); a separating one only d.
  const double overlap = (c.approached ? 1.0 + restitution : 1.0) * (radius - dist);
  s.x.row(p) += (overlap * wp / w) * n;
  s.x.row(marble) -= (overlap * wm / w) * n;
  return c;
}

/// A regular nx x nz net in the horizontal x-z plane at rest: particle (i, k) has index
/// first + i + nx k and rest position (x0 + i h, ., z0 + k h). The contact uses it to find the
/// particles under the marble without scanning the whole net.
struct NetGrid {
  Index first = 0;     ///< index of particle (0, 0)
  Index nx = 0;        ///< particles along x
  Index nz = 0;        ///< particles along z
  double x0 = 0.0;     ///< rest x of column 0 [length]
  double z0 = 0.0;     ///< rest z of row 0 [length]
  double spacing = 1.0;///< rest spacing h [length]

  Index index(Index i, Index k) const { return first + i + nx * k; }
};

/// The marble's contact with a net, as a collider (runs after each step's drift): every net
/// particle whose rest position lies within radius + margin of the marble's centre in x and z
/// (an index box over the regular net, (2 (R + margin)/h + 1)^2 particles, not the whole net)
/// is resolved by resolve_marble_contact, in index order (sequential impulses: each conserves
/// momentum by itself). `margin` covers how far net particles move sideways from their rest
/// positions; the experiment checks at every sample that none moved further (MarbleDrop).
///
/// The marble is a sphere with a frictionless surface: every impulse is along the normal through
/// its centre, so no contact gives it a torque, and its orientation and spin are left out (they
/// would stay constant). Tangential friction would need them.
///
/// Ledgers kept here (the contact is where they happen): the impulse fixed particles gave the
/// marble (part of the border's reaction), the kinetic energy lost in inelastic contacts, per
/// step the contact count and the largest approach distance per step relative to R (the check
/// against tunnelling: a particle must not cross a large part of the sphere in one step), and
/// the moves of the last apply() (which bodies it displaced and kicked, and the force they felt),
/// from which the drop's energy ledger computes the energy the discrete contact added.
struct MarbleContact {
  /// What apply() did to one body: its displacement, its velocity change, and the force of the
  /// last evaluation (system.f at the time of the contact).
  struct Move {
    Index index = 0;
    Vector<3> dx = Vector<3>::Zero();  ///< [length]
    Vector<3> dv = Vector<3>::Zero();  ///< [length/time]
    Vector<3> f = Vector<3>::Zero();   ///< [force]
  };

  Index marble = 0;          ///< index of the marble in the system
  double radius = 0.1;       ///< marble radius R [length]
  double restitution = 1.0;  ///< e in [0, 1]: 1 elastic
  NetGrid grid;              ///< the net the marble can touch
  double margin = 0.0;       ///< sideways slack of the lookup box [length]

  Vector<3> fixed_impulse = Vector<3>::Zero();  ///< sum of impulses fixed particles gave the marble [mass length/time]
  double energy_lost = 0.0;        ///< kinetic energy lost in inelastic contacts so far [energy]
  long impulses = 0;               ///< contacts with an impulse, over the run
  long touching = 0;               ///< particles inside the sphere at the last step
  double max_step_fraction = 0.0;  ///< max over impulses of (approach speed) dt / R, over the run
  std::vector<Move> moves;         ///< the bodies the last apply() moved (net particles, then the marble)

  /// The most particles the lookup box can hold, plus the marble: the capacity moves needs, so
  /// that apply() never allocates (call once after setting radius, margin and grid).
  void reserve_moves() {
    const auto side = static_cast<std::size_t>(std::ceil(2.0 * (radius + margin) / grid.spacing)) + 2;
    moves.reserve(side * side + 1);
  }

  /// Index box of net cells (inclusive) whose rest position is within R + margin of the marble in
  /// x and z, clipped to the net; empty (lo > hi) when the marble is beside the net.
  void lookup_box(const ParticleSystem<3>& s, Index& i_lo, Index& i_hi, Index& k_lo, Index& k_hi) const {
    const double reach = radius + margin;
    const double h = grid.spacing;
    const double xm = s.x(marble, 0), zm = s.x(marble, 2);
    auto clip = [](double v, Index n) { return static_cast<Index>(std::clamp(v, -1.0, static_cast<double>(n))); };
    i_lo = clip(std::ceil((xm - reach - grid.x0) / h), grid.nx);
    i_hi = clip(std::floor((xm + reach - grid.x0) / h), grid.nx);
    k_lo = clip(std::ceil((zm - reach - grid.z0) / h), grid.nz);
    k_hi = clip(std::floor((zm + reach - grid.z0) / h), grid.nz);
    i_lo = std::max<Index>(i_lo, 0);
    k_lo = std::max<Index>(k_lo, 0);
    i_hi = std::min<Index>(i_hi, grid.nx - 1);
    k_hi = std::min<Index>(k_hi, grid.nz - 1);
  }

  void apply(ParticleSystem<3>& s, double dt) {
    Index i_lo, i_hi, k_lo, k_hi;
    lookup_box(s, i_lo, i_hi, k_lo, k_hi);
    moves.clear();
    const Vector<3> marble_x = s.x.row(marble), marble_v = s.v.row(marble);
    long inside = 0;
    for (Index k = k_lo; k <= k_hi; ++k) {
      for (Index i = i_lo; i <= i_hi; ++i) {
        const Index p = grid.index(i, k);
        const Vector<3> x_p = s.x.row(p), v_p = s.v.row(p);
        const ContactImpulse<3> c = resolve_marble_contact(s, marble, p, radius, restitution);
        if (!c.touched) continue;
        ++inside;
        if (s.inverse_mass[p] > 0.0) {
          moves.push_back(Move{p, Vector<3>(s.x.row(p)) - x_p, Vector<3>(s.v.row(p)) - v_p, s.f.row(p)});
        }
        if (!c.approached) continue;
        ++impulses;
        energy_lost += c.energy_lost;
        max_step_fraction = std::max(max_step_fraction, c.approach_speed * dt / radius);
        if (s.inverse_mass[p] == 0.0) fixed_impulse -= c.impulse * c.normal;
      }
    }
    if (inside > 0) {
      moves.push_back(Move{marble, Vector<3>(s.x.row(marble)) - marble_x, Vector<3>(s.v.row(marble)) - marble_v,
                           s.f.row(marble)});
    }
    touching = inside;
  }
};

}  // namespace springs
