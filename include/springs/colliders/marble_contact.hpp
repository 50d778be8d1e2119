#pragma once
/// \file marble_contact.hpp
/// MarbleContact: two-way, frictionless contact between a rigid sphere (the marble, one particle
/// of the system with a radius) and the particles of a regular net (bonus exercise 2, section 3.7).

#include <springs/colliders/contact_rule.hpp>
#include <springs/event_driven/collision_time.hpp>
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

/// The impulse of one marble-particle contact: particle p (inverse mass w_p, 0 if fixed) touching
/// the sphere about the marble m (inverse mass W) with unit normal n from the marble's centre to
/// the particle. With u = (v_p - V) . n the normal relative velocity, an approaching pair (u < 0)
/// gets the impulse
///   j = -(1 + e) u / (w_p + W)        (particle: v_p += j w_p n;  marble: V -= j W n),
/// after which u' = -e u. Momentum m_p v_p + M V is unchanged (equal and opposite impulses), and
/// the kinetic energy drops by 1/2 mu (1 - e^2) u^2 with the reduced mass mu = 1/(w_p + W):
/// none for e = 1. (The mirror rule, resolve_marble_contact, then removes the overlap
/// d = R - |x_p - X| by moving the two along n in proportion to their inverse masses,
/// x_p += d w_p/(w_p+W) n, X -= d W/(w_p+W) n, which keeps their centre of mass in place.) A
/// fixed particle (w_p = 0) neither moves nor takes impulse: the marble bounces off it as off a
/// wall. Generic in Dim: the pair physics has no dimension.
template <int Dim>
ContactImpulse<Dim> marble_impulse(ParticleSystem<Dim>& s, Index marble, Index p, const Vector<Dim>& n,
                                   double restitution) {
  ContactImpulse<Dim> c;
  c.touched = true;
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
  return c;
}

