#pragma once
/// \file split_step.hpp
/// The leap-frog step split at its contacts: the split-step contact rule (contact_rule.hpp).

#include <springs/colliders/contact_rule.hpp>
#include <springs/particle_system.hpp>

#include <type_traits>
#include <utility>

namespace springs::detail {

/// Whether a model's colliders can ask for split steps (a ColliderSet, which answers at run time).
template <class M, class = void>
struct SplitsSteps : std::false_type {};
template <class M>
struct SplitsSteps<M, std::void_t<decltype(std::declval<const M&>().colliders.template splits_steps<M::dimension>())>>
    : std::true_type {};

/// One leap-frog step (Eqs. 32-33) from X^n, V^{n-1/2}, F^n, split at the contacts within it.
///
/// Leap-frog is velocity Verlet with the velocity stored half a step back; within the step the
/// kicked velocity w = V^{n+1/2} and the force F^n give each particle the sub-step path
///   x(t) = x + t w + t (t - h)/2 M^{-1} F     (t in [0, h], h = dt: x(h) = X^n + dt V^{n+1/2}),
/// the position a velocity-Verlet step of length t would give it. The colliders report the first
/// particle to enter a body along these paths (next_event). Without one the step is the plain
/// leap-frog drift, bit for bit. With one at time t:
///   u = w + (t - h)/2 M^{-1} F,  x += t u,  F = F(x, u),  v = u + t/2 M^{-1} F
/// (a velocity-Verlet sub-step of length t: the particle lands on the surface, v is every
/// particle's velocity at that instant), the collider reflects the particle's v (resolve_event),
/// and the rest h - t of the step starts again from w = v + (h - t)/2 M^{-1} F, in time order,
/// at most contact_cap contacts. Past the cap, or when the same particle meets the same body a
/// second time within the step (a bounce that returns within one step: a resting or chattering
/// contact, whose inelastic bounces would shrink without end), the rest of the step is drifted
/// and the colliders resolve it by the time-of-impact rule along the drift (resolve_rest), and
/// count the cut-off contact in their fallbacks. At the end
/// V^{n+1/2} = w + (h - dt)/2 M^{-1} F^{n+1}, so that the synchronised velocity
/// V^{n+1/2} + dt/2 M^{-1} F^{n+1} is the last sub-step's. Each contact costs one force
/// evaluation; no scratch memory.
///
/// Energy: every sub-step is a velocity-Verlet step and the reflection keeps the kinetic energy
/// at the contact instant, so a contact errs by O(dt^2) (docs/contacts.md), against O(dt) for the
/// rules that reflect V^{n+1/2} after the drift; a constant force (gravity) is integrated exactly.
/// Velocity-dependent forces are evaluated with the half-kicked u, as leap-frog does with
/// V^{n-1/2}.
template <class M>
void split_leapfrog_step(M& model, double dt) {
  constexpr int Dim = M::dimension;
  auto& s = model.system;
  auto& colliders = model.colliders;
  const auto inverse_mass = s.inverse_mass.asDiagonal();
  s.v.noalias() += dt * (inverse_mass * s.f);  // Eq. (32): w = V^{n+1/2}
  colliders.template begin_events<Dim>(dt);
  double left = dt;
  bool stuck = false;
  ContactEvent seen[contact_cap];
  for (int k = 0;; ++k) {
    const ContactEvent e = colliders.template next_event<Dim>(s, left, stuck);
    bool again = k == contact_cap;
    for (int j = 0; j < k && !again; ++j) {
      again = seen[j].member == e.member && seen[j].particle == e.particle && seen[j].body == e.body;
    }
    if (!e.found() || again) {
      s.x.noalias() += left * s.v;  // Eq. (33) over what is left of the step
      colliders.template finish_split_step<Dim>(s, dt, left, e.found() || stuck, e.found() ? e.member : -1);
      model.compute_forces();
      if (k > 0) s.v.noalias() += (0.5 * (left - dt)) * (inverse_mass * s.f);
      return;
    }
    seen[k] = e;
    const double t = e.time;
    s.v.noalias() += (0.5 * (t - left)) * (inverse_mass * s.f);  // u
    if (t > 0.0) {
      s.x.noalias() += t * s.v;
      model.compute_forces();
    }
    s.v.noalias() += (0.5 * t) * (inverse_mass * s.f);  // the velocity at the contact
    colliders.resolve_event(s, e);
    left -= t;
    s.v.noalias() += (0.5 * left) * (inverse_mass * s.f);  // w of the rest
  }
}

}  // namespace springs::detail
