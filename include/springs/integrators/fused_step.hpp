#pragma once
/// \file fused_step.hpp
/// FusedLeapFrog<Model>: whether a model's leap-frog step can run as one sweep over memory
/// (SpringForce::fused_leapfrog_step), decided at compile time from its forces and colliders.

#include <springs/colliders/collider_set.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>

namespace springs::detail {

/// Any other model: no fused step (LeapFrog runs its passes one after the other).
template <class M>
struct FusedLeapFrog {
  static constexpr bool applies = false;
  static bool step(M&, double) { return false; }
};

/// Springs alone, no colliders: the step is kick, drift, f = springs.
template <int Dim>
struct FusedLeapFrog<Model<Dim, ForceSet<SpringForce>, NoColliders>> {
  static constexpr bool applies = true;
  static bool step(Model<Dim, ForceSet<SpringForce>, NoColliders>& m, double dt) {
    return m.forces.template get<SpringForce>().template fused_leapfrog_step<false>(m.system, dt, 0.0);
  }
};

/// Springs then gravity, no colliders: kick, drift, f = springs - m g e_y (in ForceSet's order).
template <int Dim>
struct FusedLeapFrog<Model<Dim, ForceSet<SpringForce, Gravity>, NoColliders>> {
  static constexpr bool applies = true;
  static bool step(Model<Dim, ForceSet<SpringForce, Gravity>, NoColliders>& m, double dt) {
    return m.forces.template get<SpringForce>().template fused_leapfrog_step<true>(m.system, dt,
                                                                                  m.forces.template get<Gravity>().g);
  }
};

}  // namespace springs::detail
