#pragma once
/// \file contact_rule.hpp
/// ContactRule: how a rigid contact (a particle reaching a circle, a cylinder, a sphere, or the
/// marble) is resolved within a time step, chosen at run time by name; the contact event that
/// the split step passes between the colliders and the integrator; and the entry time of a
/// particle's path within a step, on which the rules rest.
///
/// The rules (docs/contacts.md has the measurements behind each statement):
///
///   mirror          sections 3.9.4-3.9.5 of the exercise: after the drift a particle
///                   at distance d < R from a centre is moved out to 2R - d along the normal n and
///                   its velocity reflected, v - 2 (v.n) n, if it was approaching. One pass after
///                   the step, no extra force evaluation.
///   time-of-impact  impulsive Verlet (Houndonougbo, Laird and Leimkuhler 1999): the drift's
///                   straight line x^n + t v^{n+1/2} is followed to its first entry into a body,
///                   the velocity reflected there, and the rest of the step drifted with the
///                   reflected velocity (several contacts in time order). Exact for free flight;
///                   no extra force evaluation.
///   split-step      the whole system's leap-frog step is split at each contact: velocity-Verlet
///                   sub-steps to the contact time (found on each particle's sub-step path, so the
///                   particle lands on the surface), the force evaluated there, the particle's
///                   synchronised velocity reflected, and the rest of the step taken the same way.
///                   One extra force evaluation per contact; a step without contact is the plain
///                   leap-frog step, bit for bit. Leap-frog only: with other integrators the
///                   colliders run after the step and this rule acts as time-of-impact.
///                   The scenes' default (default_contact_rule): it keeps the energy of long runs
///                   that the exercise's mirror lets drift by tens of per cent.
///
/// Energy per contact, with forces (measured by benchmarks/contact_study, docs/contacts.md):
/// mirror and time-of-impact err by O(dt) (the kick that holds the force of the step's start
/// straddles the velocity jump: the part of the step's impulse after the contact acts on the
/// unreflected velocity); split-step errs by O(dt^2) in the energy and O(dt^3) in leap-frog's
/// modified energy once its jump h^2/12 (v'.K v' - v.K v) at the reflection is accounted (K the
/// springs' stiffness matrix); with a constant force (gravity only) split-step is exact.
///
/// Several contacts in one step are taken in time order, at most contact_cap of them (per particle
/// for time-of-impact, per step for split-step). Past the cap, time-of-impact drifts the rest and
/// resolves any particle then inside by the mirror rule; split-step (also when a particle meets
/// the same body twice within a step) hands the rest of the step to time-of-impact. Each such
/// hand-over is counted in the collider's fallbacks. No particle ends a step inside a rigid body.

#include <springs/event_driven/collision_time.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs {

enum class ContactRule { mirror, time_of_impact, split_step };

/// Every rule, the exercise's (mirror) first.
inline std::vector<ContactRule> contact_rules() {
  return {ContactRule::mirror, ContactRule::time_of_impact, ContactRule::split_step};
}

/// The rule of the scenes' definitions (CircleSurfaceDefinition, NetDefinition) and the apps:
/// split-step, whose energy error per contact is second order in dt (docs/contacts.md). A
/// collider built by hand (CircleSurface, SphereFloor, MarbleContact) keeps the exercise's
/// mirror until its `rule` is set.
inline constexpr ContactRule default_contact_rule = ContactRule::split_step;

inline const char* contact_rule_name(ContactRule r) {
  switch (r) {
    case ContactRule::mirror: return "mirror";
    case ContactRule::time_of_impact: return "time-of-impact";
    case ContactRule::split_step: return "split-step";
  }
  return "?";
}

/// The names parse_contact_rule accepts, for option choices and error messages.
inline std::vector<std::string> contact_rule_names() {
  std::vector<std::string> names;
  for (ContactRule r : contact_rules()) names.emplace_back(contact_rule_name(r));
  return names;
}

