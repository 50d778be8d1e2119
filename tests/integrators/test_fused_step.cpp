// The fused leap-frog step (detail::fused_leapfrog_step, chosen by LeapFrog::step for
// springs + gravity without colliders or with per-particle ones) against the same step taken pass
// by pass (kick, drift, contacts, f = 0, springs, gravity): the same arithmetic in the same order,
// so the same bits, on 2D and 3D lattices with uniform and non-uniform springs, fixed particles,
// and 1, 2 or 3 threads, and on the sliding objects of exercises 3, 4 and bonus 1 on their floors.
#include <springs/colliders/marble_contact.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace springs;

namespace {

template <int Dim>
using GravityLattice = Model<Dim, ForceSet<SpringForce, Gravity>>;
template <int Dim>
using SpringsOnly = Model<Dim, ForceSet<SpringForce>>;

static_assert(detail::FusedLeapFrog<GravityLattice<2>>::applies && detail::FusedLeapFrog<SpringsOnly<3>>::applies);
static_assert(!detail::FusedLeapFrog<Model<2, ForceSet<Gravity, SpringForce>>>::applies,
              "gravity first sums f in another order: not fused");

/// A lattice of `counts` moved by up to 0.1 L, with random velocities and masses; `mixed`
/// varies ks per spring (the non-uniform diagonals); particle 0 and the last one are fixed.
template <class M, int Dim>
M lattice_model(const std::array<long, Dim>& counts, bool mixed, std::uint64_t seed) {
  scenes::LatticeDefinition<Dim> d;
  d.counts = counts;
  d.ks = 100.0;
  d.kd = 0.5;
  auto lattice = scenes::make_lattice(d);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (mixed) {
    for (auto& sp : lattice.springs) sp.ks *= 1.0 + 0.5 * u(gen);
  }
  M m;
  m.system.resize(lattice.positions.rows(), 1.0);
  for (Index i = 0; i < m.system.size(); ++i) {
    m.system.set_mass(i, 1.0 + 0.5 * u(gen));
    for (int k = 0; k < Dim; ++k) {
      m.system.x(i, k) = lattice.positions(i, k) + 0.1 * u(gen);
      m.system.v(i, k) = u(gen);
    }
  }
  m.system.set_fixed(0);
  m.system.set_fixed(m.system.size() - 1);
  m.forces.template get<SpringForce>().springs = SpringList::build(m.system.size(), lattice.springs);
  return m;
}

/// `steps` leap-frog steps pass by pass: kick, drift, the colliders' contacts over all particles
/// (nothing without colliders), forces: the unfused order of LeapFrog::step.
template <class M>
void passes(M& m, double dt, int steps) {
  auto& s = m.system;
  for (int n = 0; n < steps; ++n) {
    s.v.noalias() += dt * (s.inverse_mass.asDiagonal() * s.f);
    s.x.noalias() += dt * s.v;
    m.colliders.apply(s, dt);
    m.compute_forces();
  }
}

/// The fused steps equal the passes bit for bit, and the thread count changes no bit either.
template <class M, int Dim>
void check_fused(const std::array<long, Dim>& counts, bool mixed) {
  const double dt = 1e-3;
  const int steps = 20;
  M reference = lattice_model<M, Dim>(counts, mixed, 3);
  LeapFrog leapfrog;
  leapfrog.start(reference, dt);
  const M start = reference;
  passes(reference, dt, steps);
  for (int threads : {1, 2, 3}) {
    INFO("threads = " << threads);
    M fused = start;
    auto& force = fused.forces.template get<SpringForce>();
    force.threads = threads;
    force.springs_per_thread = 0;
    REQUIRE(detail::FusedLeapFrog<M>::step(fused, dt));  // the fused path, not the passes
    for (int n = 1; n < steps; ++n) leapfrog.step(fused, dt);
    CHECK((fused.system.x.array() == reference.system.x.array()).all());
    CHECK((fused.system.v.array() == reference.system.v.array()).all());
    CHECK((fused.system.f.array() == reference.system.f.array()).all());
  }
}

}  // namespace

