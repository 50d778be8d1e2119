// The contact rules of colliders/contact_rule.hpp against closed forms: the exact reflected
// straight-line (and, for split-step under gravity, parabolic) motion through one step, the
// order of one contact's energy error in dt, two contacts in one step in time order, the cap,
// the marble's pair contact (momentum, energy, the inelastic loss), and the drift of an
// undamped exercise-3 scene against dt.
#include <springs/analysis/modified_energy.hpp>
#include <springs/colliders/contact_rule.hpp>
#include <springs/colliders/marble_contact.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

using namespace springs;

namespace {

using FreeModel2 = Model<2, ForceSet<Gravity>, ColliderSet<CircleSurface>>;
using CylinderModel = Model<3, ForceSet<Gravity>, ColliderSet<CircleSurface>>;
using SphereModel = Model<3, ForceSet<Gravity>, ColliderSet<SphereFloor>>;
using MarbleModel = Model<3, ForceSet<Gravity>, ColliderSet<MarbleContact>>;
using PairModel = Model<2, ForceSet<SpringForce, Gravity>, ColliderSet<CircleSurface>>;

using Real = long double;

/// The textbook first root of |d + t v|^2 = R^2 in long double (the reference, not the library's
/// cancellation-free form), or -1 if the line misses.
template <int Dim>
Real line_entry(const Vector<Dim>& d, const Vector<Dim>& v, double radius) {
  Real a = 0, b = 0, c = -Real(radius) * radius;
  for (int k = 0; k < Dim; ++k) {
    a += Real(v[k]) * v[k];
    b += Real(d[k]) * v[k];
    c += Real(d[k]) * d[k];
  }
  const Real disc = b * b - a * c;
  return disc < 0 ? Real(-1) : (-b - std::sqrt(disc)) / a;
}

/// Free flight from x0 with v0 for dt, reflected off the ball (centre c, radius R, only the
/// components where `plane` is 1 take part) at the first entry: the exact end position and velocity.
template <int Dim>
void exact_reflection(const Vector<Dim>& x0, const Vector<Dim>& v0, const Vector<Dim>& c, const Vector<Dim>& plane,
                      double radius, double dt, Vector<Dim>& x1, Vector<Dim>& v1) {
  const Vector<Dim> d = (x0 - c).cwiseProduct(plane), w = v0.cwiseProduct(plane);
  const Real t = line_entry<Dim>(d, w, radius);
  REQUIRE(t > 0);
  REQUIRE(t < dt);
  Real n[Dim], vn = 0;
  for (int k = 0; k < Dim; ++k) {
    n[k] = (Real(d[k]) + t * w[k]) / radius;
    vn += n[k] * v0[k];
  }
  for (int k = 0; k < Dim; ++k) {
    const Real vk = Real(v0[k]) - 2 * vn * n[k];
    v1[k] = static_cast<double>(vk);
    x1[k] = static_cast<double>(Real(x0[k]) + t * v0[k] + (Real(dt) - t) * vk);
  }
}

/// One leap-frog step of a force-free model from (x0, v0); returns the particle's x and the
/// synchronised v after it.
template <class M>
void one_step(M& m, double dt, Vector<M::dimension>& x, Vector<M::dimension>& v) {
  LeapFrog lf;
  lf.start(m, dt);
  lf.step(m, dt);
  Matrix<M::dimension> vs;
  lf.synchronized_velocity(m.system, dt, vs);
  x = m.system.x.row(0);
  v = vs.row(0);
}

// Round-off: the positions and velocities are O(10); each result passes through a few dozen
// roundings (the root, the normal, the drifts), so 1e-13 absolute is some 100 ulp.
constexpr double round_off = 1e-13;

/// One particle of mass 1 at x0 with velocity v0 under gravity g, and the model's default floor.
template <class M>
M particle_model(const Vector<M::dimension>& x0, const Vector<M::dimension>& v0, double g = 0.0) {
  M m;
  m.system.resize(1, 1.0);
  m.system.x.row(0) = x0;
  m.system.v.row(0) = v0;
  m.forces.template get<Gravity>().g = g;
  return m;
}

/// One sphere of radius 1 at (x, 0, z) under `rule`.
SphereFloor one_sphere(ContactRule rule, double x = 0.0, double z = 0.0) {
  CircleSurfaceDefinition d;
  d.count = 1;
  d.noise = 0.0;
  d.first_x = x;
  d.contact = rule;
  SphereFloor floor = make_sphere_floor(d, 1);
  floor.centre_z = {z};
  floor.build_cells();
  return floor;
}

/// One force-free step of m (its particle at x0, v0 before it) against the exact reflection off
/// the ball of radius 1 at c (the components where `plane` is 1 take part): position, velocity,
/// speed; returns the floor's contact count.
template <class M, class Floor>
long check_exact_step(M& m, const Floor& floor, const Vector<M::dimension>& c, const Vector<M::dimension>& plane,
                      double dt) {
  constexpr int Dim = M::dimension;
  const Vector<Dim> x0 = m.system.x.row(0), v0 = m.system.v.row(0);
  Vector<Dim> x, v, x_exact, v_exact;
  exact_reflection<Dim>(x0, v0, c, plane, 1.0, dt, x_exact, v_exact);
  one_step(m, dt, x, v);
  CHECK((x - x_exact).norm() < round_off);
  CHECK((v - v_exact).norm() < round_off);
  CHECK(std::abs(v.norm() - v0.norm()) < round_off);  // the speed is kept
  CHECK_FALSE(floor.inside(x));
  return floor.contacts;
}

}  // namespace

