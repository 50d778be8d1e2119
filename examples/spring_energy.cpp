// Exercise 2's spring stepped by leap-frog: the energy stays within the method's closed-form bound.
#include <springs/springs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

int main() {
  const springs::scenes::TwoBodyDefinition spring;  // m = 1, ks = 10, L = 1, released at rest 1.8 apart
  auto model = springs::scenes::make_two_body(spring);
  springs::LeapFrog integrator;
  springs::RunSettings settings;
  settings.dt = 1e-3;
  settings.steps = 10000;  // t = 10, seven periods
  const double e0 = model.energies(model.system.v).total();
  double worst = 0.0;  // largest |E - E0| / E0 seen
  springs::run_synchronized(model, integrator, settings, [&](long, double, const springs::Matrix2& v) {
    worst = std::max(worst, std::abs(model.energies(v).total() - e0) / e0);  // v at the instant of x
    return true;
  });
  // For a linear spring leap-frog keeps v^2 + omega^2 r^2 (1 - (omega dt)^2 / 4) constant, so a
  // spring released at rest loses at most (omega dt)^2 / 4 of its energy, and gets it back.
  const double bound = std::pow(springs::scenes::two_body_omega(spring) * settings.dt, 2) / 4;
  std::printf("springs %s: largest relative energy change %.6g, bound %.6g\n", springs::version, worst, bound);
  return worst <= bound * (1 + 1e-6) ? 0 : 1;
}
