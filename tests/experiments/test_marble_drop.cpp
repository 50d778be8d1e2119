// Bonus exercise 2: the net, the drop's ledgers and the static equilibrium, against conservation
// laws and force balance. The net's own tests are here: they share the small net with the runs.
#include <springs/analysis/static_equilibrium.hpp>
#include <springs/colliders/marble_contact.hpp>
#include <springs/experiments/marble_drop.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/scenes/net.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// A small net for the run tests: 11 x 11 particles 0.1 apart (a 1 m net), a 0.3 kg marble of
/// radius 0.2 dropped from 0.5 m, under the exercise's mirror contact: the ledgers' tests replay
/// the integrator's own quadrature, which a split step (the default rule) hides from the observer.
scenes::NetDefinition small_net() {
  scenes::NetDefinition d;
  d.contact = ContactRule::mirror;
  d.n = 11;
  d.spacing = 0.1;
  d.particle_mass = 0.005;
  d.marble_mass = 0.3;
  d.marble_radius = 0.2;
  d.drop_height = 0.5;
  return d;
}

experiments::MarbleDropResult drop(const scenes::NetDefinition& d, IntegratorKind kind, double t_end,
                                   double dt = 0.0) {
  experiments::MarbleDropSettings st;
  st.integrator = kind;
  st.t_end = t_end;
  st.dt = dt > 0.0 ? dt : experiments::tunnelling_time_step(d);
  auto sc = experiments::make_marble_drop(d, st);
  return with_integrator(kind, [&](auto integrator) {
    return experiments::run_marble_drop(sc, integrator, st, [](const auto&, const auto&, const auto&) {});
  });
}

}  // namespace

TEST_CASE("net: a fixed border, pre-tensioned springs, the marble above the centre") {
  scenes::NetDefinition d = small_net();
  const scenes::Net net = scenes::make_net(d);
  CHECK(net.system.size() == 11 * 11 + 1);
  long fixed = 0;
  for (Index p = 0; p < net.net_size(); ++p) fixed += net.system.is_fixed(p) ? 1 : 0;
  CHECK(fixed == 4 * 10);
  // The 2D object's pattern: 2 n (n-1) structural + 2 (n-1)^2 shear springs.
  CHECK(net.springs.size() == 2 * 11 * 10 + 2 * 10 * 10);
  for (const Spring& s : net.springs.to_springs()) {
    const double built = (net.system.x.row(s.from) - net.system.x.row(s.to)).norm();
    CHECK_THAT(s.rest_length, WithinRel(0.9 * built, 1e-12));
  }
  CHECK_THAT(net.system.x(net.marble, 1), WithinRel(d.drop_height + d.marble_radius, 1e-15));
  CHECK(net.system.mass[net.marble] == d.marble_mass);
}

TEST_CASE("net: bad definitions are refused with the field and the value") {
  auto refused = [](scenes::NetDefinition d, const char* what) {
    try {
      scenes::validate(d);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(what) != std::string::npos;
    }
    return false;
  };
  scenes::NetDefinition d = small_net();
  auto with = [&](auto change) {
    scenes::NetDefinition c = d;
    change(c);
    return c;
  };
  CHECK(refused(with([](auto& c) { c.n = 2; }), "at least 3 x 3"));
  CHECK(refused(with([](auto& c) { c.marble_radius = 0.6; }), "smaller than the net"));
  CHECK(refused(with([](auto& c) { c.marble_radius = 0.05; }), "below the spacing"));
  CHECK(refused(with([](auto& c) { c.marble_mass = 0.0; }), "marble mass"));
  CHECK(refused(with([](auto& c) { c.particle_mass = -1.0; }), "particle mass"));
  CHECK(refused(with([](auto& c) { c.restitution = 1.5; }), "restitution"));
}

TEST_CASE("marble drop: the momentum ledger closes to round-off over a run with many contacts") {
  // Leap-frog and symplectic Euler with damping and drag; Verlet without drag (its force sees the
  // predictor velocity). Round-off: each step adds a few ulps of the largest force sums (the
  // border's ~ weight W), so after N steps about sqrt(N) 1e-16 W dt N... far below 1e-9 W t.
  for (IntegratorKind kind : {IntegratorKind::leapfrog, IntegratorKind::symplectic_euler, IntegratorKind::verlet}) {
    scenes::NetDefinition d = small_net();
    if (kind == IntegratorKind::verlet) d.drag = 0.0;
    const auto r = drop(d, kind, 1.5);
    CAPTURE(integrator_name(kind));
    CHECK(r.ledger_exact);
    CHECK(r.impulses > 50);
    const double weight = d.g * (d.marble_mass + d.particle_mass * 81.0);
    CHECK(r.max_momentum_residual < 1e-9 * weight * r.run.time);
    // The gravity impulse is of the same order as the border's: the check is not vacuous.
    CHECK(std::abs(r.last.border_impulse[1]) > 0.1 * weight * r.run.time);
  }
}

