#pragma once
/// \file simulation_error.hpp
/// SimulationError, the exception of a run that cannot go on, and the likely cause of a blow-up.

#include <springs/types.hpp>

#include <cmath>
#include <limits>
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

/// What the likely cause of a blow-up is told from: the step, the integrator's stability limit
/// for the scene, and what the scene has (a cause is named only where the scene has it).
struct BlowUpContext {
  double dt = 0.0;  ///< the step integrated with [time]
  /// The integrator's estimated largest stable dt for the scene [time] (stable_time_step): 0 =
  /// unstable at every dt, infinity = stable at every dt, NaN = not estimated.
  double stability_limit = std::numeric_limits<double>::quiet_NaN();
  bool springs = true;    ///< the scene has springs
  bool colliders = true;  ///< the scene has colliders
};

/// The likely cause of a blow-up, for messages: a step at or above the limit; an integrator
/// unstable at every step; or, with the step below the limit (estimated for small motions about
/// the start), the scene's own ways of blowing up.
inline std::string blow_up_cause(const BlowUpContext& c) {
  std::ostringstream msg;
  if (std::isnan(c.stability_limit)) {
    msg << "no stability limit was estimated for this run; most often dt = " << c.dt
        << " is too large: try a smaller --dt";
    return msg.str();
  }
  if (c.stability_limit == 0.0) {
    msg << "the integrator is unstable at every dt for this scene (estimated stability limit 0): choose another "
           "--integrator";
    return msg.str();
  }
  if (!(c.dt < c.stability_limit)) {
    msg << "dt = " << c.dt << " is " << (c.dt > c.stability_limit ? "above" : "at") << " the estimated stability limit "
        << c.stability_limit << "; use a smaller --dt (or --dt auto)";
    return msg.str();
  }
  if (std::isinf(c.stability_limit)) {
    msg << "the integrator is stable at every dt for this scene";
  } else {
    msg << "dt = " << c.dt << " is below the estimated stability limit " << c.stability_limit;
  }
  msg << " (estimated for small motions about the start), so look for ";
  if (c.springs) msg << "a spring shrunk to zero length, ";
  if (c.colliders) msg << "a collision pushing particles too far, ";
  msg << (c.springs || c.colliders ? "or " : "") << "a force that grows without bound, or try a smaller --dt";
  return msg.str();
}

}  // namespace springs
