// The event-driven hard-sphere driver over many events: conservation, no overlaps, exact event
// order against a brute-force search, determinism.
#include <springs/analysis/hard_spheres.hpp>
#include <springs/event_driven/hard_sphere_gas.hpp>
#include <springs/scenes/gas_box.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace springs;
using namespace springs::event_driven;
using Catch::Matchers::WithinRel;

namespace {

/// N unit-mass spheres in a static cube of side 1, at packing fraction eta of the box their
/// centres reach (side 1 - 2r), placed and given velocities by the gas experiment's
/// initial_state (k T = m = 1 here: unit thermal speed).
template <int Dim>
HardSphereGas<Dim> gas_at(long n, double eta, std::uint64_t seed) {
  scenes::GasDefinition g;
  g.particles = n;
  g.mass = 1.0;
  g.temperature = 1.0 / analysis::boltzmann;
  // Solve n v_sphere(r) = eta (1 - 2r)^Dim by fixed-point iteration (contracting for these eta).
  g.radius = 0.0;
  for (int k = 0; k < 100; ++k) {
    g.radius = std::pow(eta * std::pow(1.0 - 2.0 * g.radius, Dim) / (static_cast<double>(n) * analysis::sphere_volume<Dim>(1.0)), 1.0 / Dim);
  }
  g.seed = seed;
  return HardSphereGas<Dim>(scenes::initial_state<Dim>(g, 1.0 - 2.0 * g.radius), g.radius,
                            Box<Dim>::cube(1.0));
}

template <int Dim>
double smallest_gap(const HardSphereGas<Dim>& gas) {
  Matrix<Dim> x;
  gas.positions(x);
  double gap = 1e300;
  for (Index i = 0; i < x.rows(); ++i) {
    for (Index j = 0; j < i; ++j) gap = std::min(gap, (x.row(i) - x.row(j)).norm() - 2.0 * gas.radius());
  }
  return gap;
}

/// The next pair or wall contact by looking at every pair and every wall (O(N^2)).
template <int Dim>
Event brute_force_next(const HardSphereGas<Dim>& gas) {
  Event best{never, EventKind::none, -1, -1};
  const double r = gas.radius();
  for (std::int32_t i = 0; i < gas.size(); ++i) {
    const Vector<Dim> x = gas.position(i), v = gas.velocity(i);
    for (int d = 0; d < Dim; ++d) {
      const double lo = plane_contact_time(x[d] - (gas.box().lower_at(d, gas.time()) + r), gas.box().lower_velocity[d] - v[d]);
      const double hi = plane_contact_time(gas.box().upper_at(d, gas.time()) - r - x[d], v[d] - gas.box().upper_velocity[d]);
      if (lo < best.time - gas.time()) best = Event{gas.time() + lo, EventKind::wall, i, 2 * d};
      if (hi < best.time - gas.time()) best = Event{gas.time() + hi, EventKind::wall, i, 2 * d + 1};
    }
    for (std::int32_t j = 0; j < i; ++j) {
      const double t = pair_contact_time<Dim>(x - gas.position(j), v - gas.velocity(j), 2.0 * r);
      if (gas.time() + t < best.time) best = Event{gas.time() + t, EventKind::pair, i, j};
    }
  }
  return best;
}

/// Processes the gas's next collision and requires it to be the one the brute force finds: same
/// kind, same particles (or particle and wall), same time.
template <int Dim>
void require_next_collision_as_brute_force(HardSphereGas<Dim>& gas) {
  gas.synchronize();
  const Event expected = brute_force_next(gas);
  const Event got = gas.next_collision();
  REQUIRE(got.kind == expected.kind);
  const bool same = got.kind == EventKind::wall
                        ? got.particle == expected.particle && got.other == expected.other
                        : std::minmax(got.particle, got.other) == std::minmax(expected.particle, expected.other);
  REQUIRE(same);
  // Both solve the same quadratic from positions that differ by round-off only (the driver's
  // are at each particle's own update time): times of order 10 agree to 1e-12.
  REQUIRE(std::abs(got.time - expected.time) < 1e-12 * std::max(1.0, expected.time));
}

}  // namespace

