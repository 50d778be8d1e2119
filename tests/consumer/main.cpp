// Steps the ex2 spring for one period with the installed headers and checks it came back.
#include <springs/springs.hpp>

#include <cmath>
#include <cstdio>

int main() {
  auto model = springs::scenes::make_two_body({});
  springs::LeapFrog integrator;
  springs::RunSettings settings;
  settings.dt = 1e-3;
  settings.steps = std::lround(springs::scenes::two_body_period({}) / settings.dt);
  springs::run(model, integrator, settings, [](long, double) { return true; });
  const double x2 = model.system.x(1, 0);
  std::printf("springs %s: x2 after one period = %g (start 1.8)\n", springs::version, x2);
  return std::abs(x2 - 1.8) < 1e-3 ? 0 : 1;
}
