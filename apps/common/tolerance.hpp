#pragma once
/// \file tolerance.hpp
/// --tol, the tolerance of the adaptive integrators (dopri5, tsit5), and their step statistics
/// for summary.json; fixed-step integrators ignore both.

#include "parameters.hpp"

#include <springs/integrators/integrator.hpp>
#include <springs/io/json.hpp>

namespace springs::app {

/// Default --tol: atol = rtol = 1e-6 (lengths, velocities and relative) [1].
inline constexpr double default_tolerance = 1e-6;

/// Adds --tol to an app's options.
inline void add_tolerance_option(Parameters& p, double& tolerance) {
  p.add("tol", tolerance,
        "absolute and relative error tolerance per step of the adaptive integrators (dopri5, tsit5); "
        "fixed-step integrators ignore it",
        "1", Range::closed(1e-14, 1.0));
}

/// Sets atol = rtol = tolerance on an adaptive integrator; does nothing for the others.
template <class I>
void set_tolerance(I& integrator, double tolerance) {
  if constexpr (is_adaptive_v<I>) integrator.absolute_tolerance = integrator.relative_tolerance = tolerance;
}

/// The step statistics of an adaptive integrator after its run (null for fixed-step ones).
template <class I>
io::Json adaptive_json(const I& integrator) {
  io::Json j;
  if constexpr (is_adaptive_v<I>) {
    const AdaptiveStatistics& s = integrator.statistics();
    j["tolerance"] = integrator.relative_tolerance;
    j["accepted_steps"] = s.accepted;
    j["rejected_steps"] = s.rejected;
    j["contact_rejected_steps"] = s.contact_rejected;
    j["contact_steps"] = s.contact_steps;
    j["stiffness_limited_steps"] = s.stiffness_limited;
    j["force_evaluations"] = s.force_evaluations;
    j["smallest_step"] = s.accepted > 0 ? s.smallest_step : 0.0;
    j["largest_step"] = s.largest_step;
  }
  return j;
}

}  // namespace springs::app
