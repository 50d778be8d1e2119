#pragma once
/// \file rigid_contact.hpp
/// RigidBallContacts<Floor>: the contact rules of contact_rule.hpp for a floor of static rigid
/// balls (the circles of CircleSurface, the cylinders they are in 3D, the spheres of SphereFloor),
/// written once over the floor's geometry.

#include <springs/colliders/contact_rule.hpp>
#include <springs/event_driven/collision_time.hpp>
#include <springs/particle_system.hpp>
#include <springs/types.hpp>

namespace springs {

/// The rules for a floor `Floor` that derives from RigidBallContacts<Floor> and gives:
///   ContactRule rule;  double radius;  long contacts, fallbacks;  double top() const;
///   Vector<Dim> offset(p, body) const      p minus the body's centre, in the contact space (for a
///                                          cylinder along z the z component is 0);
///   Vector<Dim> in_plane(v) const          v's part in that space;
///   for_each_near(a, b, visit) const       visit(body) for every body that can be within R of a
///                                          point of the segment [a, b] (a superset);
///   bool inside(p) const;  void mirror_near(system, i)   (the mirror rule, which counts);
///   void add_impulse(j)                    adds j = m (v_new - v) to the floor's sum.
/// Every function touches particle i alone, so apply_particle can run in the fused step.
template <class Floor>
struct RigidBallContacts {
  /// The rule after the drift, for every particle (the step of any integrator).
  template <int Dim>
  void apply(ParticleSystem<Dim>& s, double dt) {
    for (Index i = 0; i < s.size(); ++i) apply_particle(s, i, dt);
  }

  /// The rule after the drift for particle i (x = X^{n+1}, v = V^{n+1/2}): the mirror, or the
  /// time of impact along the drift's line from X^{n+1} - dt V^{n+1/2} (split-step, when the
  /// integrator does not split its steps, falls back to that). A particle above the tops before
  /// and after the drift is never near a body: the inline common case.
  template <int Dim>
  void apply_particle(ParticleSystem<Dim>& s, Index i, double dt) {
    Floor& f = floor();
    const double y = s.x(i, 1), top = f.top();
    if (f.rule == ContactRule::mirror) {
      if (y >= top || s.is_fixed(i)) return;
      f.mirror_near(s, i);
      return;
    }
    if ((y >= top && y - dt * s.v(i, 1) >= top) || s.is_fixed(i)) return;
    time_of_impact(s, i, dt);
  }

  /// Whether the integrator should split its steps at the contacts (the split-step rule).
  bool splits_steps() const { return floor().rule == ContactRule::split_step; }
  /// A step with events begins (a static floor keeps no per-step state).
  void begin_events(double /*dt*/) {}

  /// The earliest entry of a free particle into a body within the sub-step of length h, along
  /// its sub-step path (path_entry_time) from x with the kicked velocity v and the acceleration
  /// f / m: paths that end inside a body or cross one. A particle above the tops at both ends of
  /// its chord is skipped (a graze below them is at most (|v| h)^2 / 8R deep, and not seen).
  /// `stuck` is set when a particle ends inside without an entry (it started inside, leaving).
  template <int Dim>
  ContactEvent next_event(const ParticleSystem<Dim>& s, double h, bool& stuck) const {
    const Floor& f = floor();
    ContactEvent first;
    const double top = f.top();
    for (Index i = 0; i < s.size(); ++i) {
      if ((s.x(i, 1) + h * s.v(i, 1) >= top && s.x(i, 1) >= top) || s.is_fixed(i)) continue;
      const Vector<Dim> x = s.x.row(i), w = s.v.row(i);
      const Vector<Dim> a = s.inverse_mass[i] * s.f.row(i);
      const Vector<Dim> wp = f.in_plane(w), ap = f.in_plane(a);
      f.for_each_near(x, Vector<Dim>(x + h * w), [&](Index body) {
        const double t = path_entry_time(f.offset(x, body), wp, ap, h, f.radius, stuck);
        if (t < event_driven::never) first.keep_earlier(ContactEvent{t, i, body, -1});
      });
    }
    return first;
  }

