#pragma once
/// \file fused_step.hpp
/// FusedLeapFrog<Model>: whether a model's leap-frog step can run as one sweep over memory
/// (SpringForce::fused_leapfrog_step), decided at compile time from its forces and colliders.

#include <springs/colliders/collider_set.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>

#include <tuple>
#include <type_traits>
#include <utility>

namespace springs::detail {

/// Whether collider C has a per-particle contact, c.apply_particle(system, i, dt), that touches
/// particle i alone (CircleSurface, SphereFloor, under the mirror and time-of-impact rules): then
/// the fused step can run it right after that particle's drift.
template <class C, int Dim, class = void>
struct HasParticleContact : std::false_type {};
template <class C, int Dim>
struct HasParticleContact<C, Dim,
                          std::void_t<decltype(std::declval<C&>().apply_particle(std::declval<ParticleSystem<Dim>&>(), Index{}, 0.0))>>
    : std::true_type {};

/// Any other model: no fused step (LeapFrog runs its passes one after the other).
template <class M>
struct FusedLeapFrog {
  static constexpr bool applies = false;
  static bool step(M&, double) { return false; }
};

/// Springs, optionally then gravity (in ForceSet's order), and colliders that each touch one
/// particle at a time (none, or CircleSurface / SphereFloor): the step is kick, drift, contact
/// per particle, f = springs (- m g e_y). With colliders, only on one thread (see
/// SpringForce::fused_leapfrog_step; on more, step() returns false and LeapFrog takes the passes).
template <int Dim, class Forces, class... Colliders>
struct FusedSpringStep {
  static constexpr bool with_gravity = std::is_same_v<Forces, ForceSet<SpringForce, Gravity>>;
  static constexpr bool applies = (with_gravity || std::is_same_v<Forces, ForceSet<SpringForce>>) &&
                                  (HasParticleContact<Colliders, Dim>::value && ...);

  static bool step(Model<Dim, Forces, ColliderSet<Colliders...>>& m, double dt) {
    if constexpr (!applies) {
      return false;
    } else {
      double g = 0.0;
      if constexpr (with_gravity) g = m.forces.template get<Gravity>().g;
      const SpringForce& springs = m.forces.template get<SpringForce>();
      auto& s = m.system;
      if constexpr (sizeof...(Colliders) == 0) {
        return springs.template fused_leapfrog_step<with_gravity>(s, dt, g);
      } else {
        auto contact = [&](Index p0, Index p1) {
          for (Index i = p0; i < p1; ++i) {
            std::apply([&](auto&... c) { (c.apply_particle(s, i, dt), ...); }, m.colliders.members);
          }
        };
        return springs.template fused_leapfrog_step<with_gravity>(s, dt, g, contact);
      }
    }
  }
};

template <int Dim, class... Forces, class... Colliders>
struct FusedLeapFrog<Model<Dim, ForceSet<Forces...>, ColliderSet<Colliders...>>>
    : FusedSpringStep<Dim, ForceSet<Forces...>, Colliders...> {};

}  // namespace springs::detail
