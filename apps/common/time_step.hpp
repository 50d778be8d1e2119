#pragma once
/// \file time_step.hpp
/// --dt auto and the refusal of an unstable --dt, the same in every app.

#include "parameters.hpp"

#include <springs/integrators/integrator.hpp>
#include "json.hpp"
#include <springs/stability.hpp>

#include <cmath>
#include <sstream>
#include <string>

namespace springs::app {

/// --dt auto takes this fraction of the chosen integrator's stability limit: a margin for the
/// estimate's linearisation about the start (stretched springs, contacts, the other modes'
/// damping) and for accuracy, which near the limit is poor for every method.
constexpr double auto_safety_fraction = 0.5;

/// The time step of a run and where it came from.
struct ResolvedTimeStep {
  StabilityEstimate estimate;  ///< stiffest mode of the scene at the start
  std::string integrator;      ///< name of the integrator the limit is for
  double limit = 0.0;          ///< its largest stable dt [time]; 0 = none, infinity = any
  double dt = 0.0;             ///< the step used [time]
  bool automatic = false;      ///< dt = auto_safety_fraction * limit (or of leap-frog's, see below)
  bool forced = false;         ///< above the limit, run because of --force
};

/// Resolves `dt` for integrator `kind` on a scene with stiffest mode `est`:
///   auto: auto_safety_fraction of the limit; for an unconditionally stable method, of the
///     leap-frog limit (the step that still resolves the stiffest mode: beyond it accuracy, not
///     stability, sets dt); with no limit at all (no springs, no damping), `fallback` [time];
///   a number above the limit: refused with a UsageError giving the limit and the ways out,
///     unless `force`. Writes the chosen number back into dt.value (for summary.json).
inline ResolvedTimeStep resolve_time_step(TimeStep& dt, IntegratorKind kind, const StabilityEstimate& est, bool force,
                                        double fallback) {
  if (!std::isfinite(est.omega_max) || !std::isfinite(est.damping_rate)) {
    std::ostringstream msg;
    msg << "the scene's stiffest mode is not finite (omega_max = " << est.omega_max << "/time, damping rate "
        << est.damping_rate << "/time): the spring constants, damping or masses are too extreme to simulate; "
           "use values whose ratios (ks/m, kd/m) stay well within the range of double";
    throw UsageError(msg.str());
  }
  ResolvedTimeStep c;
  c.estimate = est;
  c.integrator = integrator_name(kind);
  c.limit = stable_time_step(kind, est);
  c.automatic = dt.automatic;
  if (dt.automatic) {
    const double base = std::isfinite(c.limit) ? c.limit : stable_time_step(IntegratorKind::leapfrog, est);
    if (!(base > 0.0)) {
      std::ostringstream msg;
      msg << "--dt auto: " << c.integrator << " is unstable at every dt for this scene (omega_max = " << est.omega_max
          << "/time, no damping); choose another --integrator, or give --dt with --force";
      throw UsageError(msg.str());
    }
    dt.value = std::isfinite(base) ? auto_safety_fraction * base : fallback;
  } else if (!(dt.value < c.limit)) {
    if (!force) {
      std::ostringstream msg;
      msg << "--dt " << dt.value << " is not below the stability limit " << c.limit << " of " << c.integrator
          << " for this scene (omega_max = " << est.omega_max << "/time, damping rate " << est.damping_rate
          << "/time), so the run would blow up; use --dt auto (" << auto_safety_fraction
          << " of the limit), a smaller --dt, another --integrator (backward-euler has no limit), or --force to "
             "run anyway";
      throw UsageError(msg.str());
    }
    c.forced = true;
  }
  c.dt = dt.value;
  return c;
}

/// One line for stdout: the estimate, the limit and the step.
inline std::string time_step_report(const ResolvedTimeStep& c) {
  std::ostringstream s;
  s << "stability: omega_max = " << c.estimate.omega_max << "/time, damping rate " << c.estimate.damping_rate
    << "/time; " << c.integrator << " limit dt < " << c.limit << "; dt = " << c.dt;
  if (c.automatic) s << " (auto)";
  if (c.forced) s << " (ABOVE the limit: --force)";
  return s.str();
}

inline Json time_step_json(const ResolvedTimeStep& c) {
  Json j = Json::object();
  j["omega_max"] = c.estimate.omega_max;
  j["damping_rate"] = c.estimate.damping_rate;
  j["integrator"] = c.integrator;
  j["dt_limit"] = c.limit;
  j["dt"] = c.dt;
  j["auto"] = c.automatic;
  j["safety_fraction"] = auto_safety_fraction;
  j["forced"] = c.forced;
  return j;
}

}  // namespace springs::app