TEST_CASE("marble drop: the energy books close to second order in dt, undamped or damped") {
  // With the discrete contact's own energy on the books (E_contact) and the damping summed by the
  // trapezoid, what is left is leap-frog's: the trapezoid error of the springs' (non-quadratic)
  // energy and a bounded dt^2 |F|^2 / 8m, both second order. So halving dt quarters the residual
  // (0.4 allows for the contact sequence, which changes with dt, and still fails first order's
  // 0.5), and at the app's dt it stays below 1e-3 of the energy.
  struct Case {
    const char* name;
    double kd, drag, restitution, t_end;
  };
  for (const Case& c : {Case{"undamped, elastic", 0.0, 0.0, 1.0, 1.0}, Case{"damped, e = 0.5", 0.3, 0.05, 0.5, 2.0}}) {
    CAPTURE(c.name);
    scenes::NetDefinition d = small_net();  // the mirror rule, whose discrete contact adds energy
    d.kd = c.kd;
    d.drag = c.drag;
    d.restitution = c.restitution;
    const double dt = experiments::tunnelling_time_step(d);
    const auto coarse = drop(d, IntegratorKind::leapfrog, c.t_end, dt);
    const auto fine = drop(d, IntegratorKind::leapfrog, c.t_end, 0.5 * dt);
    REQUIRE(coarse.bounces.size() >= 1);
    const double e0 = std::abs(coarse.first.energy_balance());
    CHECK(coarse.max_energy_residual < 1e-3 * e0);
    CHECK(fine.max_energy_residual < 0.4 * coarse.max_energy_residual);
    // The ledger's terms are not vacuous: the contact term is larger than the residual (leaving
    // it out would fail the first check), and when damped the losses are a large part of E(0).
    CHECK(std::abs(coarse.last.contact_discretisation) > 2.0 * coarse.max_energy_residual);
    if (c.kd == 0.0) {
      CHECK(coarse.last.damping_loss == 0.0);
      CHECK(coarse.last.contact_loss == 0.0);
    } else {
      CHECK(coarse.last.damping_loss + coarse.last.contact_loss > 0.2 * e0);
    }
  }
}

TEST_CASE("marble drop: the drift books are the energy books without the contact's own energy") {
  // result.energy books E(t) + W_damping + W_contact - E(0) and leaves out E_contact, the energy
  // the discrete contact added: so at every sample its residual minus E_contact is the full
  // books' balance - balance(0), whose largest size is max_energy_residual (identical sums, up to
  // rounding of E(0) ~ 10: 1e-12). Under the mirror rule E_contact is what the drift is made of;
  // under split-step (no position moves) it is zero and the drift books close to the step's
  // O(dt^2) (measured: 1/40 of the mirror's drift here; 1/4 leaves room for the contact sequence).
  scenes::NetDefinition d = small_net();
  d.kd = 0.0;
  d.drag = 0.0;
  const auto mirror = drop(d, IntegratorKind::leapfrog, 1.0);
  d.contact = ContactRule::split_step;
  const auto split = drop(d, IntegratorKind::leapfrog, 1.0);
  REQUIRE(mirror.bounces.size() >= 1);
  CHECK_FALSE(mirror.energy.dissipative());
  CHECK(mirror.energy.initial() == mirror.first.energies.total());
  CHECK(std::abs(mirror.energy.residual() - mirror.last.contact_discretisation) <= mirror.max_energy_residual + 1e-12);
  CHECK(std::abs(mirror.last.contact_discretisation) > 2.0 * mirror.max_energy_residual);  // not vacuous
  CHECK(split.last.contact_discretisation == 0.0);
  CHECK(split.max_energy_residual == Approx(split.energy.max_relative_residual() * split.energy.initial()).epsilon(1e-9));
  CHECK(split.energy.max_relative_residual() < 0.25 * mirror.energy.max_relative_residual());
  CHECK(split.energy.kept());
  CHECK_FALSE(split.drifted);
  CHECK(mirror.ledger_exact);
  CHECK_FALSE(split.ledger_exact);  // the split steps' forces at contact instants are not seen
  // A tolerance below the drift stops the run at the sample that crossed it.
  experiments::MarbleDropSettings st;
  st.t_end = 1.0;
  st.dt = experiments::tunnelling_time_step(d);
  st.drift_tolerance = 0.5 * split.energy.max_relative_residual();
  st.stop_on_drift = true;
  auto sc = experiments::make_marble_drop(d, st);
  LeapFrog lf;
  const auto stopped = experiments::run_marble_drop(sc, lf, st, [](const auto&, const auto&, const auto&) {});
  CHECK(stopped.drifted);
  CHECK_FALSE(stopped.energy.kept());
  CHECK(stopped.run.status == RunStatus::stopped);
  CHECK(stopped.run.time == stopped.energy.first_crossing_time());
  CHECK(stopped.run.time < split.energy.max_residual_time() + 1e-12);
}