TEST_CASE("kinetic energy is conserved to 1e-12 over 1e5 collisions", "[gas]") {
  auto gas = gas_at<3>(100, 0.1, 3);
  const double e0 = gas.kinetic_energy();
  while (gas.tally().pair_collisions + gas.tally().wall_collisions < 100000) gas.next_collision();
  // Each collision rounds the velocities at a relative 1e-16; over 1e5 collisions the errors add
  // up like a random walk to about 3e-14, and to 1e-11 at worst if they all had the same sign.
  CHECK_THAT(gas.kinetic_energy(), WithinRel(e0, 1e-12));
  CHECK(gas.tally().pair_collisions > 50000);
}

TEST_CASE("no two spheres overlap by more than round-off over 1e6 events at packing fraction 0.3", "[gas]") {
  auto gas = gas_at<3>(64, 0.3, 5);
  const double sigma = 2.0 * gas.radius();
  double worst_contact = 0.0, worst_gap = 0.0;
  for (long k = 0; k < 1000000; ++k) {
    const Event e = gas.process_next();
    if (e.kind == EventKind::pair) {
      worst_contact = std::max(worst_contact, std::abs((gas.position(e.particle) - gas.position(e.other)).norm() - sigma));
    }
    if (k % 50000 == 0) worst_gap = std::min(worst_gap, smallest_gap(gas));
  }
  worst_gap = std::min(worst_gap, smallest_gap(gas));
  // Round-off: a position at time t is x_i + v_i (t - t_i), and t - t_i carries the rounding of
  // the absolute time t, eps t; so positions, and contact distances, are exact to about
  // eps (1 + t v_max) (eps = 2.2e-16, v_max about 4 thermal speeds). Allow 16 times that: a missed
  // collision would overlap by a fair part of sigma = 0.21.
  double v_max = 0.0;
  for (std::int32_t i = 0; i < gas.size(); ++i) v_max = std::max(v_max, gas.velocity(i).norm());
  const double round_off = 16.0 * std::numeric_limits<double>::epsilon() * (1.0 + gas.time() * v_max);
  INFO("worst contact error " << worst_contact << ", smallest gap " << worst_gap << ", round-off " << round_off);
  CHECK(worst_contact < round_off);
  CHECK(worst_gap > -round_off);
  CHECK(round_off < 1e-9 * sigma);
  CHECK(gas.tally().pair_collisions > 200000);
}

TEST_CASE("event order is exact: the driver's collisions match a brute-force all-pairs search", "[gas]") {
  auto run = [](auto gas) {
    long matched = 0;
    for (int k = 0; k < 3000; ++k) {
      require_next_collision_as_brute_force(gas);
      ++matched;
    }
    return matched;
  };
  // The driver re-sorts its storage every 8 N events, so these runs also check that renumbering
  // changes nothing: the brute force works with the original particle indices throughout.
  CHECK(run(gas_at<3>(8, 0.2, 7)) == 3000);
  CHECK(run(gas_at<2>(9, 0.3, 8)) == 3000);  // hard discs, same driver
}