TEST_CASE("Contact rules: names parse, and an unknown name is refused with the list", "[contact]") {
  for (const auto& name : contact_rule_names()) CHECK(contact_rule_name(parse_contact_rule(name)) == name);
  CHECK(parse_contact_rule("mirror") == ContactRule::mirror);
  CHECK_THROWS_WITH(parse_contact_rule("bounce"),
                    "unknown contact rule 'bounce' (allowed: mirror, time-of-impact, split-step)");
}

TEST_CASE("Time of impact and split step give the exact reflected straight line off a circle", "[contact]") {
  struct Case {
    const char* name;
    Vector2 x0, v0;
  };
  const std::vector<Case> cases = {{"head-on", Vector2(0.0, 1.5), Vector2(0.0, -10.0)},
                                   {"glancing", Vector2(-1.0, 1.05), Vector2(8.0, -2.0)}};
  for (ContactRule rule : {ContactRule::time_of_impact, ContactRule::split_step}) {
    for (const Case& c : cases) {
      INFO(contact_rule_name(rule) << ", " << c.name);
      auto m = particle_model<FreeModel2>(c.x0, c.v0);
      auto& floor = m.colliders.get<CircleSurface>();
      floor.centre_x = {0.0};
      floor.rule = rule;
      CHECK(check_exact_step(m, floor, Vector2(0.0, 0.0), Vector2(1.0, 1.0), 0.1) == 1);
    }
  }
}

TEST_CASE("Time of impact and split step give the exact reflected line off a cylinder and a sphere", "[contact]") {
  const Vector3 x0(-1.0, 1.05, 0.3), v0(8.0, -2.0, -1.5);
  for (ContactRule rule : {ContactRule::time_of_impact, ContactRule::split_step}) {
    INFO(contact_rule_name(rule));
    {  // a cylinder along z: the z motion is free
      auto m = particle_model<CylinderModel>(x0, v0);
      auto& floor = m.colliders.get<CircleSurface>();
      floor.centre_x = {0.0};
      floor.rule = rule;
      CHECK(check_exact_step(m, floor, Vector3(0.0, 0.0, 0.0), Vector3(1.0, 1.0, 0.0), 0.1) == 1);
      CHECK(m.system.v(0, 2) == v0[2]);
    }
    {  // a sphere at (0.2, 0, 0.4): the full 3D normal
      auto m = particle_model<SphereModel>(x0, v0);
      auto& floor = m.colliders.get<SphereFloor>();
      floor = one_sphere(rule, 0.2, 0.4);
      CHECK(check_exact_step(m, floor, Vector3(0.2, 0.0, 0.4), Vector3(1.0, 1.0, 1.0), 0.1) == 1);
    }
  }
}

