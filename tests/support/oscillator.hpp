#pragma once
// The harmonic oscillator shared by the integrator tests: its closed form, its model, and the
// runs that measure global error and energy.
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>
#include <springs/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace springs::testing {

/// One spring (ks, kd, rest length L) from a fixed particle at the origin to a free particle of
/// mass m released at rest at x = L + A. Along the axis the force is exactly linear:
///   u'' + 2 gamma u' + omega^2 u = 0,  u = x - L,  omega^2 = ks/m,  2 gamma = kd/m,
///   u(t) = A e^{-gamma t} (cos(w t) + (gamma/w) sin(w t)),  w = sqrt(omega^2 - gamma^2);
/// undamped, x(t) = L + A cos(omega t) with energy ks A^2 / 2.
struct Oscillator {
  double ks = 4.0, kd = 0.0, m = 1.0, L = 1.0, A = 0.3;
  double omega() const { return std::sqrt(ks / m); }
  double damping_rate() const { return kd / m; }
  double energy() const { return 0.5 * ks * A * A; }
  double x(double t) const {
    const double g = 0.5 * kd / m, w = std::sqrt(omega() * omega() - g * g);
    return L + A * std::exp(-g * t) * (std::cos(w * t) + g / w * std::sin(w * t));
  }

  template <int Dim = 2>
  Model<Dim, ForceSet<SpringForce>> model() const {
    Model<Dim, ForceSet<SpringForce>> s;
    s.system.resize(2, m);
    s.system.set_fixed(0);
    s.system.x(1, 0) = L + A;
    s.forces.template get<SpringForce>().springs = SpringList::build(2, {Spring{0, 1, L, ks, kd}});
    return s;
  }
};

/// Runs `steps` steps and returns the total energy at every `every`-th step (synchronised velocity).
template <class I, class M>
std::vector<double> energy_series(M& model, I integrator, double dt, long steps, long every) {
  std::vector<double> e;
  RunSettings rs;
  rs.dt = dt;
  rs.steps = steps;
  rs.sample_every = every;
  run_synchronized(model, integrator, rs, [&](long, double, const auto& v) {
    e.push_back(model.energies(v).total());
    return true;
  });
  return e;
}

/// The same for a fresh 2D oscillator.
template <class I>
std::vector<double> energy_series(const Oscillator& osc, double dt, long steps, long every) {
  auto model = osc.model();
  return energy_series(model, I{}, dt, steps, every);
}

/// |x_1(T) - exact| after integrating the oscillator to time T with dt.
template <class I>
double global_error(const Oscillator& osc, double dt, double T = 10.0) {
  auto model = osc.model();
  I integrator;
  RunSettings rs;
  rs.dt = dt;
  rs.steps = std::lround(T / dt);
  rs.sample_every = rs.steps;
  run(model, integrator, rs, [](long, double) { return true; });
  return std::abs(model.system.x(1, 0) - osc.x(T));
}

/// Error ratio e(dt)/e(dt/2), which tends to 2^order.
template <class I>
double error_ratio(const Oscillator& osc, double dt) {
  return global_error<I>(osc, dt) / global_error<I>(osc, 0.5 * dt);
}

/// Runs the oscillator (L = 1000 so that it never reaches |r| = 0, where the axis would flip)
/// for `steps` steps of dt; returns the largest |x - L| / A, stopping once it passes 1e3.
template <class I>
double peak_amplitude(Oscillator osc, double dt, long steps) {
  osc.L = 1000.0;
  auto model = osc.model();
  I integrator;
  integrator.start(model, dt);
  double peak = 1.0;
  for (long n = 0; n < steps && peak < 1e3; ++n) {
    integrator.step(model, dt);
    peak = std::max(peak, std::abs(model.system.x(1, 0) - osc.L) / osc.A);
  }
  return peak;
}

}  // namespace springs::testing