inline std::string contact_rule_choices() {
  std::string list;
  for (const auto& n : contact_rule_names()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

/// The rule of that name; throws std::invalid_argument naming the value and the allowed names.
inline ContactRule parse_contact_rule(const std::string& name) {
  for (ContactRule r : contact_rules()) {
    if (name == contact_rule_name(r)) return r;
  }
  throw std::invalid_argument("unknown contact rule '" + name + "' (allowed: " + contact_rule_choices() + ")");
}

/// Contacts resolved in time order within one step: per particle (time-of-impact) or per step
/// (split-step). Past it the collider's fallback takes the rest, counted in its fallbacks.
inline constexpr int contact_cap = 16;

/// A particle on a body's surface: |d|^2 - R^2 within this fraction of R^2 (a relative distance
/// of 5e-10) counts as touching, so that the round-off of a contact point found a step before is
/// not taken for a new entry.
inline constexpr double touching_tolerance = 1e-9;

/// The next contact within a (sub-)step, as a collider reports it to the split step.
struct ContactEvent {
  double time = event_driven::never;  ///< from the sub-step's start [time]
  Index particle = -1;  ///< the particle that reaches the body
  Index body = -1;      ///< which body (circle, sphere, or the net particle the marble meets)
  int member = -1;      ///< which collider of the ColliderSet (set by ColliderSet)

  bool found() const { return time < event_driven::never; }
  /// Keeps the earlier of the two (the first one on a tie, so the particle order decides).
  void keep_earlier(const ContactEvent& e) {
    if (e.time < time) *this = e;
  }
};

namespace detail {

/// A root of a function with f(lo) >= 0 > f(hi) on [lo, hi] by Newton's method from `guess`,
/// bisecting whenever a Newton step leaves the bracket; `fn(t, f, df)` sets f(t) and f'(t).
/// Stops when the step is below 4 ulp of hi or after 100 iterations (bisection alone halves the
/// bracket to that width in about 60). Returns the last iterate.
template <class Fn>
double bracketed_newton(Fn&& fn, double lo, double hi, double guess) {
  double t = (guess > lo && guess < hi) ? guess : 0.5 * (lo + hi);
  for (int k = 0; k < 100; ++k) {
    double f = 0.0, df = 0.0;
    fn(t, f, df);
    if (f == 0.0) return t;
    if (f > 0.0) {
      lo = t;
    } else {
      hi = t;
    }
    double next = df != 0.0 ? t - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 4.0 * std::numeric_limits<double>::epsilon() * hi) return next;
    t = next;
  }
  return t;
}

}  // namespace detail

/// Time t in [0, h] at which a particle enters a ball (a circle, a sphere) of radius R, given
/// that it ends the sub-step inside it, along the path of a velocity-Verlet sub-step of length h:
///   q(t) = d + t w + t (t - h)/2 a = d + t u + t^2 a/2,   u = w - (h/2) a,
/// with d the particle's offset from the centre at t = 0, w its kicked velocity (the leap-frog
/// drift x + h w ends at q(h)), a its acceleration held over the sub-step (u is then its velocity
/// at t = 0). This is the position the sub-step of length t would give it, so the particle
/// stepped to the returned time lies on the surface. Cases, with f(t) = |q(t)|^2 - R^2 and
/// f(0) = c0, f'(0) = c1 = 2 d.u:
/// - outside at 0 (c0 above touching_tolerance R^2): the root of f in (0, h), by Newton from the
///   straight chord's contact time (event_driven::pair_contact_time, exact when a = 0);
/// - touching or inside at 0 and approaching (c1 < 0): 0, the contact is now;
/// - touching and leaving (c1 >= 0), back inside by h (a particle that bounced is pressed back):
///   the root of (f(t) - c0)/t = c1 + c2 t + c3 t^2 + c4 t^3, the re-entry;
/// - otherwise (inside from the start and leaving, still inside at h): `never`, for the caller's
///   fallback (the mirror rule after the step).
/// A path that enters and leaves within the sub-step (a graze, at most (|w| h)^2 / 8R deep) does
/// not end inside and is not seen: it would only have turned the tiny normal velocity of the
/// graze, and the kinetic energy not at all.
template <int Dim>
double entry_time_ending_inside(const Vector<Dim>& d, const Vector<Dim>& w, const Vector<Dim>& a, double h,
                                double radius) {
  const double r2 = radius * radius;
  const Vector<Dim> u = w - (0.5 * h) * a;
  const Vector<Dim> b = 0.5 * a;
  const double c0 = d.squaredNorm() - r2;
  const double c1 = 2.0 * d.dot(u);
  if (c0 <= touching_tolerance * r2) {
    if (c1 < 0.0) return 0.0;
    const double c2 = u.squaredNorm() + 2.0 * d.dot(b), c3 = 2.0 * u.dot(b), c4 = b.squaredNorm();
    const double g_end = c1 + h * (c2 + h * (c3 + h * c4));
    if (!(g_end < 0.0)) return event_driven::never;
    return detail::bracketed_newton(
        [&](double t, double& g, double& dg) {
          g = c1 + t * (c2 + t * (c3 + t * c4));
          dg = c2 + t * (2.0 * c3 + 3.0 * t * c4);
        },
        0.0, h, -c1 / c2);
  }
  const double chord = event_driven::pair_contact_time(d, w, radius);
  return detail::bracketed_newton(
      [&](double t, double& f, double& df) {
        const Vector<Dim> q = d + t * u + (t * t) * b;
        f = q.squaredNorm() - r2;
        df = 2.0 * q.dot(u + (2.0 * t) * b);
      },
      0.0, h, chord);
}

/// Time t in [0, h] at which a particle enters a ball of radius R along its sub-step path
/// q(t) = d + t w + t (t - h)/2 a (as entry_time_ending_inside), also when the path crosses the
/// ball within the sub-step and ends outside it (a thin part of a body, such as the notch between
/// two overlapping circles): then the path is inside at the chord's closest approach to the
/// centre, t* = -d.w/|w|^2, and the entry is the one on [0, t*], the same path seen as a sub-step
/// of length t* with the kicked velocity w + (t* - h)/2 a. `never` if the path is inside at
/// neither; `stuck` is set when it ends inside without an entry (inside from the start, leaving).
template <int Dim>
double path_entry_time(const Vector<Dim>& d, const Vector<Dim>& w, const Vector<Dim>& a, double h, double radius,
                       bool& stuck) {
  const double r2 = radius * radius;
  double reach = h;
  if (!((d + h * w).squaredNorm() < r2)) {
    const double speed2 = w.squaredNorm();
    if (!(speed2 > 0.0)) return event_driven::never;
    reach = std::min(h, -d.dot(w) / speed2);
    if (!(reach > 0.0)) return event_driven::never;
    if (!((d + reach * (w + (0.5 * (reach - h)) * a)).squaredNorm() < r2)) return event_driven::never;
  }
  const double t = entry_time_ending_inside<Dim>(d, w + (0.5 * (reach - h)) * a, a, reach, radius);
  if (!(t < event_driven::never) && reach == h) stuck = true;
  return t;
}

/// The elastic reflection of sections 3.9.4: v - 2 (v.n) n for a unit normal n, if v.n < 0
/// (approaching); returns the normal velocity v.n before it (a positive one is left alone).
template <int Dim>
double reflect_if_approaching(Vector<Dim>& v, const Vector<Dim>& n) {
  const double vn = v.dot(n);
  if (vn < 0.0) v -= (2.0 * vn) * n;
  return vn;
}

}  // namespace springs