TEST_CASE("Split step under gravity alone is the exact reflected parabola", "[contact]") {
  // Leap-frog (velocity Verlet) is exact for a constant force, and the split step lands the
  // particle on the sphere at the parabola's own entry time: the step is the exact motion.
  const Vector3 x0(-0.6, 1.2, 0.1), v0(3.0, -4.0, 0.5), a(0.0, -9.81, 0.0);
  const double dt = 0.1;
  auto m = particle_model<SphereModel>(x0, v0, 9.81);
  m.colliders.get<SphereFloor>() = one_sphere(ContactRule::split_step);
  // Reference: the first root of |x0 + t v0 + t^2 a/2| = 1 by bisection in long double.
  auto f = [&](Real t) {
    Real s = 0;
    for (int k = 0; k < 3; ++k) {
      const Real q = Real(x0[k]) + t * v0[k] + t * t * a[k] / 2;
      s += q * q;
    }
    return s - 1;
  };
  Real lo = 0, hi = dt;
  REQUIRE(f(hi) < 0);
  for (int k = 0; k < 200; ++k) (f((lo + hi) / 2) > 0 ? lo : hi) = (lo + hi) / 2;
  const Real t = lo;
  Real n[3], vc[3], vn = 0;
  for (int k = 0; k < 3; ++k) {
    n[k] = Real(x0[k]) + t * v0[k] + t * t * a[k] / 2;
    vc[k] = Real(v0[k]) + t * a[k];
    vn += n[k] * vc[k];
  }
  Vector3 x_exact, v_exact;
  const Real rest = Real(dt) - t;
  for (int k = 0; k < 3; ++k) {
    const Real vr = vc[k] - 2 * vn * n[k];
    x_exact[k] = static_cast<double>(n[k] + rest * vr + rest * rest * a[k] / 2);
    v_exact[k] = static_cast<double>(vr + rest * a[k]);
  }
  Vector3 x, v;
  one_step(m, dt, x, v);
  CHECK(m.colliders.get<SphereFloor>().contacts == 1);
  CHECK((x - x_exact).norm() < round_off);
  CHECK((v - v_exact).norm() < round_off);
}

TEST_CASE("Two contacts in one step, in the notch between two circles, in time order", "[contact]") {
  // Circles at x = -0.8 and 0.8 (R = 1) overlap; a particle falling at x = 0.05 meets the right
  // circle first (its surface is higher there), is thrown left and down, and meets the left one.
  const Vector2 x0(0.05, 0.9), v0(0.0, -10.0);
  const double dt = 0.05;
  // Reference: the two reflections, one after the other, with the textbook root.
  Real p[2] = {x0[0], x0[1]}, w[2] = {v0[0], v0[1]}, left = dt;
  int order[2] = {-1, -1};
  for (int hit = 0; hit < 2; ++hit) {
    Real best = left;
    int which = -1;
    for (int k = 0; k < 2; ++k) {
      const Vector2 d(static_cast<double>(p[0]) - (k == 0 ? -0.8 : 0.8), static_cast<double>(p[1]));
      const Vector2 vv(static_cast<double>(w[0]), static_cast<double>(w[1]));
      if (d.dot(vv) >= 0.0) continue;
      const Real t = line_entry<2>(d, vv, 1.0);
      if (t >= 0 && t < best) {
        best = t;
        which = k;
      }
    }
    REQUIRE(which >= 0);
    order[hit] = which;
    for (int k = 0; k < 2; ++k) p[k] += best * w[k];
    const Real n[2] = {p[0] - (which == 0 ? -0.8L : 0.8L), p[1]};
    const Real vn = n[0] * w[0] + n[1] * w[1];
    for (int k = 0; k < 2; ++k) w[k] -= 2 * vn * n[k];
    left -= best;
  }
  REQUIRE(order[0] == 1);  // the right circle first
  REQUIRE(order[1] == 0);
  const Vector2 x_exact(static_cast<double>(p[0] + left * w[0]), static_cast<double>(p[1] + left * w[1]));
  const Vector2 v_exact(static_cast<double>(w[0]), static_cast<double>(w[1]));
  for (ContactRule rule : contact_rules()) {
    INFO(contact_rule_name(rule));
    auto m = particle_model<FreeModel2>(x0, v0);
    auto& floor = m.colliders.get<CircleSurface>();
    floor.centre_x = {-0.8, 0.8};
    floor.rule = rule;
    Vector2 x, v;
    one_step(m, dt, x, v);
    CHECK_FALSE(floor.is_inside(x[0], x[1]));  // every rule: outside both
    if (rule == ContactRule::mirror) continue;  // the mirror's path is not the exact one
    CHECK(floor.contacts == 2);
    CHECK(floor.fallbacks == 0);
    CHECK((x - x_exact).norm() < round_off);
    CHECK((v - v_exact).norm() < round_off);
  }
}

