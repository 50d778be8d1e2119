#pragma once
/// \file integrator.hpp
/// Choosing an integrator at run time while each step loop is compiled for one integrator.
///
/// An integrator is a struct with
///   static constexpr const char* name;  static constexpr int order;
///   static constexpr bool symplectic, unconditionally_stable;
///   static constexpr ForceQuadrature force_quadrature;  // how its kicks weigh the force over a step
///   static constexpr bool velocity_at_half_steps;       // system.v is V^{n-1/2}, not V^n
///   template <class Model> void start(Model&, double dt);   // once, before the first step
///   template <class Model> void step(Model&, double dt);    // X^n -> X^{n+1}
///   template <int Dim> void synchronized_velocity(const ParticleSystem<Dim>&, double dt,
///                                                 Matrix<Dim>& v_n) const;
/// The Model gives compute_forces(), colliders.apply(system, dt) and the system, so higher-order
/// or implicit methods keep their own scratch state (sized in start(), so step() does not
/// allocate) and plug in without touching the scenes. Colliders run once per step, after the
/// last position update. Between steps every integrator's state is system.x, system.v and
/// system.f alone (scratch is overwritten by each step), which stability.hpp relies on.
///
/// | name             | order | symplectic | reversible | force evaluations | stable for (undamped) |
/// |------------------|-------|------------|------------|-------------------|-----------------------|
/// | leapfrog         | 2 (1 with damping) | yes | yes   | 1                 | dt < 2/omega          |
/// | euler            | 1     | no         | no         | 1                 | never (c/omega^2 damped) |
/// | symplectic-euler | 1     | yes        | no         | 1                 | dt < 2/omega          |
/// | verlet           | 2     | yes        | yes        | 1                 | dt < 2/omega          |
/// | rk4              | 4     | no         | no         | 4                 | dt < 2.828/omega      |
/// | forest-ruth      | 4 (1 with damping) | yes | yes   | 3                 | dt < 1.573/omega      |
/// | backward-euler   | 1     | no         | no         | 1 + Newton steps  | every dt              |
/// | blanes-moan4     | 4 (1 with damping) | yes | yes   | 6                 | dt < 5.03/omega       |
/// | blanes-moan6     | 6 (1 with damping) | yes | yes   | 11                | dt < 9.07/omega       |
/// | dopri5           | 5, adaptive (atol, rtol) | no | no | 6 per step tried  | its controller keeps h stable |
/// | tsit5            | 5, adaptive (atol, rtol) | no | no | 6 per step tried  | its controller keeps h stable |
///
/// force_quadrature (force_quadrature.hpp) and velocity_at_half_steps tell an observer of the
/// steps how to replay them: which sum of the forces system.f shows between steps the velocity
/// update amounts to, and whether the stored velocity lags the positions by half a step (then
/// V^n = V^{n-1/2} + (dt/2) M^{-1} F^n, what synchronized_velocity() returns). experiments/
/// marble_drop.hpp closes its momentum and energy ledgers with them.
///
/// | name             | force_quadrature    | velocity_at_half_steps |
/// |------------------|---------------------|------------------------|
/// | leapfrog         | trapezoid           | yes                    |
/// | euler            | left_sum            | no                     |
/// | symplectic-euler | left_sum            | no                     |
/// | verlet           | trapezoid_predicted | no                     |
/// | every other one  | stages              | no                     |
///
/// Adaptive integrators (dopri5, tsit5) have `static constexpr bool adaptive = true`, the tolerances
/// absolute_tolerance and relative_tolerance, and statistics() (accepted and rejected steps);
/// their step(model, dt) advances by the output interval dt with internal steps of their own
/// and dense output (embedded_runge_kutta.hpp). is_adaptive_v<I> tells them apart.

#include <springs/integrators/backward_euler.hpp>
#include <springs/integrators/blanes_moan.hpp>
#include <springs/integrators/dormand_prince.hpp>
#include <springs/integrators/explicit_euler.hpp>
#include <springs/integrators/forest_ruth.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/integrators/runge_kutta4.hpp>
#include <springs/integrators/symplectic_euler.hpp>
#include <springs/integrators/tsitouras.hpp>
#include <springs/integrators/velocity_verlet.hpp>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace springs {