  /// The contact of event e at its instant: particle e.particle on the surface of body e.body,
  /// s.v its velocity at that instant; reflects it if approaching.
  template <int Dim>
  void resolve_event(ParticleSystem<Dim>& s, const ContactEvent& e) {
    reflect(s, e.particle, Vector<Dim>(s.x.row(e.particle)), e.body);
  }

  /// The fallback of a split step cut short (past the cap, a contact that returns within the
  /// step, or a particle stuck inside): the rest of the step, of length `left`, was drifted; the
  /// time-of-impact rule takes it over along each particle's drift line (it leaves none inside:
  /// past its own cap the mirror). `cut`: this floor's contact was the one cut off, counted in
  /// fallbacks.
  template <int Dim>
  void resolve_rest(ParticleSystem<Dim>& s, double left, bool cut) {
    Floor& f = floor();
    if (cut) ++f.fallbacks;
    for (Index i = 0; i < s.size(); ++i) {
      const double y = s.x(i, 1), top = f.top();
      if ((y >= top && y - left * s.v(i, 1) >= top) || s.is_fixed(i)) continue;
      time_of_impact(s, i, left);
    }
  }

 private:
  Floor& floor() { return static_cast<Floor&>(*this); }
  const Floor& floor() const { return static_cast<const Floor&>(*this); }

  /// Reflects particle i's velocity about the normal of `body` at p (the particle's position).
  template <int Dim>
  void reflect(ParticleSystem<Dim>& s, Index i, const Vector<Dim>& p, Index body) {
    Floor& f = floor();
    const Vector<Dim> d = f.offset(p, body);
    const double norm = d.norm();
    Vector<Dim> n = Vector<Dim>::Zero();
    n[1] = 1.0;  // at the centre itself the normal is undefined: straight up
    if (norm > 0.0) n = d / norm;
    Vector<Dim> v = s.v.row(i);
    if (reflect_if_approaching(v, n) >= 0.0) return;
    f.add_impulse(Vector<Dim>(s.mass[i] * (v - Vector<Dim>(s.v.row(i)))));
    s.v.row(i) = v;
    ++f.contacts;
  }

  /// The time-of-impact rule for particle i: from p = X^{n+1} - dt v along v, the first entry
  /// into any body (event_driven::pair_contact_time, the gas's stable root, within the time
  /// left), reflection there, the rest drifted; up to contact_cap contacts, then the rest drifted
  /// and the mirror rule (counted in fallbacks). A particle whose line meets no body keeps its
  /// x and v untouched.
  template <int Dim>
  [[gnu::noinline]] void time_of_impact(ParticleSystem<Dim>& s, Index i, double dt) {
    Floor& f = floor();
    Vector<Dim> v = s.v.row(i);
    Vector<Dim> p = Vector<Dim>(s.x.row(i)) - dt * v;
    double left = dt;
    bool touched = false;
    for (int k = 0;; ++k) {
      ContactEvent e;
      const Vector<Dim> w = f.in_plane(v);
      f.for_each_near(p, Vector<Dim>(p + left * v), [&](Index body) {
        const double t = event_driven::pair_contact_time(f.offset(p, body), w, f.radius, left);
        if (t <= left) e.keep_earlier(ContactEvent{t, i, body, -1});
      });
      if (!e.found()) break;
      if (k == contact_cap) {
        s.x.row(i) = p + left * v;
        s.v.row(i) = v;
        if (f.inside(Vector<Dim>(s.x.row(i)))) {
          f.mirror_near(s, i);
          ++f.fallbacks;
        }
        return;
      }
      p += e.time * v;
      left -= e.time;
      s.v.row(i) = v;
      reflect(s, i, p, e.body);
      v = s.v.row(i);
      touched = true;
    }
    if (!touched) return;  // no contact: X^{n+1} and V^{n+1/2} as the drift left them
    s.x.row(i) = p + left * v;
    s.v.row(i) = v;
    if (f.inside(Vector<Dim>(s.x.row(i)))) {  // round-off at a contact point: never left inside
      f.mirror_near(s, i);
      ++f.fallbacks;
    }
  }
};

}  // namespace springs
