// Stability on hard cases: a stiff lattice (ks = 1e4), the ex4 part b damped object and a long
// chain. Leap-frog is bounded just below the predicted limit and blows up just above it, the
// blow-up is reported as SimulationError (never written out as numbers); backward Euler runs
// the stiff damped lattice at ten times the explicit limit.
#include <springs/energy_guard.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::Contains;

namespace {

using SpringModel = Model<2, ForceSet<SpringForce>>;

/// A free Nc x Nr lattice (figure 6) of unit masses at rest length, with small deterministic
/// velocities in every direction so that every mode, the stiffest included, is excited.
SpringModel stiff_lattice(long cols, long rows, double ks, double kd) {
  scenes::LatticeDefinition<2> d;
  d.counts = {cols, rows};
  d.ks = ks;
  d.kd = kd;
  const auto lattice = scenes::make_lattice(d);
  SpringModel m;
  m.system.resize(lattice.positions.rows(), 1.0);
  m.system.x = lattice.positions;
  for (Index i = 0; i < m.system.size(); ++i) {
    for (int k = 0; k < 2; ++k) m.system.v(i, k) = 1e-2 * std::sin(1.0 + 12.9898 * static_cast<double>(i) + 78.233 * k);
  }
  m.forces.get<SpringForce>().springs = SpringList::build(m.system.size(), lattice.springs);
  return m;
}

/// A chain of n free unit masses at rest length between two fixed ends, excited the same way.
SpringModel chain(int n, double ks) {
  SpringModel m;
  m.system.resize(n + 2, 1.0);
  std::vector<Spring> springs;
  for (int i = 0; i < n + 2; ++i) {
    m.system.x(i, 0) = i;
    m.system.v(i, 0) = 1e-2 * std::sin(1.0 + 12.9898 * i);
  }
  for (int i = 0; i + 1 < n + 2; ++i) springs.push_back(Spring{i, i + 1, 1.0, ks, 0.0});
  m.system.set_fixed(0);
  m.system.set_fixed(n + 1);
  m.forces.get<SpringForce>().springs = SpringList::build(n + 2, springs);
  return m;
}

/// The ex4 part b object (m = 1, g = 10, ks = 1000, kd = 50, L = 1, R = 0.75 L, v0 = 10) on its
/// surface, with the same small velocity pattern on top of v0.
scenes::SlidingObjectModel ex4b_object() {
  scenes::SlidingObjectDefinition d;
  d.mass = 1.0;
  d.g = 10.0;
  d.ks = 1000.0;
  d.kd = 50.0;
  d.spacing = 1.0;
  d.surface.radius = 0.75;
  d.v0 = 10.0;
  auto m = scenes::make_sliding_object(d);
  for (Index i = 0; i < m.system.size(); ++i) {
    for (int k = 0; k < 2; ++k) m.system.v(i, k) += 1e-2 * std::sin(1.0 + 12.9898 * static_cast<double>(i) + 78.233 * k);
  }
  return m;
}

/// Runs `steps` steps of dt with integrator I, checking the energy at every step: EnergyGuard
/// throws SimulationError once it has grown by 10 times the initial energy scale, long before
/// anything overflows (the tests trap FE_OVERFLOW).
template <class I, class M>
void run_guarded(M model, double dt, long steps, double limit) {
  I integrator;
  RunSettings rs;
  rs.dt = dt;
  rs.steps = steps;
  rs.stability_limit = limit;
  const EnergyGuard guard(model.energies(model.system.v), dt, limit);
  run_synchronized(model, integrator, rs, [&](long n, double t, const Matrix2& v) {
    guard.check(n, t, model.energies(v));
    return true;
  });
}

/// Leap-frog at 0.95 and 1.05 times its predicted limit: bounded below, a reported blow-up above.
template <class M>
void check_limit_brackets(const M& model, long steps) {
  const auto est = estimate_stability(model.system, model.forces.template get<SpringForce>().springs);
  const double limit = stable_time_step(IntegratorKind::leapfrog, est);
  INFO("omega_max = " << est.omega_max << ", damping rate " << est.damping_rate << ", leap-frog limit " << limit);
  CHECK_NOTHROW(run_guarded<LeapFrog>(model, 0.95 * limit, steps, limit));
  CHECK_THROWS_MATCHES(run_guarded<LeapFrog>(model, 1.05 * limit, steps, limit), SimulationError,
                       Catch::Matchers::Predicate<SimulationError>([](const SimulationError& e) {
                         return e.step() > 0 && std::string(e.what()).find("above the estimated stability limit") !=
                                                    std::string::npos;
                       }, "a runaway-energy report naming the stability limit"));
}

}  // namespace

