#pragma once
/// \file energy_guard.hpp
/// EnergyGuard: stops a run whose total energy runs away, long before it overflows to NaN.

#include <springs/energies.hpp>
#include <springs/simulation_error.hpp>

#include <cmath>
#include <sstream>

namespace springs {

/// The energy a scene can have bounds its total energy from above. With E_tot = E_k + E_p +
/// E_spring (gravity's work is in E_p), springs, their damping, drag and rigid colliders can only
/// keep or lower E_tot; only a driving force (the random force of exercise 1) adds energy, at
/// most the work W(t) it can do. So in every scene, damped and forced ones included,
///   E_tot(t) - E_tot(0) <= W(t)
/// up to the integrator's honest error. An explicit integrator above its stability limit shows
/// itself as exponential energy growth, and the guard throws SimulationError once
///   E_tot(t) - E_tot(0) > growth_limit * (|E_k(0)| + |E_p(0)| + |E_spring(0)| + W(t))   and
///   E_tot(t) - E_tot(0) > 1e-6 * (|E_k(t)| + |E_p(t)| + |E_spring(t)|)
/// (growth_limit 10 by default: far beyond any integrator's honest error, far below overflow;
/// the second condition keeps the rounding error of large cancelling terms, such as a long fall,
/// from counting as growth), or once E_tot is not finite.
class EnergyGuard {
 public:
  /// `context` says the step, its stability limit and what the scene has, for the message.
  EnergyGuard(const Energies& initial, const BlowUpContext& context, double growth_limit = 10.0)
      : initial_(initial.total()), scale_(magnitude(initial)), context_(context), growth_limit_(growth_limit) {}
  /// A guard for a scene of unknown content (every cause may be named).
  EnergyGuard(const Energies& initial, double dt, double stability_limit, double growth_limit = 10.0)
      : EnergyGuard(initial, BlowUpContext{dt, stability_limit}, growth_limit) {}

  /// Adds `work` [energy] to the bound W(t) on the work driving forces have done.
  void add_driving_work(double work) { driving_work_ += work; }
  double driving_work() const { return driving_work_; }

  void check(long step, double time, const Energies& e) const {
    const double growth = e.total() - initial_;
    const bool runaway = growth > growth_limit_ * (scale_ + driving_work_) && growth > 1e-6 * magnitude(e);
    if (!runaway && std::isfinite(e.total())) return;
    std::ostringstream msg;
    msg << "runaway energy at step " << step << " (t = " << time << "): total energy " << e.total() << " against "
        << initial_ << " at the start";
    if (driving_work_ > 0.0) msg << " plus at most " << driving_work_ << " done by the driving force";
    msg << "; likely cause: " << blow_up_cause(context_);
    throw SimulationError(step, time, -1, msg.str());
  }

 private:
  static double magnitude(const Energies& e) { return std::abs(e.kinetic) + std::abs(e.potential) + std::abs(e.spring); }

  double initial_;
  double scale_;
  BlowUpContext context_;
  double growth_limit_;
  double driving_work_ = 0.0;
};

}  // namespace springs