TEST_CASE("marble drop: fixed border particles never move, with every integrator") {
  for (IntegratorKind kind : integrator_kinds()) {
    scenes::NetDefinition d = small_net();
    experiments::MarbleDropSettings st;
    st.integrator = kind;
    st.t_end = 0.5;
    st.dt = experiments::tunnelling_time_step(d);
    auto sc = experiments::make_marble_drop(d, st);
    const Matrix3 x0 = sc.model.system.x;
    const auto r = with_integrator(kind, [&](auto integrator) {
      return experiments::run_marble_drop(sc, integrator, st, [](const auto&, const auto&, const auto&) {});
    });
    CAPTURE(integrator_name(kind));
    CHECK(r.impulses > 0);  // the marble reached the net
    for (Index p : sc.fixed) {
      CHECK(sc.model.system.x.row(p) == x0.row(p));
      CHECK(sc.model.system.v.row(p).norm() == 0.0);
    }
  }
}

TEST_CASE("marble drop: a fast marble between particles never ends below the net") {
  // The worst place: above the middle of a cell (half a spacing off in x and z), from 5 m
  // (10 m/s at impact), with the app's auto dt.
  scenes::NetDefinition d = small_net();
  d.offset_x = 0.05;
  d.offset_z = 0.05;
  d.drop_height = 5.0;
  d.kd = 0.0;
  d.drag = 0.0;
  const auto r = drop(d, IntegratorKind::leapfrog, 1.6);
  CHECK(r.impulses > 0);
  CHECK(r.max_step_fraction < 0.05);
  // The marble's lowest point stays above the lowest net particle all along (checked at every
  // sample by the run, which would stop with "went through the net"), and at the end.
  CHECK(r.last.marble_y - d.marble_radius > r.last.lowest_net_y - 1e-12);
}

TEST_CASE("marble at rest: border reaction equals the weight; static solve and long run agree") {
  scenes::NetDefinition d = small_net();
  d.kd = 0.3;
  d.drag = 0.1;  // the small net settles within the run only with a stronger drag (rate 20/s)
  const double weight = d.g * (d.marble_mass + d.particle_mass * 81.0);
  const analysis::StaticEquilibrium st = experiments::static_rest(d);
  REQUIRE(st.converged);
  // Force balance at the solution: |grad E| < 1e-7 W, so the reaction differs from the weight by
  // at most that, plus the contact's penalty force on the fixed particles (none here).
  CHECK_THAT(st.border_reaction_y, WithinAbs(weight, 1e-6 * weight));
  CHECK(st.max_penetration < 1e-4 * d.marble_radius);
  const auto r = drop(d, IntegratorKind::leapfrog, 8.0);
  REQUIRE(std::isfinite(r.settle_time));
  // The long run: the marble still swings by tail_swing; the static solution is within that,
  // plus the penalty's penetration, plus 1e-4 R for the hard contact's rattle.
  const double tolerance = r.tail_swing + st.max_penetration + 1e-4 * d.marble_radius;
  CHECK_THAT(r.last.marble_y, WithinAbs(st.marble_y, tolerance));
  CHECK(tolerance < 0.02 * (d.drop_height + d.marble_radius));
  // The border's vertical force at the end carries the weight, up to the net's remaining
  // vertical acceleration (M a with a ~ omega^2 x swing, a few % of g).
  CHECK_THAT(r.last.border_force[1], WithinRel(weight, 0.05));
}

TEST_CASE("marble drop: the largest sag's step-halving error bounds its distance from the drops at dt/8 and dt/16") {
  // The small net under the default (split-step) contact, leap-frog, to just past the first
  // impact's deepest point. The sag there is not smooth in dt at the 0.2 % level (the lowest
  // particle and the contact instants change with it), so the estimate is the distance moved over
  // the halvings, not a fitted order: it must bound the distance to the finer drops, and be no
  // more than three times it (an estimate that cannot fail would pass any bound).
  scenes::NetDefinition d = small_net();
  d.contact = ContactRule::split_step;
  experiments::MarbleDropSettings st;
  st.t_end = 0.6;
  st.dt = experiments::tunnelling_time_step(d);
  LeapFrog integrator;
  auto sc = experiments::make_marble_drop(d, st);
  const auto study = experiments::run_marble_study(sc, d, integrator, st, false,
                                                   [](const auto&, const auto&, const auto&) {});
  REQUIRE(study.drop.run.status == RunStatus::completed);
  REQUIRE(study.drop.largest_sag_time < 0.45);  // the deepest point lies inside the run, not at its end
  double actual = 0.0;
  for (int k : {8, 16}) {
    actual = std::max(actual, std::abs(study.largest_sag.value - drop(d, IntegratorKind::leapfrog, st.t_end, st.dt / k).largest_sag));
  }
  INFO("largest sag " << study.largest_sag.value << " at t = " << study.drop.largest_sag_time << ", error "
                      << study.largest_sag.error << ", distance to dt/8 and dt/16 " << actual);
  CHECK(actual <= study.largest_sag.error);
  CHECK(study.largest_sag.error <= 3.0 * actual);
}
