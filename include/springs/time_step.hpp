#pragma once
/// \file time_step.hpp
/// The time-step policy of every run: --dt auto, substeps below the stability limit, and the
/// refusal of an unstable step unless forced, in one function returning one plan.

#include <springs/integrators/integrator.hpp>
#include <springs/io/units.hpp>
#include <springs/stability.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace springs {

/// --dt auto takes this fraction of the chosen integrator's stability limit: a margin for the
/// estimate's linearisation about the start (stretched springs, contacts, the other modes'
/// damping) and for accuracy, which near the limit is poor for every method.
constexpr double auto_time_step_fraction = 0.5;

/// Automatic substeps split dt into the fewest equal steps below this fraction of the limit
/// (a margin for contacts and for the linearisation of the estimate).
constexpr double substep_limit_fraction = 0.9;

/// The most steps a run may take (it also keeps a step count from overflowing a long).
constexpr double max_steps = 1e12;

/// The number of steps of `duration` [time] at `dt` [time], refused up front with
/// std::invalid_argument (exit 2 in the apps) naming `what` when it is below `min_steps` (0 or 1
/// step answers no question: no period, no fit, no decay) or above max_steps.
inline long step_count(double duration, double dt, const std::string& what, long min_steps = 2) {
  const double n = duration / dt;
  if (!(n >= static_cast<double>(min_steps) - 0.5) || !(n <= max_steps)) {
    std::ostringstream msg;
    msg << what << " = " << duration << " at dt = " << dt << " is " << n << " steps (allowed: " << min_steps << " to "
        << max_steps << " steps); change the time or --dt";
    throw std::invalid_argument(msg.str());
  }
  return static_cast<long>(std::llround(n));
}

/// What the user asked for.
struct TimeStepRequest {
  double dt = 1e-3;         ///< the step asked for [time]; ignored when automatic
  bool automatic = false;   ///< --dt auto
  long substeps = 1;        ///< integrator steps per dt; 0 = as few as keep dt/substeps stable
  bool has_substeps = false;  ///< the app offers --substeps (named in the refusal)
  bool force = false;       ///< run even above the limit
  double fallback = 1e-3;   ///< dt for auto when nothing limits the step (no springs, no damping) [time]
  double duration = 0.0;    ///< the run's simulated time [time]; 0: the plan counts no steps
  std::string duration_option = "--t-end";  ///< the option that set it, for the refusal
};

/// The time step of a run and where it came from.
struct TimeStepPlan {
  StabilityEstimate estimate;  ///< stiffest mode of the scene at the start (computed once per run)
  IntegratorKind integrator = IntegratorKind::leapfrog;
  double limit = 0.0;          ///< the integrator's largest stable dt [time]; 0 = none, infinity = any
  double dt = 0.0;             ///< the output (sampling) step [time]
  long substeps = 1;           ///< integrator steps per dt
  double dt_used = 0.0;        ///< dt / substeps, the step integrated with [time]
  bool automatic = false;      ///< dt = auto_time_step_fraction * limit (or of leap-frog's, see plan_time_step)
  bool forced = false;         ///< dt_used is not below the limit: run because of force
  long steps = 0;              ///< steps of dt over the request's duration (0 without one)
  long integrator_steps = 0;   ///< steps of dt_used: steps x substeps
};

