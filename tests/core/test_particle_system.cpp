// ParticleSystem: masses, fixed particles, centre of mass, momenta in 2D and 3D.
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/interrupt.hpp>
#include <springs/model.hpp>
#include <springs/particle_system.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <csignal>

using namespace springs;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

TEST_CASE("Centre of mass, momentum and angular momentum of two particles in 2D", "[particle_system]") {
  ParticleSystem2 s(2, 1.0);
  s.set_mass(1, 3.0);
  s.x << 0, 0, 4, 0;
  s.v << 0, -3, 0, 1;
  CHECK(s.total_mass() == 4.0);
  CHECK(s.centre_of_mass().isApprox(Vector2(3, 0)));
  CHECK(s.linear_momentum().isApprox(Vector2(0, 0)));
  // About the centre of mass (3, 0): 1 * (-3 * -3) + 3 * (1 * 1) = 12.
  CHECK_THAT(s.angular_momentum(), WithinAbs(12.0, 1e-12));
}

TEST_CASE("Angular momentum in 3D is a vector about the centre of mass", "[particle_system]") {
  ParticleSystem3 s(2, 2.0);
  s.x << 1, 0, 0, -1, 0, 0;
  s.v << 0, 0, 1, 0, 0, -1;
  // Each: m r x v = 2 * (1,0,0) x (0,0,1) = 2 * (0,-1,0).
  CHECK(s.angular_momentum().isApprox(Vector3(0, -4, 0)));
}

TEST_CASE("Fixed particles feel forces but do not move", "[particle_system]") {
  Model<2, ForceSet<Gravity>> model;
  model.system.resize(2, 1.0);
  model.system.set_fixed(0);
  CHECK(model.system.is_fixed(0));
  CHECK_FALSE(model.system.is_fixed(1));
  LeapFrog integrator;
  integrator.start(model, 0.1);
  for (int i = 0; i < 10; ++i) integrator.step(model, 0.1);
  CHECK(model.system.x.row(0).isZero());
  CHECK(model.system.x(1, 1) < -0.4);
  model.system.set_fixed(0, false);
  CHECK(model.system.inverse_mass[0] == 1.0);
}

TEST_CASE("Invalid masses are rejected with the particle and the value", "[particle_system][validation]") {
  ParticleSystem2 s(3);
  CHECK_THROWS_WITH(s.set_mass(2, 0.0), Contains("mass of particle 2 must be positive"));
  CHECK_THROWS_WITH(s.set_mass(1, -1.0), Contains("particle 1"));
  CHECK_THROWS_WITH(ParticleSystem2(2, -1.0), Contains("particle mass must be positive"));
}

TEST_CASE("Ctrl-C (SIGINT) ends the run after the current step, observed", "[simulation][interrupt]") {
  install_interrupt_handler();
  Model<2, ForceSet<Gravity>> model;
  model.system.resize(1);
  LeapFrog integrator;
  RunSettings rs;
  rs.steps = 1000;
  rs.sample_every = 100;
  long last = -1;
  const auto result = run(model, integrator, rs, [&](long n, double) {
    last = n;
    return true;
  });
  CHECK(result.status == RunStatus::completed);
  const auto interrupted = run(model, integrator, rs, [&](long n, double) {
    if (n == 0) std::raise(SIGINT);
    last = n;
    return true;
  });
  springs::detail::interrupt_flag() = 0;
  CHECK(interrupted.status == RunStatus::interrupted);
  CHECK(interrupted.steps == 1);
  CHECK(last == 1);  // the last state was handed to the observer before stopping
}
