#pragma once
/// \file simulation.hpp
/// The step loop: start, then step N times, calling an observer every K steps, stopping on a
/// non-finite state, an observer's request or Ctrl-C.

#include <springs/interrupt.hpp>
#include <springs/particle_system.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace springs {

/// A run that cannot go on: the state stopped being finite, or the energy ran away.
/// Names the step, the time and (where known) the particle, and says the likely cause.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(long step, double time, Index particle, const std::string& what)
      : std::runtime_error(what), step_(step), time_(time), particle_(particle) {}
  long step() const { return step_; }
  double time() const { return time_; }
  Index particle() const { return particle_; }  ///< -1 when no single particle is to blame

 private:
  long step_;
  double time_;
  Index particle_;
};

struct RunSettings {
  double dt = 1e-3;              ///< time step [time]
  long steps = 1000;             ///< number of steps to take
  long sample_every = 1;         ///< call the observer every this many steps (and at the end)
  double stability_limit = 0.0;  ///< estimated largest stable dt [time], for error messages; 0 = unknown
};

enum class RunStatus {
  completed,    ///< all steps taken
  stopped,      ///< the observer asked to stop (e.g. the object left the surface)
  interrupted,  ///< SIGINT/SIGTERM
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

/// The likely cause of a blow-up at time step dt, for messages.
inline std::string blow_up_cause(double dt, double stability_limit) {
  std::ostringstream msg;
  if (stability_limit > 0.0 && dt > stability_limit) {
    msg << "dt = " << dt << " is above the estimated stability limit " << stability_limit
        << "; use a smaller --dt (or --dt auto)";
  } else if (stability_limit > 0.0) {
    msg << "dt = " << dt << " is below the estimated stability limit " << stability_limit
        << ", so look for a spring of zero length, a collision pushing particles too far, or a force "
           "that grows without bound";
  } else {
    msg << "most often dt is above the stability limit; try a smaller --dt";
  }
  return msg.str();
}

/// Throws SimulationError if any position or velocity is NaN or infinite.
template <int Dim>
void check_finite(const ParticleSystem<Dim>& s, long step, double time, double dt, double stability_limit) {
  const Index bad = s.first_non_finite();
  if (bad < 0) return;
  std::ostringstream msg;
  msg << "non-finite state at step " << step << " (t = " << time << "), particle " << bad << ": x = ("
      << s.x.row(bad) << "), v = (" << s.v.row(bad) << "); likely cause: " << blow_up_cause(dt, stability_limit);
  throw SimulationError(step, time, bad, msg.str());
}

/// Runs `integrator` on `model` for settings.steps steps of settings.dt.
/// `observe(step, time)` is called after start (step 0), every sample_every steps and after the
/// last step; it returns false to stop the run. Observers run outside the step itself, so their
/// cost scales with the sampling rate, not with dt. Throws SimulationError on a non-finite state
/// (checked every step); whatever the observer wrote before stays written.
template <class M, class I, class Observer>
RunResult run(M& model, I& integrator, const RunSettings& settings, Observer&& observe) {
  RunResult result;
  const double dt = settings.dt;
  integrator.start(model, dt);
  check_finite(model.system, 0, 0.0, dt, settings.stability_limit);
  if (!observe(0L, 0.0)) {
    result.status = RunStatus::stopped;
    return result;
  }
  const long every = settings.sample_every > 0 ? settings.sample_every : 1;
  for (long n = 1; n <= settings.steps; ++n) {
    integrator.step(model, dt);
    const double t = static_cast<double>(n) * dt;
    check_finite(model.system, n, t, dt, settings.stability_limit);
    result.steps = n;
    result.time = t;
    if (n % every == 0 || n == settings.steps) {
      if (!observe(n, t)) {
        result.status = RunStatus::stopped;
        return result;
      }
    }
    if (interrupt_requested()) {
      if (n % every != 0 && n != settings.steps) observe(n, t);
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