TEST_CASE("fused leap-frog step equals the pass-by-pass step on 2D lattices", "[fused_step]") {
  for (auto counts : {std::array<long, 2>{8, 4}, std::array<long, 2>{40, 30}}) {
    for (bool mixed : {false, true}) {
      INFO("lattice " << counts[0] << " x " << counts[1] << (mixed ? ", mixed ks" : ""));
      check_fused<GravityLattice<2>, 2>(counts, mixed);
      check_fused<SpringsOnly<2>, 2>(counts, mixed);
    }
  }
}

TEST_CASE("fused leap-frog step equals the pass-by-pass step on 3D lattices", "[fused_step]") {
  for (auto counts : {std::array<long, 3>{2, 3, 4}, std::array<long, 3>{8, 7, 12}}) {
    for (bool mixed : {false, true}) {
      INFO("lattice " << counts[0] << " x " << counts[1] << " x " << counts[2] << (mixed ? ", mixed ks" : ""));
      check_fused<GravityLattice<3>, 3>(counts, mixed);
      check_fused<SpringsOnly<3>, 3>(counts, mixed);
    }
  }
}

namespace {

/// A sliding object thrown down onto its floor (vy0 < 0, so it is in contact within a few
/// steps) steps fused and pass by pass: the same x, v, f, contact count and impulse, bit for bit.
/// On two threads the fused step declines (the contacts would run out of order) and LeapFrog
/// takes the passes: the same bits too.
template <int Dim, class Floor>
void check_fused_slide(const scenes::SlidingObjectDefinition& d) {
  using M = scenes::SlidingModel<Dim, Floor>;
  const double dt = 2e-3;
  const int steps = 300;
  M reference = scenes::make_sliding_object<Dim, Floor>(d);
  LeapFrog leapfrog;
  leapfrog.start(reference, dt);
  const M start = reference;
  passes(reference, dt, steps);
  const Floor& floor = reference.colliders.template get<Floor>();
  REQUIRE(floor.contacts > 10);  // the floor did act: the test compares contacts, not free flight
  for (int threads : {1, 2}) {
    INFO("threads = " << threads);
    M fused = start;
    auto& force = fused.forces.template get<SpringForce>();
    force.threads = threads;
    force.springs_per_thread = 0;
    CHECK(detail::FusedLeapFrog<M>::step(fused, dt) == (threads == 1));  // fused on one thread only
    if (threads > 1) passes(fused, dt, 1);
    for (int n = 1; n < steps; ++n) leapfrog.step(fused, dt);
    CHECK((fused.system.x.array() == reference.system.x.array()).all());
    CHECK((fused.system.v.array() == reference.system.v.array()).all());
    CHECK((fused.system.f.array() == reference.system.f.array()).all());
    const Floor& fused_floor = fused.colliders.template get<Floor>();
    CHECK(fused_floor.contacts == floor.contacts);
    CHECK((fused_floor.impulse.array() == floor.impulse.array()).all());
  }
}

}  // namespace

static_assert(detail::FusedLeapFrog<scenes::SlidingModel<2, CircleSurface>>::applies &&
              detail::FusedLeapFrog<scenes::SlidingModel<3, SphereFloor>>::applies &&
              detail::FusedLeapFrog<scenes::SlidingModel<3, CircleSurface>>::applies);
static_assert(!detail::FusedLeapFrog<Model<2, ForceSet<SpringForce, Gravity>, ColliderSet<MarbleContact>>>::applies,
              "a marble moves several particles at once: no per-particle contact, not fused");

TEST_CASE("fused leap-frog step with a floor equals kick, drift, contacts, forces", "[fused_step]") {
  scenes::SlidingObjectDefinition d;  // exercise 3: 8 x 4 object, 16 circles
  d.v0 = 7.0;
  d.vy0 = -2.0;
  d.kd = 0.5;
  // A per-particle contact rule, the exercise's mirror: the split-step rule (the definitions'
  // default) takes a step of its own, split at the contacts (tests/colliders/test_contact_rules.cpp).
  d.surface.contact = ContactRule::mirror;
  SECTION("2D, circles") { check_fused_slide<2, CircleSurface>(d); }
  d.layers = 4;  // the ex4 / bonus 1 object, 8 x 4 x 4
  SECTION("3D, spheres") { check_fused_slide<3, SphereFloor>(d); }
  SECTION("3D, cylinders") { check_fused_slide<3, CircleSurface>(d); }
}
