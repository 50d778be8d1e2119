#pragma once
/// \file simulation_error.hpp
/// SimulationError, the exception of a run that cannot go on, and the likely cause of a blow-up.

#include <springs/types.hpp>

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

/// The likely cause of a blow-up at time step dt, for messages.
inline std::string blow_up_cause(double dt, double stability_limit) {
  std::ostringstream msg;
  if (stability_limit > 0.0 && dt > stability_limit) {
    msg << "dt = " << dt << " is above the estimated stability limit " << stability_limit
        << "; use a smaller --dt (or --dt auto)";
  } else if (stability_limit > 0.0) {
    msg << "dt = " << dt << " is below the estimated stability limit " << stability_limit
        << ", so look for a spring of zero length, a collision pushing particles too far, or a force "
           "that grows without bound";
  } else {
    msg << "most often dt is above the stability limit; try a smaller --dt";
  }
  return msg.str();
}

}  // namespace springs
