// The step loop: sampling, stopping, and stopping on a non-finite state with a precise message.
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/model.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <limits>

using namespace springs;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("The observer runs at step 0, every K steps and after the last step", "[simulation]") {
  Model<2, ForceSet<Gravity>> model;
  model.system.resize(1);
  LeapFrog integrator;
  RunSettings rs;
  rs.dt = 0.1;
  rs.steps = 10;
  rs.sample_every = 3;
  std::vector<long> seen;
  const auto result = run(model, integrator, rs, [&](long n, double t) {
    CHECK_THAT(t, WithinAbs(n * 0.1, 1e-12));
    seen.push_back(n);
    return true;
  });
  CHECK(seen == std::vector<long>{0, 3, 6, 9, 10});
  CHECK(result.status == RunStatus::completed);
  CHECK(result.steps == 10);
}

TEST_CASE("An observer returning false stops the run", "[simulation]") {
  Model<2, ForceSet<Gravity>> model;
  model.system.resize(1);
  LeapFrog integrator;
  RunSettings rs;
  rs.steps = 100;
  const auto result = run(model, integrator, rs, [&](long n, double) { return n < 40; });
  CHECK(result.status == RunStatus::stopped);
  CHECK(result.steps == 40);
}

TEST_CASE("Free fall under gravity: leap-frog is exact for constant force, energy m g h is converted",
          "[simulation][gravity]") {
  Model<2, ForceSet<Gravity>> model;
  model.forces.get<Gravity>().g = 9.81;
  model.system.resize(1, 2.0);
  model.system.x(0, 1) = 10.0;
  LeapFrog integrator;
  RunSettings rs;
  rs.dt = 0.01;
  rs.steps = 100;
  double e0 = 0.0, e1 = 0.0;
  run_synchronized(model, integrator, rs, [&](long n, double, const Matrix2& v) {
    (n == 0 ? e0 : e1) = model.energies(v).total();
    return true;
  });
  // y = 10 - g t^2/2 exactly (leap-frog integrates constant accelerations without error).
  CHECK_THAT(model.system.x(0, 1), WithinRel(10.0 - 0.5 * 9.81 * 1.0, 1e-12));
  CHECK_THAT(e1, WithinRel(e0, 1e-12));
  CHECK_THAT(e0, WithinRel(2.0 * 9.81 * 10.0, 1e-12));
}

TEST_CASE("Linear drag decays velocity as (1 - c dt/m)^n per leap-frog kick", "[simulation][drag]") {
  Model<2, ForceSet<LinearDrag>> model;
  model.forces.get<LinearDrag>().coefficient = 0.5;
  model.system.resize(1, 2.0);
  model.system.v(0, 0) = 3.0;
  LeapFrog integrator;
  integrator.start(model, 0.01);
  // The first kick uses F_0 = -c v_0 (start-up); from then on F_n = -c v_{n-1/2}, so
  // v_{n+1/2} = (1 - c dt/m) v_{n-1/2} exactly.
  integrator.step(model, 0.01);
  const double v_half = model.system.v(0, 0);
  for (int n = 0; n < 100; ++n) integrator.step(model, 0.01);
  CHECK_THAT(model.system.v(0, 0), WithinRel(v_half * std::pow(1.0 - 0.5 * 0.01 / 2.0, 100), 1e-12));
}

namespace {
/// A force that turns non-finite at a given step, to check the loop stops there.
struct PoisonAt {
  long at = 5;
  long calls = 0;
  template <int Dim>
  void accumulate(const ParticleSystem<Dim>&, Matrix<Dim>& f) {
    if (calls++ == at) f(1, 0) = std::numeric_limits<double>::infinity();
  }
  template <int Dim>
  void add_energy(const ParticleSystem<Dim>&, Energies&) const {}
};
}  // namespace

TEST_CASE("A non-finite state stops the run with the step, the time and the particle", "[simulation][blow_up]") {
  Model<2, ForceSet<PoisonAt>> model;
  model.system.resize(3);
  LeapFrog integrator;
  RunSettings rs;
  rs.dt = 0.5;
  rs.steps = 20;
  rs.stability_limit = 0.25;
  long last_observed = -1;
  try {
    run(model, integrator, rs, [&](long n, double) {
      last_observed = n;
      return true;
    });
    FAIL("the run should have stopped");
  } catch (const SimulationError& e) {
    // Call 0 is the start-up force, call k ends step k: the force of call 5 is infinite, and
    // step 6 kicks with it.
    CHECK(e.step() == 6);
    CHECK(e.time() == 3.0);
    CHECK(e.particle() == 1);
    CHECK_THAT(std::string(e.what()), Contains("non-finite state at step 6 (t = 3), particle 1") &&
                                          Contains("above the estimated stability limit 0.25"));
  }
  CHECK(last_observed == 5);  // everything before the blow-up was observed
}
