#pragma once
/// \file tolerance.hpp
/// --tol, the tolerance of the adaptive integrators (dopri5, tsit5); fixed-step integrators
/// ignore it. Their step statistics describe themselves (describe(AdaptiveStatistics)).

#include "parameters.hpp"

namespace springs::app {

/// Adds --tol to an app's options.
inline void add_tolerance_option(Parameters& p, double& tolerance) {
  p.add("tol", tolerance,
        "absolute and relative error tolerance per step of the adaptive integrators (dopri5, tsit5); "
        "fixed-step integrators ignore it",
        "1", Range::closed(1e-14, 1.0));
}

}  // namespace springs::app