/// Plans the step of integrator `kind` on a scene with stiffest mode `est`:
///   dt: the request's, or with automatic auto_time_step_fraction of the limit; for an
///     unconditionally stable method, of the leap-frog limit (the step that still resolves the
///     stiffest mode: beyond it accuracy, not stability, sets dt); with no limit at all,
///     `fallback`;
///   substeps 0: ceil(dt / (substep_limit_fraction limit)) equal substeps (1 without a finite limit);
///   otherwise the request's substeps, and dt/substeps at or above the limit is refused with
///     std::invalid_argument (exit 2 in the apps) naming the limit and the ways out, unless force;
///   steps: the duration at dt (step_count: too few or too many are refused), counted once here
///     for the run to take.
inline TimeStepPlan plan_time_step(IntegratorKind kind, const StabilityEstimate& est, const TimeStepRequest& r) {
  if (!std::isfinite(est.omega_max) || !std::isfinite(est.damping_rate)) {
    std::ostringstream msg;
    msg << "the scene's stiffest mode is not finite (omega_max = " << est.omega_max << "/time, damping rate "
        << est.damping_rate << "/time): the spring constants, damping or masses are too extreme to simulate; "
           "use values whose ratios (ks/m, kd/m) stay well within the range of double";
    throw std::invalid_argument(msg.str());
  }
  TimeStepPlan p;
  p.estimate = est;
  p.integrator = kind;
  p.limit = stable_time_step(kind, est);
  p.automatic = r.automatic;
  const std::string name = integrator_name(kind);
  p.dt = r.dt;
  if (r.automatic) {
    const double base = std::isfinite(p.limit) ? p.limit : stable_time_step(IntegratorKind::leapfrog, est);
    if (!(base > 0.0)) {
      std::ostringstream msg;
      msg << "--dt auto: " << name << " is unstable at every dt for this scene (omega_max = " << est.omega_max
          << "/time, no damping); choose another --integrator, or give --dt with --force";
      throw std::invalid_argument(msg.str());
    }
    p.dt = std::isfinite(base) ? auto_time_step_fraction * base : r.fallback;
  }
  if (r.substeps == 0 && p.limit > 0.0) {
    p.substeps = std::isfinite(p.limit)
                     ? std::max(1L, static_cast<long>(std::ceil(p.dt / (substep_limit_fraction * p.limit))))
                     : 1L;
  } else {
    p.substeps = std::max(1L, r.substeps);
  }
  p.dt_used = p.dt / static_cast<double>(p.substeps);
  if (!(p.dt_used < p.limit)) {
    if (!r.force) {
      std::ostringstream msg;
      if (r.has_substeps) {
        msg << "dt/substeps = " << p.dt_used << " is not below the " << name << " stability limit " << p.limit;
      } else {
        msg << "--dt " << p.dt << " is not below the stability limit " << p.limit << " of " << name;
      }
      msg << " for this scene (omega_max = " << est.omega_max << "/time, damping rate " << est.damping_rate
          << "/time), so the run would blow up; use --dt auto (" << auto_time_step_fraction << " of the limit)";
      if (r.has_substeps && p.limit > 0.0) {
        msg << ", --substeps " << static_cast<long>(std::ceil(p.dt / (substep_limit_fraction * p.limit)))
            << " (or 0 for automatic)";
      }
      msg << ", a smaller --dt, another --integrator (backward-euler has no limit), or --force to run anyway";
      throw std::invalid_argument(msg.str());
    }
    p.forced = true;
  }
  if (r.duration > 0.0) {
    p.steps = step_count(r.duration, p.dt, r.duration_option);
    step_count(r.duration, p.dt_used, r.duration_option);  // the substeps too stay below max_steps
    p.integrator_steps = p.steps * p.substeps;
  }
  return p;
}

/// The time step's field table (springs/io/describe.hpp).
template <class F>
void describe(F& f, const TimeStepPlan& p) {
  f.field("omega_max", p.estimate.omega_max, "1/time", "highest angular frequency of the scene's springs at the start");
  f.field("damping_rate", p.estimate.damping_rate, "1/time", "damping force per velocity per mass of that mode");
  f.field("leapfrog_dt_limit", p.estimate.leapfrog_dt, "time", "leap-frog's largest stable step for that mode");
  f.field("integrator", std::string(integrator_name(p.integrator)), "", "the integrator of the run");
  f.field("dt_limit", p.limit, "time", "the integrator's largest stable step (0: none, inf: any)");
  f.field("dt", p.dt, "time", "the output (sampling) step");
  f.field("substeps", p.substeps, "1", "integrator steps per dt");
  f.field("dt_used", p.dt_used, "time", "dt / substeps, the step integrated with");
  f.field("auto", p.automatic, "", "dt was chosen as safety_fraction of the limit (--dt auto)");
  f.field("safety_fraction", auto_time_step_fraction, "1", "the fraction of the limit --dt auto takes");
  f.field("forced", p.forced, "", "dt_used is not below the limit: run anyway because of --force");
}

/// One line for stdout: the estimate, the limit and the step, in the run's units.
inline std::string time_step_report(const TimeStepPlan& p, io::UnitSystem units = io::UnitSystem::normalised) {
  std::ostringstream s;
  s << "stability: omega_max = " << p.estimate.omega_max << ", damping rate " << p.estimate.damping_rate << " ["
    << io::unit_label("1/time", units) << "]; " << integrator_name(p.integrator) << " limit dt < " << p.limit
    << "; dt = " << p.dt;
  if (p.automatic) s << " (auto)";
  if (p.substeps > 1) s << " in " << p.substeps << " substeps of " << p.dt_used;
  s << " [" << io::unit_label("time", units) << "]";
  if (p.forced) s << " (ABOVE the limit: --force)";
  return s.str();
}

}  // namespace springs
