#pragma once
/// \file integrator.hpp
/// Choosing an integrator at run time while each step loop is compiled for one integrator.
///
/// An integrator is a struct with
///   static constexpr const char* name;  static constexpr int order;  bool symplectic;
///   template <class Model> void start(Model&, double dt);   // once, before the first step
///   template <class Model> void step(Model&, double dt);    // X^n -> X^{n+1}
///   template <int Dim> void synchronized_velocity(const ParticleSystem<Dim>&, double dt,
///                                                 Matrix<Dim>& v_n) const;
/// The Model gives compute_forces(), colliders.apply(system, dt) and the system, so higher-order
/// or implicit methods keep their own scratch state and plug in without touching the scenes.

#include <springs/integrators/explicit_euler.hpp>
#include <springs/integrators/leapfrog.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace springs {

enum class IntegratorKind { leapfrog, euler };

inline const char* integrator_name(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::leapfrog: return LeapFrog::name;
    case IntegratorKind::euler: return ExplicitEuler::name;
  }
  return "?";
}

/// The names accepted by parse_integrator, for option choices, help texts and error messages.
inline std::vector<std::string> integrator_names() { return {LeapFrog::name, ExplicitEuler::name}; }
inline std::string integrator_choices() {
  std::string list;
  for (const auto& n : integrator_names()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

inline IntegratorKind parse_integrator(const std::string& name) {
  if (name == LeapFrog::name) return IntegratorKind::leapfrog;
  if (name == ExplicitEuler::name) return IntegratorKind::euler;
  throw std::invalid_argument("unknown integrator '" + name + "' (allowed: " + integrator_choices() + ")");
}

/// Calls fn(integrator) with a fresh integrator of the chosen kind; fn is instantiated once per
/// kind, so the step loop inside it has no run-time branch on the method.
template <class Fn>
decltype(auto) with_integrator(IntegratorKind kind, Fn&& fn) {
  switch (kind) {
    case IntegratorKind::euler: return fn(ExplicitEuler{});
    case IntegratorKind::leapfrog: break;
  }
  return fn(LeapFrog{});
}

}  // namespace springs
