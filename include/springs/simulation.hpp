#pragma once
/// \file simulation.hpp
/// The step loop: start, then step N times, calling an observer every K steps, stopping on a
/// non-finite state, runaway energy, an observer's request or a signal (Ctrl-C, SIGTERM, SIGHUP).

#include <springs/energy_guard.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/interrupt.hpp>
#include <springs/particle_system.hpp>
#include <springs/simulation_error.hpp>
#include <springs/spring_list.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace springs {

struct RunSettings {
  double dt = 1e-3;              ///< time step [time]
  long steps = 1000;             ///< number of steps to take
  long sample_every = 1;         ///< call the observer every this many steps (and at the end)
  /// The integrator's estimated largest stable dt for the scene [time], for error messages
  /// (stable_time_step): 0 = unstable at every dt, infinity = stable at every dt, NaN = not estimated.
  double stability_limit = std::numeric_limits<double>::quiet_NaN();
  long energy_check_every = 64;  ///< EnergyGuard check every this many steps (and at the last); 0 = never
  double energy_growth_limit = 10.0;  ///< EnergyGuard's growth_limit [1]
};

enum class RunStatus {
  completed,    ///< all steps taken
  stopped,      ///< the observer asked to stop (e.g. the object left the surface)
  interrupted,  ///< SIGINT, SIGTERM or SIGHUP
};

inline const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return "completed";
    case RunStatus::stopped: return "stopped";
    case RunStatus::interrupted: return "interrupted";
  }
  return "?";
}

struct RunResult {
  RunStatus status = RunStatus::completed;
  long steps = 0;     ///< steps taken
  double time = 0.0;  ///< simulated time reached [time]
};

/// Throws SimulationError if any position or velocity is NaN or infinite.
template <int Dim>
void check_finite(const ParticleSystem<Dim>& s, long step, double time, const BlowUpContext& context) {
  const Index bad = s.first_non_finite();
  if (bad < 0) return;
  std::ostringstream msg;
  msg << "non-finite state at step " << step << " (t = " << time << "), particle " << bad << ": x = ("
      << s.x.row(bad) << "), v = (" << s.v.row(bad) << "); likely cause: " << blow_up_cause(context);
  throw SimulationError(step, time, bad, msg.str());
}

namespace detail {
/// Whether a force term holds springs: a member `springs` that is a SpringList, or a ForceSet
/// with such a term.
template <class F, class = void>
struct holds_springs : std::false_type {};
template <class F>
struct holds_springs<F, std::enable_if_t<std::is_same_v<std::decay_t<decltype(std::declval<const F&>().springs)>, SpringList>>>
    : std::true_type {};

template <class F>
Index term_spring_count(const F& term) {
  if constexpr (holds_springs<F>::value) {
    return term.springs.size();
  } else {
    return 0;
  }
}
template <class... Terms>
Index term_spring_count(const ForceSet<Terms...>& set) {
  Index count = 0;
  std::apply([&](const auto&... term) { ((count += term_spring_count(term)), ...); }, set.terms);
  return count;
}

/// The number of collider types of a model (0 without a `colliders` ColliderSet).
template <class M, class = void>
struct collider_types : std::integral_constant<std::size_t, 0> {};
template <class M>
struct collider_types<M, std::void_t<decltype(std::declval<const M&>().colliders.members)>>
    : std::integral_constant<std::size_t, std::tuple_size_v<decltype(std::declval<const M&>().colliders.members)>> {};
}  // namespace detail

/// What a blow-up of `model` at step dt is told from (BlowUpContext): the limit, and whether the
/// model has springs and colliders.
template <class M>
BlowUpContext blow_up_context(const M& model, double dt, double stability_limit) {
  return BlowUpContext{dt, stability_limit, detail::term_spring_count(model.forces) > 0,
                       detail::collider_types<M>::value > 0};
}