TEST_CASE("Past the cap of contacts in one step the mirror resolves the rest, counted", "[contact]") {
  // Two circles 1.999 apart (R = 1) meet at a wedge of about 3.6 degrees; a particle sent into
  // it bounces between the walls far more than contact_cap times within the one long step.
  // Time-of-impact takes contact_cap of them, then the mirror; split step stops at the first
  // return to a wall it has met in this step (the third contact) and hands the rest of the step
  // to time-of-impact. Both count the hand-over.
  for (ContactRule rule : {ContactRule::time_of_impact, ContactRule::split_step}) {
    INFO(contact_rule_name(rule));
    auto m = particle_model<FreeModel2>(Vector2(0.001, 0.3), Vector2(0.0, -1.0));
    auto& floor = m.colliders.get<CircleSurface>();
    floor.centre_x = {-0.9995, 0.9995};
    floor.rule = rule;
    Vector2 x, v;
    one_step(m, 1.0, x, v);
    CHECK(floor.contacts >= (rule == ContactRule::split_step ? 2 : contact_cap));
    CHECK(floor.fallbacks >= 1);
    CHECK_FALSE(floor.is_inside(x[0], x[1]));
  }
}

namespace {

/// One contact of a spring pair (ks = 100, L = 1, g = 1) with a circle: the largest change of
/// the energy (modified: leap-frog's modified energy) over `phases` contact phases within a step.
double pair_contact_error(ContactRule rule, double dt, bool modified, int phases = 8) {
  double worst = 0.0;
  for (int k = 0; k < phases; ++k) {
    PairModel m;
    m.system.resize(2, 1.0);
    const double lift = 3.0 * dt * k / phases;  // approach speed 3: the contact k/phases of a step later
    m.system.x.row(0) << 0.2, 1.3 + lift;
    m.system.x.row(1) << 1.1, 1.7 + lift;
    m.system.v.setConstant(0.0);
    m.system.v.col(0).setConstant(0.5);
    m.system.v.col(1).setConstant(-3.0);
    m.forces.get<SpringForce>().springs = SpringList::build(2, {Spring{0, 1, 1.0, 100.0, 0.0}});
    m.forces.get<Gravity>().g = 1.0;
    auto& floor = m.colliders.get<CircleSurface>();
    floor.centre_x = {0.0};
    floor.rule = rule;
    const auto& springs = m.forces.get<SpringForce>().springs;
    auto energy = [&](const Matrix2& v) {
      const double e = m.energies(v).total();
      return modified ? analysis::leapfrog_modified_energy(m.system, springs, v, e, dt) : e;
    };
    m.compute_forces();
    const double e0 = energy(m.system.v);
    LeapFrog lf;
    RunSettings rs;
    rs.dt = dt;
    rs.steps = std::lround(0.25 / dt);
    rs.sample_every = rs.steps;
    double e1 = e0;
    run_synchronized(m, lf, rs, [&](long step, double, const Matrix2& v) {
      if (step == rs.steps) e1 = energy(v);
      return true;
    });
    REQUIRE(floor.contacts == 1);
    worst = std::max(worst, std::abs(e1 - e0));
  }
  return worst;
}

}  // namespace

