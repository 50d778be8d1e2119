#pragma once
/// \file energy_guard.hpp
/// EnergyGuard: stops a run whose total energy runs away, long before it overflows to NaN.

#include <springs/energies.hpp>
#include <springs/simulation.hpp>

#include <cmath>
#include <sstream>

namespace springs {

/// For a scene whose total energy should stay near its start (undamped, unforced: conserved;
/// damped: decreasing), an explicit integrator above its stability limit shows itself as
/// exponential energy growth. The guard throws SimulationError once
///   |E_tot - E_tot(0)| > growth_limit * (|E_k(0)| + |E_p(0)| + |E_spring(0)|),
/// i.e. once the energy has changed by more than growth_limit times the energy scale of the
/// start (10 by default: far beyond any integrator's honest error, far below overflow).
class EnergyGuard {
 public:
  EnergyGuard(const Energies& initial, double dt, double stability_limit, double growth_limit = 10.0)
      : initial_(initial.total()),
        scale_(std::abs(initial.kinetic) + std::abs(initial.potential) + std::abs(initial.spring)),
        dt_(dt),
        stability_limit_(stability_limit),
        growth_limit_(growth_limit) {}

  void check(long step, double time, const Energies& e) const {
    const double change = std::abs(e.total() - initial_);
    if (!(change > growth_limit_ * scale_) && std::isfinite(e.total())) return;
    std::ostringstream msg;
    msg << "runaway energy at step " << step << " (t = " << time << "): total energy " << e.total()
        << " against " << initial_ << " at the start; likely cause: " << blow_up_cause(dt_, stability_limit_);
    throw SimulationError(step, time, -1, msg.str());
  }

 private:
  double initial_;
  double scale_;
  double dt_;
  double stability_limit_;
  double growth_limit_;
};

}  // namespace springs
