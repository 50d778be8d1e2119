// The fused leap-frog step (SpringForce::fused_leapfrog_step, chosen by LeapFrog::step for
// springs + gravity without colliders) against the same step taken pass by pass (kick, drift,
// f = 0, springs, gravity): the same arithmetic in the same order, so the same bits, on 2D and 3D
// lattices with uniform and non-uniform springs, fixed particles, and 1, 2 or 3 threads.
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>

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

/// `steps` leap-frog steps pass by pass: the unfused order of LeapFrog::step.
template <class M>
void passes(M& m, double dt, int steps) {
  auto& s = m.system;
  for (int n = 0; n < steps; ++n) {
    s.v.noalias() += dt * (s.inverse_mass.asDiagonal() * s.f);
    s.x.noalias() += dt * s.v;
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
