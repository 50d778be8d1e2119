#pragma once
/// \file step_controller.hpp
/// PIStepController: the proportional-integral step-size control of an embedded Runge-Kutta pair.

#include <algorithm>
#include <cmath>

namespace springs {

/// Step-size control from the scaled error norm err of each attempted step (err <= 1: accept),
/// as in Hairer's DOPRI5 (Hairer, Norsett, Wanner, Solving ODEs I, 2nd ed., Sect. II.4 and
/// IV.2, Eq. (2.43c) there; Gustafsson's PI controller):
///   h_new = h * safety * err_n^{-alpha} * err_{n-1}^{beta},  alpha = 1/(q+1) - 0.75 beta,
/// q the lower order of the pair (4 for a 5(4) pair), beta = 0.04, and the factor limited to
/// [min_factor, max_factor]. The err_{n-1} term (the last accepted error, at least 1e-4) damps
/// the step-size oscillations of the pure I controller (beta = 0). After a rejection the next
/// accepted step may not grow, and a rejected step shrinks by err^{-1/(q+1)} only (no memory).
/// Pure arithmetic on the inputs: the same errors give the same steps, bit for bit.
struct PIStepController {
  double safety = 0.9;      ///< fraction of the optimal step taken [1]
  double min_factor = 0.2;  ///< smallest h_new / h [1]
  double max_factor = 10.0; ///< largest h_new / h [1]
  double beta = 0.04;       ///< weight of the previous error (0 = I controller) [1]

  double previous_error = 1e-4;  ///< err of the last accepted step (1e-4 at the start)
  bool last_rejected = false;    ///< whether the last attempt was rejected

  /// Forgets the error history (after a discontinuity, e.g. a contact): the next step is
  /// controlled as a first one.
  void restart() {
    previous_error = 1e-4;
    last_rejected = false;
  }

  /// The next step after an attempt of size h with error err, for a pair of lower order q.
  /// Call with accepted = (err <= 1).
  double next_step(double h, double err, int q, bool accepted) {
    const double alpha = 1.0 / (q + 1) - 0.75 * beta;
    if (!accepted) {
      last_rejected = true;
      const double shrink = std::pow(err, 1.0 / (q + 1)) / safety;
      return h / std::min(1.0 / min_factor, shrink);
    }
    const double e = std::max(err, 1e-10);  // err = 0 (exact step): grow by max_factor
    double factor = safety * std::pow(e, -alpha) * std::pow(previous_error, beta);
    factor = std::clamp(factor, min_factor, max_factor);
    if (last_rejected) factor = std::min(factor, 1.0);
    previous_error = std::max(err, 1e-4);
    last_rejected = false;
    return h * factor;
  }
};

}  // namespace springs
