#pragma once
/// \file tolerance.hpp
/// --tol, the tolerance of the adaptive integrators (dopri5, tsit5), and their step statistics
/// for summary.json; fixed-step integrators ignore both.

#include "parameters.hpp"

#include "json.hpp"

#include <springs/integrators/integrator.hpp>

namespace springs::app {

/// Adds --tol to an app's options.
inline void add_tolerance_option(Parameters& p, double& tolerance) {
  p.add("tol", tolerance,
        "absolute and relative error tolerance per step of the adaptive integrators (dopri5, tsit5); "
        "fixed-step integrators ignore it",
        "1", Range::closed(1e-14, 1.0));
}

/// The step statistics of an adaptive run at tolerance [1], for summary.json.
inline Json adaptive_json(const AdaptiveStatistics& s, double tolerance) {
  Json j = Json::object();
  j["tolerance"] = tolerance;
  j["accepted_steps"] = s.accepted;
  j["rejected_steps"] = s.rejected;
  j["contact_rejected_steps"] = s.contact_rejected;
  j["contact_steps"] = s.contact_steps;
  j["stiffness_limited_steps"] = s.stiffness_limited;
  j["force_evaluations"] = s.force_evaluations;
  j["smallest_step"] = s.accepted > 0 ? s.smallest_step : 0.0;
  j["largest_step"] = s.largest_step;
  return j;
}

}  // namespace springs::app
