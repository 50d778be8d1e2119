// The marble's static equilibrium in the net (bonus exercise 2): off-centre starts, whose contact
// set changes from one Newton iteration to the next, against force balance; an unconverged solve
// reports no answer.
#include <springs/analysis/static_equilibrium.hpp>
#include <springs/experiments/marble_drop.hpp>
#include <springs/scenes/net.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;

namespace {

/// The weight of the free particles: the marble and the (n - 2)^2 inner net particles [force].
double free_weight(const scenes::NetDefinition& d) {
  return d.g * (d.marble_mass + d.particle_mass * static_cast<double>((d.n - 2) * (d.n - 2)));
}

}  // namespace

// Off centre, the marble touches a few particles at the start and others as the net sags under
// it, so the Hessian's sparsity pattern changes within a penalty stage. Factorising it with the
// analysis of an earlier pattern wrote past the factor's storage (an address-sanitizer report or a
// crash in the app); each case below did.
TEST_CASE("static equilibrium off centre: the weight is carried by the border", "[marble][static]") {
  struct Case {
    long n;
    double radius, offset_x, offset_z;
  };
  const Case cases[] = {{15, 0.15, 0.15, 0.15}, {15, 0.2, 0.2, 0.0}, {15, 0.2, 0.3, 0.1}, {21, 0.15, 0.7, -0.4}};
  for (const Case& c : cases) {
    scenes::NetDefinition d;
    d.n = c.n;
    d.marble_radius = c.radius;
    d.offset_x = c.offset_x;
    d.offset_z = c.offset_z;
    CAPTURE(c.n, c.radius, c.offset_x, c.offset_z);
    const analysis::StaticEquilibrium st = experiments::static_rest(d);
    REQUIRE(st.converged);
    // Force balance: summed over the free particles, the y components of grad E are
    // W - (border reaction) (the springs and contacts among free particles cancel in pairs). By
    // Cauchy-Schwarz that sum is at most sqrt(N_free) |grad E|, and the solve stops at
    // |grad E| < gradient_tolerance x W; 1e-12 W more for the round-off of the sums (~1e-15 W).
    const double weight = free_weight(d);
    const double n_free = static_cast<double>((d.n - 2) * (d.n - 2) + 1);
    const analysis::StaticEquilibriumSettings settings;
    CHECK(st.gradient_norm < settings.gradient_tolerance * weight);
    CHECK(std::abs(st.border_reaction_y - weight) <= std::sqrt(n_free) * st.gradient_norm + 1e-12 * weight);
    // The marble rests in the net, not below it.
    CHECK(st.marble_y > st.lowest_net_y);
  }
}

// A marble resting on three fixed particles only: the border carries it through contact alone, so
// the reaction is the marble's weight (it was 0 when only the border's springs counted).
TEST_CASE("static equilibrium: the border's contact with the marble is part of its reaction", "[marble][static]") {
  const double mass = 2.0, radius = 0.2, g = 9.81, pi = std::acos(-1.0);
  ParticleSystem<3> s(4, 1.0);
  for (Index p = 0; p < 3; ++p) {
    const double angle = 2.0 * pi * static_cast<double>(p) / 3.0;
    s.x.row(p) << 0.1 * std::cos(angle), 0.0, 0.1 * std::sin(angle);
    s.set_fixed(p);
  }
  s.set_mass(3, mass);
  s.x.row(3) << 0.0, 0.5 * radius, 0.0;
  analysis::StaticEquilibriumSettings settings;
  settings.g = g;
  const analysis::StaticEquilibrium st = analysis::solve_static_equilibrium(s, SpringList::build(4, {}), 3, radius, settings);
  REQUIRE(st.converged);
  // The marble's gradient is W - (reaction), so they differ by at most |grad E| < 1e-7 W (plus
  // round-off, ~1e-16 W).
  CHECK(std::abs(st.border_reaction_y - mass * g) <= st.gradient_norm + 1e-12 * mass * g);
  // By symmetry the three contacts are equally deep: each pushes k_c depth along a normal whose
  // vertical part is y / (R - depth), y the marble centre's height, so 3 k_c depth y = W (R - depth)
  // and depth = W R / (3 k_c y + W). The solution meets this to |grad E| / W < 1e-7 relative.
  const double w = mass * g, kc = settings.penalty_end;
  CHECK_THAT(st.max_penetration, Catch::Matchers::WithinRel(w * radius / (3.0 * kc * st.marble_y + w), 1e-6));
}

TEST_CASE("static equilibrium: an unconverged solve gives no answer", "[marble][static]") {
  scenes::NetDefinition d;
  d.n = 11;
  d.marble_radius = 0.2;
  scenes::Net net = scenes::make_net(d);
  net.system.x.row(net.marble) << 0.0, 0.5 * d.marble_radius, 0.0;
  analysis::StaticEquilibriumSettings settings;
  settings.max_iterations = 2;  // far too few for any stage
  const analysis::StaticEquilibrium st =
      analysis::solve_static_equilibrium(net.system, net.springs, net.marble, d.marble_radius, settings);
  CHECK_FALSE(st.converged);
  CHECK(st.gradient_norm >= settings.gradient_tolerance * free_weight(d));
  CHECK(st.iterations > 0);
  CHECK(std::isnan(st.marble_y));
  CHECK(std::isnan(st.lowest_net_y));
  CHECK(std::isnan(st.border_reaction_y));
  CHECK(std::isnan(st.max_penetration));
  CHECK(st.x.array().isNaN().all());
}
