#pragma once
/// \file step_halving.hpp
/// The discretisation error of an answer computed at a time step dt, estimated from the same
/// answer at dt/2 and dt/4 (Richardson extrapolation with the observed order).
///
/// A deterministic run has no sampling error: what separates its answer from the exact one is
/// the method's error, A(dt) = A + C dt^p + O(dt^(p+1)). Three runs give the differences
/// d1 = A(dt) - A(dt/2) = C dt^p (1 - 2^-p) and d2 = A(dt/2) - A(dt/4) = d1 2^-p, so the
/// observed order is p = log2(d1/d2) and the error of A(dt) is A(dt) - A = d1 / (1 - 2^-p).
/// The order is observed rather than assumed because it is the answer's, not the integrator's:
/// leap-frog's period is second order, its decay time first order (the damping force is taken
/// from the velocity half a step back), and a measurement from samples (a turning point, a
/// crossing) adds an error of its own that shrinks with dt as well.

#include <algorithm>
#include <cmath>
#include <limits>

namespace springs::analysis {

/// An answer at dt with its estimated discretisation error.
struct StepHalvingError {
  double value = 0.0;  ///< A(dt), the answer as computed [its unit]
  double error = 0.0;  ///< |A(dt) - A| estimated, >= 0 [its unit]
  double order = std::numeric_limits<double>::quiet_NaN();  ///< observed order p; NaN outside the asymptotic range [1]
};

/// The error of a_dt from the same answer at dt/2 and dt/4. In the asymptotic range (the
/// differences shrink, d1/d2 >= 1.5, i.e. p >= 0.58) the error is |d1| / (1 - 2^-p). Below it
/// no order is claimed: differences that shrink slowly (1 < d1/d2 < 1.5) leave the geometric
/// tail |d1| r/(r - 1) still to come, which is kept when it exceeds the distance moved,
/// |d1| + |d2|; differences that change sign or grow (dt too large for the leading term to
/// dominate) give that distance, the only honest scale. Both differences zero (an answer exact to
/// rounding, or independent of dt) give error 0.
inline StepHalvingError step_halving_error(double a_dt, double a_half, double a_quarter) {
  StepHalvingError r;
  r.value = a_dt;
  const double d1 = a_dt - a_half, d2 = a_half - a_quarter;
  if (d1 == 0.0 && d2 == 0.0) return r;
  const double ratio = d2 != 0.0 ? d1 / d2 : std::numeric_limits<double>::infinity();
  if (ratio >= 1.5 && std::isfinite(ratio)) {
    r.order = std::log2(ratio);
    r.error = std::abs(d1) * ratio / (ratio - 1.0);  // d1 / (1 - 2^-p) with 2^p = ratio
  } else {
    r.error = std::abs(d1) + std::abs(d2);
    if (ratio > 1.0 && std::isfinite(ratio)) r.error = std::max(r.error, std::abs(d1) * ratio / (ratio - 1.0));
  }
  return r;
}

}  // namespace springs::analysis