/// The mirror rule of a marble-particle pair: if particle p is inside the sphere, the impulse of
/// marble_impulse along n = (x_p - X)/|x_p - X|, then the overlap removed (see above).
template <int Dim>
ContactImpulse<Dim> resolve_marble_contact(ParticleSystem<Dim>& s, Index marble, Index p, double radius,
                                      double restitution) {
  const Vector<Dim> d = s.x.row(p) - s.x.row(marble);
  const double dist2 = d.squaredNorm();
  if (!(dist2 < radius * radius) || !(dist2 > 0.0)) return ContactImpulse<Dim>{};
  const double dist = std::sqrt(dist2);
  const Vector<Dim> n = d / dist;
  const ContactImpulse<Dim> c = marble_impulse(s, marble, p, n, restitution);
  const double wp = s.inverse_mass[p];
  const double wm = s.inverse_mass[marble];
  const double w = wp + wm;
  if (!(w > 0.0)) return c;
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

/// The marble's contact with a net, as a collider: every net particle whose rest position lies
/// within radius + margin of the marble's centre in x and z (an index box over the regular net,
/// (2 (R + margin)/h + 1)^2 particles, not the whole net) can touch it. By `rule`
/// (contact_rule.hpp):
/// - mirror (default): after the drift each particle of the box inside the sphere is resolved by
///   resolve_marble_contact, in index order (sequential impulses: each conserves momentum);
/// - time-of-impact: after the drift the marble and the box particles go back along their drift
///   lines (x - (dt - t) v) and meet in time order: the first pair to touch (the gas's
///   pair_contact_time on their relative line) takes marble_impulse at that instant, both
///   continue with their new velocities, up to contact_cap contacts, then the mirror;
/// - split-step: the leap-frog step is split at each contact (next_event, resolve_event), the
///   impulse taken with the velocities of that instant.
/// `margin` covers how far net particles move sideways from their rest positions; the experiment
/// checks at every sample that none moved further (MarbleDrop).
///
/// The marble is a sphere with a frictionless surface: every impulse is along the normal through
/// its centre, so no contact gives it a torque, and its orientation and spin are left out (they
/// would stay constant). Tangential friction would need them.
///
/// Ledgers kept here (the contact is where they happen): the impulse fixed particles gave the
/// marble (part of the border's reaction), the kinetic energy lost in inelastic contacts, per
/// step the contact count and the largest approach distance per step relative to R (the check
/// against tunnelling: a particle must not cross a large part of the sphere in one step), and
/// the moves of the last apply() (which bodies it displaced and kicked after the drift, and the
/// force they felt), from which the drop's energy ledger computes the energy the discrete
/// contact added (none under split-step, whose contacts happen at their instant: moves is empty).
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
  ContactRule rule = ContactRule::mirror;  ///< how a contact is resolved (contact_rule.hpp)

  Vector<3> fixed_impulse = Vector<3>::Zero();  ///< sum of impulses fixed particles gave the marble [mass length/time]
  double energy_lost = 0.0;        ///< kinetic energy lost in inelastic contacts so far [energy]
  long impulses = 0;               ///< contacts with an impulse, over the run
  long fallbacks = 0;              ///< contacts the rule left to the mirror (past contact_cap), over the run
  long touching = 0;               ///< particles inside the sphere at the last step (split-step: contacts in it)
  double max_step_fraction = 0.0;  ///< max over impulses of (approach speed) dt / R, over the run
  std::vector<Move> moves;         ///< the bodies the last apply() moved, each once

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

  /// Calls visit(p) for every net particle p of the lookup box, in index order.
  template <class Visit>
  void for_each_in_box(const ParticleSystem<3>& s, Visit&& visit) const {
    Index i_lo, i_hi, k_lo, k_hi;
    lookup_box(s, i_lo, i_hi, k_lo, k_hi);
    for (Index k = k_lo; k <= k_hi; ++k) {
      for (Index i = i_lo; i <= i_hi; ++i) visit(grid.index(i, k));
    }
  }

  /// The rule after the drift (split-step, when the integrator does not split, acts as
  /// time-of-impact).
  void apply(ParticleSystem<3>& s, double dt) {
    dt_ = dt;
    if (rule == ContactRule::mirror) {
      apply_mirror(s);
    } else {
      apply_time_of_impact(s, dt);
    }
  }

  bool splits_steps() const { return rule == ContactRule::split_step; }

  /// A step of length dt with events begins: the per-step counts restart.
  void begin_events(double dt) {
    dt_ = dt;
    touching = 0;
    moves.clear();
  }

  /// The earliest entry of a box particle into the sphere within the sub-step of length h, on
  /// their relative sub-step path (path_entry_time with the relative offset, kicked velocity and
  /// acceleration); `stuck` as for the rigid floors.
  ContactEvent next_event(const ParticleSystem<3>& s, double h, bool& stuck) const {
    ContactEvent first;
    const Vector3 xm = s.x.row(marble), wm = s.v.row(marble);
    const Vector3 am = s.inverse_mass[marble] * s.f.row(marble);
    for_each_in_box(s, [&](Index p) {
      const Vector3 d = Vector3(s.x.row(p)) - xm;
      const Vector3 w = Vector3(s.v.row(p)) - wm;
      const Vector3 a = s.inverse_mass[p] * Vector3(s.f.row(p)) - am;
      const double t = path_entry_time(d, w, a, h, radius, stuck);
      if (t < event_driven::never) first.keep_earlier(ContactEvent{t, p, p, -1});
    });
    return first;
  }

  /// The impulse of event e at its instant (the velocities of that instant).
  void resolve_event(ParticleSystem<3>& s, const ContactEvent& e) {
    const Vector3 d = s.x.row(e.particle) - s.x.row(marble);
    const double norm = d.norm();
    if (!(norm > 0.0)) return;
    record(s, e.particle, marble_impulse<3>(s, marble, e.particle, d / norm, restitution));
    ++touching;
  }

  /// The fallback of a split step cut short (as RigidBallContacts::resolve_rest): the rest of the
  /// step, of length `left`, by the time-of-impact rule; `cut` counts a fallback.
  void resolve_rest(ParticleSystem<3>& s, double left, bool cut) {
    if (cut) ++fallbacks;
    const long events = touching;
    apply_time_of_impact(s, left);
    touching += events;
  }

 private:
  double dt_ = 0.0;  ///< the step of the last apply() or begin_events() [time]

  /// Books one contact's impulse (a touch without one only counts as touching).
  void record(const ParticleSystem<3>& s, Index p, const ContactImpulse<3>& c) {
    if (!c.approached) return;
    ++impulses;
    energy_lost += c.energy_lost;
    max_step_fraction = std::max(max_step_fraction, c.approach_speed * dt_ / radius);
    if (s.inverse_mass[p] == 0.0) fixed_impulse -= c.impulse * c.normal;
  }

  /// The move of body b, appended the first time it changes: dx and dv start at minus the drift's
  /// x and v, and finish_moves() adds the final ones.
  void note_move(const ParticleSystem<3>& s, Index b) {
    for (const Move& m : moves) {
      if (m.index == b) return;
    }
    moves.push_back(Move{b, -Vector3(s.x.row(b)), -Vector3(s.v.row(b)), s.f.row(b)});
  }
  void finish_moves(const ParticleSystem<3>& s) {
    for (Move& m : moves) {
      m.dx += s.x.row(m.index);
      m.dv += s.v.row(m.index);
    }
  }

  void apply_mirror(ParticleSystem<3>& s) {
    moves.clear();
    const Vector<3> marble_x = s.x.row(marble), marble_v = s.v.row(marble);
    long inside = 0;
    for_each_in_box(s, [&](Index p) {
      const Vector<3> x_p = s.x.row(p), v_p = s.v.row(p);
      const ContactImpulse<3> c = resolve_marble_contact(s, marble, p, radius, restitution);
      if (!c.touched) return;
      ++inside;
      if (s.inverse_mass[p] > 0.0) {
        moves.push_back(Move{p, Vector<3>(s.x.row(p)) - x_p, Vector<3>(s.v.row(p)) - v_p, s.f.row(p)});
      }
      record(s, p, c);
    });
    if (inside > 0) {
      moves.push_back(Move{marble, Vector<3>(s.x.row(marble)) - marble_x, Vector<3>(s.v.row(marble)) - marble_v,
                           s.f.row(marble)});
    }
    touching = inside;
  }

  /// Time-of-impact: body b is at x_b - (dt - t) v_b at time t of the step (x_b, v_b its drifted
  /// position and velocity, kept so after each contact: x_b = x_b(t) + (dt - t) v_b').
  void apply_time_of_impact(ParticleSystem<3>& s, double dt) {
    moves.clear();
    touching = 0;
    double now = 0.0;
    for (int k = 0;; ++k) {
      const double left = dt - now;
      const Vector3 xm = Vector3(s.x.row(marble)) - left * Vector3(s.v.row(marble));
      const Vector3 vm = s.v.row(marble);
      ContactEvent e;
      for_each_in_box(s, [&](Index p) {
        const Vector3 d = Vector3(s.x.row(p)) - left * Vector3(s.v.row(p)) - xm;
        const double t = event_driven::pair_contact_time(d, Vector3(Vector3(s.v.row(p)) - vm), radius, left);
        if (t <= left) e.keep_earlier(ContactEvent{t, p, p, -1});
      });
      if (!e.found()) break;
      if (k == contact_cap) break;  // the rest: the mirror below, counted
      now += e.time;
      const double rest = dt - now;
      const Index p = e.particle;
      note_move(s, p);
      note_move(s, marble);
      const Vector3 xp = Vector3(s.x.row(p)) - rest * Vector3(s.v.row(p));
      const Vector3 xc = Vector3(s.x.row(marble)) - rest * Vector3(s.v.row(marble));
      const Vector3 d = xp - xc;
      const double norm = d.norm();
      if (norm > 0.0) record(s, p, marble_impulse<3>(s, marble, p, Vector3(d / norm), restitution));
      s.x.row(p) = xp + rest * Vector3(s.v.row(p));
      s.x.row(marble) = xc + rest * Vector3(s.v.row(marble));
      ++touching;
    }
    // Past the cap, or round-off at a contact point: no particle is left inside.
    for_each_in_box(s, [&](Index p) {
      if (!((s.x.row(p) - s.x.row(marble)).squaredNorm() < radius * radius)) return;
      note_move(s, p);
      note_move(s, marble);
      record(s, p, resolve_marble_contact(s, marble, p, radius, restitution));
      ++fallbacks;
    });
    finish_moves(s);
  }
};

}  // namespace springs