namespace detail {
template <class M, class = void>
struct has_energies : std::false_type {};
template <class M>
struct has_energies<M, std::void_t<decltype(std::declval<const M&>().energies(std::declval<const M&>().system.v))>>
    : std::true_type {};

}  // namespace detail

/// Runs `integrator` on `model` for settings.steps steps of settings.dt.
/// `observe(step, time)` is called after start (step 0), every sample_every steps and after the
/// last step; it returns false to stop the run. Observers run outside the step itself, so their
/// cost scales with the sampling rate, not with dt. Throws SimulationError on a non-finite state
/// (checked every step) and on runaway energy (EnergyGuard, every energy_check_every steps and
/// when the run ends, for
/// every model with energies(); the velocity is the integrator's stored one, at most half a step
/// off, which the guard's factor-10 margin absorbs). The driving work W(t) of the guard's bound
/// adds F_max * sum_{i,d} |v_id| * (time since the last check) at each check, with F_max the
/// driving terms' driving_force_bound() per component (the power F . v is at most that sum). Whatever the observer wrote before stays written.
template <class M, class I, class Observer>
RunResult run(M& model, I& integrator, const RunSettings& settings, Observer&& observe) {
  RunResult result;
  const double dt = settings.dt;
  integrator.start(model, dt);
  const BlowUpContext context = blow_up_context(model, dt, settings.stability_limit);
  check_finite(model.system, 0, 0.0, context);
  constexpr bool guarded = detail::has_energies<M>::value;
  const long check_every = settings.energy_check_every;
  const double driving_force = term_driving_force_bound(model.forces);
  EnergyGuard guard(Energies{}, context, settings.energy_growth_limit);
  double last_check_time = 0.0;
  if constexpr (guarded) {
    if (check_every > 0) {
      guard = EnergyGuard(model.energies(model.system.v), context, settings.energy_growth_limit);
      guard.check(0, 0.0, model.energies(model.system.v));
    }
  }
  // At every check_every-th step and whenever the run ends (last step, observer's stop, signal):
  // a run that went wrong never ends as completed, stopped or interrupted.
  const auto check_energy = [&](long n, double t, bool last = false) {
    if constexpr (guarded) {
      if (check_every > 0 && (last || n % check_every == 0 || n == settings.steps)) {
        if (driving_force > 0.0) {
          guard.add_driving_work(driving_force * model.system.v.cwiseAbs().sum() * (t - last_check_time));
        }
        last_check_time = t;
        guard.check(n, t, model.energies(model.system.v));
      }
    }
  };
  if (!observe(0L, 0.0)) {
    result.status = RunStatus::stopped;
    return result;
  }
  const long every = settings.sample_every > 0 ? settings.sample_every : 1;
  for (long n = 1; n <= settings.steps; ++n) {
    integrator.step(model, dt);
    const double t = static_cast<double>(n) * dt;
    check_finite(model.system, n, t, context);
    check_energy(n, t);
    result.steps = n;
    result.time = t;
    if (n % every == 0 || n == settings.steps) {
      if (!observe(n, t)) {
        check_energy(n, t, true);
        result.status = RunStatus::stopped;
        return result;
      }
    }
    if (interrupt_requested()) {
      if (n % every != 0 && n != settings.steps) observe(n, t);
      check_energy(n, t, true);
      result.status = RunStatus::interrupted;
      return result;
    }
  }
  return result;
}

/// run() with the velocity at integer steps prepared for the observer:
/// `observe(step, time, v_n)` gets v_n = integrator.synchronized_velocity(...), the velocity at
/// the same instant as system.x (one preallocated buffer, so sampling allocates nothing).
template <class M, class I, class Observer>
RunResult run_synchronized(M& model, I& integrator, const RunSettings& settings, Observer&& observe) {
  auto v_n = model.system.v;
  return run(model, integrator, settings, [&](long step, double time) {
    integrator.synchronized_velocity(model.system, settings.dt, v_n);
    return observe(step, time, static_cast<const decltype(v_n)&>(v_n));
  });
}

}  // namespace springs