enum class IntegratorKind {
  leapfrog,
  euler,
  symplectic_euler,
  verlet,
  rk4,
  forest_ruth,
  backward_euler,
  blanes_moan4,
  blanes_moan6,
  dopri5,
  tsit5
};

/// Whether integrator I controls its own internal step (has `adaptive = true`).
template <class I, class = void>
struct is_adaptive : std::false_type {};
template <class I>
struct is_adaptive<I, std::enable_if_t<I::adaptive>> : std::true_type {};
template <class I>
inline constexpr bool is_adaptive_v = is_adaptive<I>::value;

/// Sets atol = rtol = tolerance [1] on an adaptive integrator; a fixed-step one has none.
template <class I>
void set_tolerance(I& integrator, double tolerance) {
  if constexpr (is_adaptive_v<I>) integrator.absolute_tolerance = integrator.relative_tolerance = tolerance;
}

/// Every kind, leap-frog (the default) first.
inline std::vector<IntegratorKind> integrator_kinds() {
  return {IntegratorKind::leapfrog,    IntegratorKind::euler,       IntegratorKind::symplectic_euler,
          IntegratorKind::verlet,      IntegratorKind::rk4,         IntegratorKind::forest_ruth,
          IntegratorKind::backward_euler, IntegratorKind::blanes_moan4, IntegratorKind::blanes_moan6,
          IntegratorKind::dopri5,      IntegratorKind::tsit5};
}

/// Calls fn(integrator) with a fresh integrator of the chosen kind; fn is instantiated once per
/// kind, so the step loop inside it has no run-time branch on the method.
template <class Fn>
decltype(auto) with_integrator(IntegratorKind kind, Fn&& fn) {
  switch (kind) {
    case IntegratorKind::euler: return fn(ExplicitEuler{});
    case IntegratorKind::symplectic_euler: return fn(SymplecticEuler{});
    case IntegratorKind::verlet: return fn(VelocityVerlet{});
    case IntegratorKind::rk4: return fn(RungeKutta4{});
    case IntegratorKind::forest_ruth: return fn(ForestRuth{});
    case IntegratorKind::backward_euler: return fn(BackwardEuler{});
    case IntegratorKind::blanes_moan4: return fn(BlanesMoan4{});
    case IntegratorKind::blanes_moan6: return fn(BlanesMoan6{});
    case IntegratorKind::dopri5: return fn(DormandPrince5{});
    case IntegratorKind::tsit5: return fn(Tsitouras5{});
    case IntegratorKind::leapfrog: break;
  }
  return fn(LeapFrog{});
}

inline const char* integrator_name(IntegratorKind k) {
  return with_integrator(k, [](auto integrator) { return decltype(integrator)::name; });
}

/// The names accepted by parse_integrator, for option choices, help texts and error messages.
inline std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (IntegratorKind k : integrator_kinds()) names.emplace_back(integrator_name(k));
  return names;
}
/// The names of the fixed-step integrators only: for scenes whose force is not smooth in time
/// (ex1's random force, drawn afresh at every evaluation), where no error control can work.
inline std::vector<std::string> fixed_step_integrator_names() {
  std::vector<std::string> names;
  for (IntegratorKind k : integrator_kinds()) {
    with_integrator(k, [&](auto integrator) {
      if constexpr (!is_adaptive_v<decltype(integrator)>) names.emplace_back(decltype(integrator)::name);
    });
  }
  return names;
}

inline std::string integrator_choices() {
  std::string list;
  for (const auto& n : integrator_names()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

inline IntegratorKind parse_integrator(const std::string& name) {
  for (IntegratorKind k : integrator_kinds()) {
    if (name == integrator_name(k)) return k;
  }
  throw std::invalid_argument("unknown integrator '" + name + "' (allowed: " + integrator_choices() + ")");
}

}  // namespace springs