// Each case: the linear analysis holds for small motions about rest (the geometric stiffness
// vanishes at rest length), so the stiffest mode's amplification is |z| <= 1 at 0.95 of the
// limit and |z| > 1 at 1.05 of it. Above, round-off and the initial excitation grow by a
// factor of 1.1 to 1.9 per step (the damped ex4 mode being the slowest), which passes the
// guard's factor of 10 in energy within a few hundred steps. The power iteration's estimate is
// within 1e-4 of omega_max for these sizes, far inside the 5 % margins.
TEST_CASE("Hard case, stiff lattice ks = 1e4: leap-frog bounded at 0.95x the predicted limit, blows up at 1.05x",
          "[stability][hard]") {
  check_limit_brackets(stiff_lattice(10, 10, 1e4, 0.0), 2000);
}

TEST_CASE("Hard case, ex4 part b damped object: leap-frog bounded at 0.95x the predicted limit, blows up at 1.05x",
          "[stability][hard]") {
  // The stiffest mode is overdamped (c = 359/time > 2 omega = 169/time), so the limit is set by
  // the damping; the surface's reflections do not change it. 1000 steps = 5 time units: the
  // object crosses the 16 circles and leaves them.
  check_limit_brackets(ex4b_object(), 1000);
}

TEST_CASE("Hard case, chain of 300 particles: leap-frog bounded at 0.95x the predicted limit, blows up at 1.05x",
          "[stability][hard]") {
  check_limit_brackets(chain(300, 100.0), 2000);
}

TEST_CASE("Backward Euler is stable at 10x the explicit limit on a stiff damped lattice", "[stability][implicit]") {
  const auto model = stiff_lattice(10, 10, 1e4, 10.0);
  const auto est = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
  const double limit = stable_time_step(IntegratorKind::leapfrog, est);
  const double dt = 10.0 * limit;
  // Leap-frog, RK4 and Verlet all blow up there (reported) ...
  CHECK_THROWS_AS(run_guarded<LeapFrog>(model, dt, 200, limit), SimulationError);
  CHECK_THROWS_AS(run_guarded<RungeKutta4>(model, dt, 200, limit), SimulationError);
  // ... backward Euler does not: each of its steps dissipates energy (for the linearised
  // system E^{n+1} <= E^n since K and C are positive semi-definite), so the energy stays below
  // its start and ends far below it, the stiff modes damped out.
  auto m = model;
  BackwardEuler integrator;
  RunSettings rs;
  rs.dt = dt;
  rs.steps = 200;
  rs.sample_every = 10;
  const double e0 = m.energies(m.system.v).total();
  double worst = 0.0;
  run_synchronized(m, integrator, rs, [&](long, double, const Matrix2& v) {
    worst = std::max(worst, m.energies(v).total() / e0);
    return true;
  });
  CHECK(worst <= 1.0 + 1e-12);
  CHECK(m.energies(m.system.v).total() < 0.1 * e0);
  // Newton converges in at most 3 steps per time step (the Jacobian is exact but for the
  // damping's turning direction and the compressed springs' geometric stiffness, both small
  // for these small motions). CG needs at most
  // sqrt(kappa) ln(2/tol)/2 iterations, kappa = 1 + (dt omega_max)^2 / 4 ... 1 + (dt omega_max)^2
  // = 310 and tol = 1e-8: 166 per Newton step (the clustered spectrum makes it ~70).
  CHECK(integrator.newton_iterations <= 3 * rs.steps);
  CHECK(integrator.cg_iterations < 166 * integrator.newton_iterations);
}