TEST_CASE("event order stays exact when compression crowds the cells (overflow lists)", "[gas]") {
  // The cells are laid over the box at the start and stay, so a box shrinking to half its side
  // leaves the centres in 1/8 of the cells: 8 times as many per cell, most cells' extra members
  // in overflow lists. 40 spheres at packing 0.01 of the centre box in a cube closing at 0.04 per
  // wall (thermal speed 1) reach half the side at t = 0.25 / 0.04 = 6.25 (packing 0.08 then).
  auto start = gas_at<3>(40, 0.01, 31);
  HardSphereGas<3> gas(start.system(), start.radius(), Box<3>::shrinking_cube(1.0, 0.04));
  long matched = 0;
  std::int32_t crowded = 0;
  while (gas.time() < 6.0) {
    require_next_collision_as_brute_force(gas);
    ++matched;
    for (std::int32_t x = 0; x < gas.cells().cells_per_axis(0); ++x)
      for (std::int32_t y = 0; y < gas.cells().cells_per_axis(1); ++y)
        for (std::int32_t z = 0; z < gas.cells().cells_per_axis(2); ++z) crowded = std::max(crowded, gas.cells().occupancy({x, y, z}));
  }
  INFO("collisions matched " << matched << ", most centres in one cell " << crowded);
  CHECK(matched > 500);
  CHECK(crowded >= 3);  // cells held overflow lists (a cell holds one member in place)
  // Positions are of order 1 and each event rounds them by about 1e-16: 1e-12 allows 10^4 ulps.
  CHECK(smallest_gap(gas) > -1e-12);
}

TEST_CASE("the same seed gives the same trajectory, bit for bit; walls at u = 0 change nothing", "[gas]") {
  auto a = gas_at<3>(50, 0.05, 11), b = gas_at<3>(50, 0.05, 11);
  a.advance_to(20.0);
  b.advance_to(20.0);
  Matrix3 xa, xb;
  a.positions(xa);
  b.positions(xb);
  CHECK(xa == xb);
  CHECK(a.system().v == b.system().v);
  CHECK(a.tally().events() == b.tally().events());
  // A box whose walls "move" at 0 is the static box.
  auto c = gas_at<3>(50, 0.05, 11);
  HardSphereGas<3> moving(c.system(), c.radius(), Box<3>::shrinking_cube(1.0, 0.0));
  moving.advance_to(20.0);
  Matrix3 xm;
  moving.positions(xm);
  CHECK(xm == xa);
  for (double w : moving.tally().wall_work) CHECK(w == 0.0);
  // Another seed, another trajectory.
  auto d = gas_at<3>(50, 0.05, 12);
  d.advance_to(20.0);
  Matrix3 xd;
  d.positions(xd);
  CHECK(xd != xa);
}

TEST_CASE("the work per event does not grow with N: N queue entries, a bounded number of candidate pairs", "[gas]") {
  // Candidate pairs tested per event, after a warm-up of N events, at packing fraction 0.1.
  auto tests_per_event = [](long n) {
    auto gas = gas_at<3>(n, 0.1, 21);
    for (long k = 0; k < n; ++k) gas.process_next();
    const auto before = gas.tally();
    for (int k = 0; k < 20000; ++k) gas.process_next();
    CHECK(gas.queue().size() == n);  // one entry per particle, however many events invalidated
    return static_cast<double>(gas.tally().pair_tests - before.pair_tests) /
           static_cast<double>(gas.tally().events() - before.events());
  };
  const double small = tests_per_event(1000), large = tests_per_event(8000);
  INFO("candidate pairs per event: " << small << " at N = 1000, " << large << " at N = 8000");
  // The driver makes at most HardSphereGas::cells_per_particle = 4 cells per particle, none
  // narrower than sigma; at this packing (0.19 centres per sigma^3) the first limit binds, so a cell
  // holds 1/4 centre on average and a full scan of 3^3 = 27 cells about 7 candidates. An event does
  // at most two full scans (a collision; a crossing scans one layer of 9 cells), so it tests at
  // most about 14 pairs on average, 21 allowing a factor 1.5 for the occupancy's fluctuations,
  // whatever N. A scan over all particles would test N.
  CHECK(small < 21.0);
  CHECK(large < 21.0);
  // The same per event at 8 times the particles (within 30 %: the smaller box has more cells on
  // its boundary, with fewer neighbours, and the count fluctuates by a few per cent).
  CHECK(large / small == Approx(1.0).margin(0.3));
}