TEST_CASE("One contact's energy error: first order for mirror and time of impact, second for split step",
          "[contact]") {
  // Mirror and time-of-impact reflect V^{n+1/2}, which already holds the whole step's kick: the
  // part of the kick after the contact acts on the unreflected velocity, an O(dt) velocity error
  // of the size of the force's impulse over the step, O(dt) in the energy. The split step's
  // sub-steps are velocity-Verlet steps and the reflection keeps the kinetic energy at the
  // contact instant; what changes is leap-frog's modified energy, by dt^2/12 (v'.K v' - v.K v),
  // second order. Measured (benchmarks/contact_study, 16 phases): mirror 1.05, 0.93, 1.05 from
  // dt = 4e-3 to 5e-4; split step's modified energy 2.00, 2.00, 2.00. The next term of each
  // error is a relative O(dt) correction: the bands below hold the measured orders with room for
  // 8 phases instead of 16 (a coarser maximum), and exclude the neighbouring integer orders.
  const double dts[] = {2e-3, 1e-3, 5e-4};
  for (ContactRule rule : contact_rules()) {
    INFO(contact_rule_name(rule));
    const bool split = rule == ContactRule::split_step;
    double previous = 0.0;
    for (double dt : dts) {
      const double e = pair_contact_error(rule, dt, split);
      if (previous > 0.0) {
        const double order = std::log2(previous / e);
        INFO("dt " << dt << ": error " << e << ", order " << order);
        if (split) {
          CHECK(order > 1.8);
          CHECK(order < 2.2);
        } else {
          CHECK(order > 0.75);
          CHECK(order < 1.3);
        }
      }
      previous = e;
    }
  }
}

namespace {

/// A marble (index 1, mass 2, R = 0.5) and one free particle (index 0, mass 0.5), no forces, on
/// course for an oblique contact within the first steps.
MarbleModel marble_pair(ContactRule rule, double restitution) {
  MarbleModel m;
  m.system.resize(2, 0.5);
  m.system.set_mass(1, 2.0);
  m.system.x.row(0) << 0.1, 0.0, 0.05;
  m.system.v.row(0) << 0.0, 1.0, 0.0;
  m.system.x.row(1) << 0.0, 1.0, 0.0;
  m.system.v.row(1) << 0.2, -1.0, 0.1;
  m.forces.get<Gravity>().g = 0.0;
  MarbleContact c;
  c.marble = 1;
  c.radius = 0.5;
  c.restitution = restitution;
  c.rule = rule;
  c.grid = NetGrid{0, 1, 1, 0.1, 0.05, 1.0};
  c.margin = 1.0;
  c.reserve_moves();
  m.colliders = ColliderSet<MarbleContact>(c);
  return m;
}

Vector3 momentum(const ParticleSystem<3>& s, const Matrix3& v) { return s.mass.transpose() * v; }
double kinetic(const ParticleSystem<3>& s, const Matrix3& v) { return 0.5 * s.mass.dot(v.rowwise().squaredNorm()); }

}  // namespace

