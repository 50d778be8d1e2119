#pragma once
/// \file random_force.hpp
/// The random force of exercise 1:  F = amplitude * (offset - rand(NP, Dim)).

#include <springs/energies.hpp>
#include <springs/particle_system.hpp>
#include <springs/random.hpp>

#include <algorithm>
#include <cmath>

namespace springs {

/// Which numbers `rand` stands for in F = 0.5*(0.5 - rand(NP,2)) - 0.1*V (section 3.1).
enum class RandomDistribution {
  uniform,  ///< MATLAB's rand: U(0,1). With offset 0.5 the force has zero mean, sd amplitude/sqrt(12).
  normal,   ///< the text's "Gaussian": N(0,1). With offset 0.5 the force has mean amplitude*offset.
};

/// f_i += amplitude * (offset - xi_i), a fresh random xi per particle and component each call.
/// Deterministic for a given seed (see Random). No energy term.
struct RandomForce {
  double amplitude = 0.5;  ///< force scale [force]
  double offset = 0.5;     ///< subtracted from each random number [1]
  RandomDistribution distribution = RandomDistribution::uniform;
  Random random{1};

  template <int Dim>
  void accumulate(const ParticleSystem<Dim>&, Matrix<Dim>& f) {
    for (Index i = 0; i < f.rows(); ++i) {
      for (int d = 0; d < Dim; ++d) {
        const double xi = distribution == RandomDistribution::uniform ? random.uniform() : random.normal();
        f(i, d) += amplitude * (offset - xi);
      }
    }
  }

  template <int Dim>
  void add_energy(const ParticleSystem<Dim>&, Energies&) const {}

  /// The largest |amplitude (offset - xi)| of one component [force]: uniform xi in [0, 1) gives
  /// amplitude max(|offset|, |offset - 1|); a normal xi is unbounded, and 8 standard deviations
  /// (exceeded with probability 1e-15 per draw) stand for its range. The energy guard's bound.
  double driving_force_bound() const {
    const double reach = distribution == RandomDistribution::uniform
                             ? std::max(std::abs(offset), std::abs(offset - 1.0))
                             : std::abs(offset) + 8.0;
    return std::abs(amplitude) * reach;
  }
};

}  // namespace springs