TEST_CASE("Marble and a free particle: momentum and kinetic energy kept; e < 1 loses 1/2 mu (1 - e^2) u^2",
          "[contact]") {
  const double dt = 0.01;
  for (ContactRule rule : contact_rules()) {
    for (double e : {1.0, 0.6}) {
      INFO(contact_rule_name(rule) << ", e = " << e);
      MarbleModel m = marble_pair(rule, e);
      const Matrix3 v_start = m.system.v;
      const Vector3 p0 = momentum(m.system, v_start);
      const double k0 = kinetic(m.system, v_start);
      LeapFrog lf;
      lf.start(m, dt);
      for (int n = 0; n < 60; ++n) lf.step(m, dt);
      const auto& c = m.colliders.get<MarbleContact>();
      REQUIRE(c.impulses == 1);
      const Vector3 p1 = momentum(m.system, m.system.v);
      const double k1 = kinetic(m.system, m.system.v);
      // Momentum: equal and opposite impulses, round-off of O(1) numbers.
      CHECK((p1 - p0).norm() < 1e-14);
      CHECK(std::abs((k0 - k1) - c.energy_lost) < 1e-14);
      CHECK((m.system.x.row(0) - m.system.x.row(1)).norm() >= 0.5);
      if (e == 1.0) CHECK(std::abs(k1 - k0) < 1e-14);
      if (rule == ContactRule::mirror) continue;  // its normal is the penetrated one's
      // The exact contact of the straight relative motion: u = dv . n at |d + t dv| = R.
      const Vector3 d0(0.1, -1.0, 0.05), dv(-0.2, 2.0, -0.1);  // x_p - X and v_p - V at t = 0
      const Real t = line_entry<3>(d0, dv, 0.5);
      Real u = 0;
      for (int k = 0; k < 3; ++k) u += (Real(d0[k]) + t * dv[k]) / 0.5L * dv[k];
      const Real mu = Real(0.5) * 2 / (Real(0.5) + 2);
      const double lost = static_cast<double>(mu * (1 - Real(e) * e) * u * u / 2);
      CHECK(std::abs(c.energy_lost - lost) < 1e-14);
      CHECK(std::abs((k0 - k1) - lost) < 1e-14);
    }
  }
}

namespace {

/// The largest relative drift of E_tot over an undamped exercise-3 slide (200 circles, started
/// mid-floor at x = 80, v0 = 5) of t_end = 50, averaged over the floors of seeds 1 to 3.
double slide_drift(ContactRule rule, double dt) {
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    scenes::SlidingObjectDefinition d;
    d.surface.count = 200;
    d.surface.seed = seed;
    d.surface.contact = rule;
    d.start_x = 80.0;
    auto model = scenes::make_sliding_object(d);
    LeapFrog lf;
    RunSettings rs;
    rs.dt = dt;
    rs.steps = std::lround(50.0 / dt);
    rs.sample_every = std::lround(0.1 / dt);
    double e0 = 0.0, worst = 0.0;
    run_synchronized(model, lf, rs, [&](long step, double, const Matrix2& v) {
      const double e = model.energies(v).total();
      if (step == 0) e0 = e;
      worst = std::max(worst, std::abs(e - e0) / e0);
      return true;
    });
    REQUIRE(model.colliders.get<CircleSurface>().contacts > 100);
    sum += worst;
  }
  return sum / 3.0;
}

}  // namespace

TEST_CASE("The energy drift of an undamped exercise-3 slide shrinks with dt", "[contact]") {
  // The drift of one chaotic slide scatters (benchmarks/contact_study --study order): the mean
  // over three floors, and dt against dt/4, steady it. Measured: mirror 5.06e-3 -> 1.41e-3
  // (order 0.92), time-of-impact 5.36e-3 -> 1.44e-3 (0.95): their O(dt) per contact;
  // split-step 1.71e-4 -> 9.2e-6 (2.11): its O(dt^2). The bounds leave room for the scatter and
  // exclude no drift at all (order 0).
  for (ContactRule rule : contact_rules()) {
    INFO(contact_rule_name(rule));
    const double coarse = slide_drift(rule, 2e-3), fine = slide_drift(rule, 5e-4);
    const double order = 0.5 * std::log2(coarse / fine);
    INFO("drift " << coarse << " at dt 2e-3, " << fine << " at 5e-4: order " << order);
    CHECK(order > (rule == ContactRule::split_step ? 1.5 : 0.5));
    if (rule == ContactRule::split_step) CHECK(coarse < 1e-3);
  }
}
