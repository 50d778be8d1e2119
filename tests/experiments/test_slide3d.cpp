// Bonus exercise 1: the sphere floor, the generic sliding object and the slide experiment in 3D,
// and the sweep. The sphere floor's own tests are here too: they share the brute-force look-up
// with the runs on the floor.
#include <springs/colliders/circle_surface.hpp>
#include <springs/colliders/sphere_floor.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/experiments/slide_sweep.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/interrupt.hpp>
#include <springs/random.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/stability.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// The deepest sphere by checking every sphere: the reference for the cell look-up.
Index brute_force_deepest(const SphereFloor& f, double x, double y, double z) {
  Index found = -1;
  double best = f.radius * f.radius;
  for (Index k = 0; k < f.size(); ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    const double dx = x - f.centre_x[kk], dy = y - f.centre_y, dz = z - f.centre_z[kk];
    if (dx * dx + dy * dy + dz * dz < best) {
      best = dx * dx + dy * dy + dz * dz;
      found = k;
    }
  }
  return found;
}

/// The bonus exercise's default object: 8 x 4 x 4 with exercise 4a's springs.
scenes::SlidingObjectDefinition object_3d() {
  scenes::SlidingObjectDefinition d;
  d.layers = 4;
  d.kd = 5.0;
  d.floor_depth = 8;
  return d;
}

experiments::SlideSettings fixed_step(double dt, double t_end) {
  experiments::SlideSettings s;
  s.step.dt = dt;
  s.step.substeps = 1;
  s.t_end = t_end;
  return s;
}

scenes::SlidingModel<3, SphereFloor> make_3d(const scenes::SlidingObjectDefinition& d) {
  return scenes::make_sliding_object<3, SphereFloor>(d);
}

Vector3 angular_momentum_about_origin(const ParticleSystem3& s) {
  Vector3 l = Vector3::Zero();
  for (Index i = 0; i < s.size(); ++i) l += s.mass[i] * Vector3(s.x.row(i)).cross(Vector3(s.v.row(i)));
  return l;
}

}  // namespace

TEST_CASE("The 3D object at rest with g = 0 above the floor stays at rest", "[sliding][3d]") {
  auto d = object_3d();
  d.v0 = 0.0;
  d.g = 0.0;
  d.clearance = 0.5;
  auto m = scenes::make_sliding_object<3, SphereFloor>(d);
  REQUIRE(m.system.size() == 128);
  const Matrix3 x0 = m.system.x;
  LeapFrog lf;
  lf.start(m, 0.01);
  for (int n = 0; n < 1000; ++n) lf.step(m, 0.01);
  // Every spring is at its rest length up to the rounding of positions of order 10 (1e-15
  // relative), so forces are ~1e-13 and 1000 steps of 0.01 move nothing beyond ~1e-11.
  CHECK((m.system.x - x0).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(m.colliders.get<SphereFloor>().contacts == 0);
}

TEST_CASE("kd = 0, no floor contact, g = 0: a spinning, tumbling 3D object keeps P and L to round-off",
          "[sliding][3d][energy]") {
  auto d = object_3d();
  d.kd = 0.0;
  d.g = 0.0;
  d.v0 = 0.3;
  d.drop_height = 1e3;  // far above the floor: it never gets there
  auto m = scenes::make_sliding_object<3, SphereFloor>(d);
  // Spin about a tilted axis through the centre of mass, plus a small random strain.
  const Vector3 omega(0.7, -1.1, 0.4);
  const Vector3 centre = m.system.centre_of_mass();
  Random random(5);
  for (Index i = 0; i < m.system.size(); ++i) {
    const Vector3 r = Vector3(m.system.x.row(i)) - centre;
    m.system.v.row(i) += omega.cross(r);
    for (int k = 0; k < 3; ++k) m.system.v(i, k) += 0.05 * random.normal();
  }
  LeapFrog lf;
  const double dt = 0.002;
  lf.start(m, dt);
  const Vector3 p0 = m.system.linear_momentum();
  const Vector3 l0 = angular_momentum_about_origin(m.system);
  Matrix3 v_sync = m.system.v;
  const double e0 = m.energies(m.system.v).total();
  const auto est = scenes::sliding_object_stability(m);
  double drift = 0.0;
  for (int n = 1; n <= 3000; ++n) {
    lf.step(m, dt);
    lf.synchronized_velocity(m.system, dt, v_sync);
    drift = std::max(drift, std::abs(m.energies(v_sync).total() - e0));
  }
  // Pairwise central forces: sum F = 0 and sum x x F = 0 exactly, so leap-frog's state
  // (X^{n+1}, V^{n+1/2}) keeps P and L = sum m X x V exactly but for rounding: 3000 steps of
  // sums over 128 particles of terms ~ |P| ~ 40 and |L| ~ 400 lose ~1e-16 each, 1e-9 bounds both.
  CHECK((m.system.linear_momentum() - p0).norm() < 1e-9 * p0.norm());
  CHECK((angular_momentum_about_origin(m.system) - l0).norm() < 1e-9 * l0.norm());
  // Energy: leap-frog's error oscillates within ~(omega_max dt)^2 of the vibrational energy and
  // does not grow; the vibration holds less than the whole E_0, so (omega_max dt)^2 E_0 bounds it.
  const double bound = std::pow(est.omega_max * dt, 2) * e0;
  CHECK(drift < bound);
  CHECK(m.colliders.get<SphereFloor>().contacts == 0);  // it never touched the floor
}

TEST_CASE("A reflection on a sphere keeps the speed, mirrors the normal component and moves the particle out",
          "[sphere_floor]") {
  CircleSurfaceDefinition row;
  row.count = 1;
  row.contact = ContactRule::mirror;  // the exercise's rule (sections 3.9.4-3.9.5)
  SphereFloor f = make_sphere_floor(row, 1);  // one sphere of R = 1 at the origin
  ParticleSystem3 s(1, 2.0);
  const Vector3 n = Vector3(0.3, 0.8, -0.5).normalized();
  s.x.row(0) = 0.9 * n;
  s.v.row(0) << 3.0, -4.0, 1.0;
  const Vector3 v_before = s.v.row(0);
  const double vn = v_before.dot(n);
  REQUIRE(vn < 0.0);
  f.apply(s, 0.002);
  const Vector3 v_after = s.v.row(0);
  // One reflection: a handful of roundings on numbers of order 5.
  CHECK_THAT(v_after.norm(), WithinRel(v_before.norm(), 1e-14));
  CHECK_THAT(v_after.dot(n), WithinRel(-vn, 1e-14));
  CHECK((v_after - v_after.dot(n) * n - (v_before - vn * n)).norm() < 1e-14);  // tangential part kept
  CHECK_THAT(Vector3(s.x.row(0)).norm(), WithinRel(1.1, 1e-14));  // mirrored: R + (R - 0.9)
  CHECK(f.contacts == 1);
  CHECK((f.impulse - (-2.0 * 2.0 * vn) * n).norm() < 1e-13);  // J = m (v_after - v_before)
}

TEST_CASE("The sphere look-up matches brute force and visits O(1) candidates whatever the floor size",
          "[sphere_floor]") {
  for (FloorLayout layout : {FloorLayout::gaps, FloorLayout::positions}) {
    long max_small = 0, max_large = 0;
    double mean_small = 0.0, mean_large = 0.0;
    for (long size : {8L, 100L}) {
      CircleSurfaceDefinition d;
      d.count = size;
      d.layout = layout;
      d.seed = 4;
      const SphereFloor f = make_sphere_floor(d, size);
      Random random(9);
      long contacts = 0, max_count = 0, total = 0;
      const int queries = 2000;
      for (int q = 0; q < queries; ++q) {
        const double x = f.min_x - 2.0 + random.uniform() * (f.max_x - f.min_x + 4.0);
        const double z = f.min_z - 2.0 + random.uniform() * (f.max_z - f.min_z + 4.0);
        const double y = f.centre_y + (2.0 * random.uniform() - 1.0) * 1.2 * f.radius;
        const Index fast = f.deepest_sphere(x, y, z);
        if (size == 8 || q < 200) REQUIRE(fast == brute_force_deepest(f, x, y, z));  // brute force is slow on 10^4
        contacts += fast >= 0 ? 1 : 0;
        long count = 0;
        f.for_each_candidate(x, z, [&](Index) { ++count; });
        max_count = std::max(max_count, count);
        total += count;
      }
      CHECK(contacts > queries / 4);  // the comparison covered many contacts, not only misses
      (size == 8 ? max_small : max_large) = max_count;
      (size == 8 ? mean_small : mean_large) = static_cast<double>(total) / queries;
    }
    // Cells of side R at pitch R hold about one centre each: 9 cells ~ 9 candidates, on a floor
    // of 64 spheres as on one of 10^4 (a linear search would visit all 10^4).
    CHECK(max_large <= 30);
    CHECK(max_small <= 30);
    CHECK(mean_large < 12.0);
    CHECK(mean_small < 12.0);
  }
}

TEST_CASE("After apply no particle is inside a sphere, even in the overlaps", "[sphere_floor]") {
  CircleSurfaceDefinition d;
  d.count = 12;
  d.contact = ContactRule::mirror;  // the exercise's rule, which resolves particles found inside
  SphereFloor f = make_sphere_floor(d, 6);
  Random random(7);
  ParticleSystem3 s(3000);
  for (Index i = 0; i < s.size(); ++i) {
    s.x.row(i) << f.min_x + random.uniform() * (f.max_x - f.min_x), f.centre_y + random.uniform() * f.radius,
        f.min_z + random.uniform() * (f.max_z - f.min_z);
    s.v.row(i) << random.normal(), random.normal(), random.normal();
  }
  long inside_before = 0;
  for (Index i = 0; i < s.size(); ++i) inside_before += f.is_inside(s.x(i, 0), s.x(i, 1), s.x(i, 2)) ? 1 : 0;
  REQUIRE(inside_before > 1500);
  f.apply(s, 0.002);
  long inside_after = 0;
  for (Index i = 0; i < s.size(); ++i) inside_after += brute_force_deepest(f, s.x(i, 0), s.x(i, 1), s.x(i, 2)) >= 0 ? 1 : 0;
  CHECK(inside_after == 0);
}

TEST_CASE("kd = 0 on the sphere floor: energy bounded, no particle ever inside a sphere", "[sliding][3d][energy]") {
  auto d = object_3d();
  d.kd = 0.0;
  const double dt = 0.002;
  auto m = scenes::make_sliding_object<3, SphereFloor>(d);
  const auto& f = m.colliders.get<SphereFloor>();
  LeapFrog lf;
  lf.start(m, dt);
  Matrix3 v_sync = m.system.v;
  const double e0 = m.energies(m.system.v).total(), k0 = m.energies(m.system.v).kinetic;
  double drift = 0.0;
  long inside = 0;
  for (int n = 1; n <= 600; ++n) {
    lf.step(m, dt);
    for (Index i = 0; i < m.system.size(); ++i) {
      inside += brute_force_deepest(f, m.system.x(i, 0), m.system.x(i, 1), m.system.x(i, 2)) >= 0 ? 1 : 0;
    }
    lf.synchronized_velocity(m.system, dt, v_sync);
    drift = std::max(drift, std::abs(m.energies(v_sync).total() - e0));
  }
  REQUIRE(f.contacts > 30);  // it slid on the spheres
  CHECK(inside == 0);
  // As in 2D (test_sliding.cpp): reflections are elastic, so only leap-frog's O((omega dt)^2)
  // error on the vibrational energy and the mirror moves (~m g v_n dt each) change E_tot; the 2D
  // bound 2e-3 E_k0 holds with the same margin of the 3D object's stiffer spectrum.
  CHECK(drift < 2e-3 * k0);
}

TEST_CASE("One layer on cylinders reproduces the 2D run on the same circles", "[sliding][3d]") {
  scenes::SlidingObjectDefinition d;  // exercise 3, 16 circles
  d.v0 = 6.0;
  const auto s = fixed_step(0.002, 10.0);
  const auto r2 = experiments::run_slide<2, CircleSurface>(d, s, experiments::plan_slide_time_step<2, CircleSurface>(d, s));
  const auto r3 = experiments::run_slide<3, CircleSurface>(d, s, experiments::plan_slide_time_step<3, CircleSurface>(d, s));
  REQUIRE(r2.end == "left_surface");
  CHECK(r3.end == r2.end);
  CHECK(r3.run.steps == r2.run.steps);
  CHECK(r3.contacts == r2.contacts);
  // The same springs in the same order and the same contacts: equal up to the rounding of
  // different summation orders in the force kernel (relative ~1e-15 per step, grown by the
  // chaotic contacts over ~600 steps to at most ~1e-10).
  CHECK_THAT(r3.final.total(), WithinRel(r2.final.total(), 1e-9));
  CHECK_THAT(r3.friction.mu, WithinRel(r2.friction.mu, 1e-9));
  CHECK_THAT(r3.friction.deceleration.value, WithinRel(r2.friction.deceleration.value, 1e-9));
  CHECK(std::abs(r3.impulse[2]) == 0.0);  // a cylinder pushes only in x-y
}

TEST_CASE("The 3D stability limit is within 5 % of a direct bisection (ks = 1000, kd = 50)", "[sliding][3d][stability]") {
  auto d = object_3d();
  d.ks = 1000.0;
  d.kd = 50.0;
  d.g = 10.0;
  d.surface.radius = 0.75;
  d.v0 = 10.0;
  // The mirror contact: every step the plain leap-frog step whose limit the estimate gives (the
  // split-step rule would take the steps with a contact in shorter sub-steps).
  d.surface.contact = ContactRule::mirror;
  const auto est = scenes::sliding_object_stability(scenes::make_sliding_object<3, SphereFloor>(d));
  auto blows_up = [&](double dt) {
    auto m = scenes::make_sliding_object<3, SphereFloor>(d);
    Random random(3);
    for (Index i = 0; i < m.system.size(); ++i) {
      for (int k = 0; k < 3; ++k) m.system.x(i, k) += 1e-4 * random.normal();  // excite every mode
    }
    LeapFrog lf;
    lf.start(m, dt);
    for (int n = 0; n < 300; ++n) {
      lf.step(m, dt);
      if (m.system.v.cwiseAbs().maxCoeff() > 1e4) return true;  // stop long before an overflow
    }
    return false;
  };
  double lo = 0.5 * est.leapfrog_dt, hi = 2.0 * est.leapfrog_dt;
  REQUIRE_FALSE(blows_up(lo));
  REQUIRE(blows_up(hi));
  for (int it = 0; it < 10; ++it) {
    const double mid = 0.5 * (lo + hi);
    (blows_up(mid) ? hi : lo) = mid;
  }
  // Bisection to 1.5/2^10 = 0.15 % of the estimate; the growth from 1e-4 to 1e4 in 300 steps
  // needs an amplification above 1.06 per step, reached within ~0.1 % above the true limit.
  CHECK_THAT(0.5 * (lo + hi), WithinRel(est.leapfrog_dt, 0.05));
}

TEST_CASE("The 3D slide in any direction travels along it and stops or leaves the floor", "[sliding][3d]") {
  auto d = object_3d();
  d.surface.count = 30;
  d.floor_depth = 30;
  for (double deg : {0.0, 45.0, 90.0}) {
    d.direction = deg;
    const auto s = fixed_step(0.01, 30.0);
    const auto r = experiments::run_slide<3, SphereFloor>(d, s, experiments::plan_slide_time_step<3, SphereFloor>(d, s));
    const double a = deg * 3.14159265358979323846 / 180.0;
    CHECK(r.travel[0] == Approx(std::cos(a)).margin(1e-15));
    CHECK(r.travel[2] == Approx(std::sin(a)).margin(1e-15));
    CHECK((r.end == "stopped" || r.end == "left_surface"));
    // Friction opposes the motion along u: the tangential impulse points back along -u.
    CHECK(r.impulse.dot(r.travel) < 0.0);
    CHECK(r.friction.impulse.value > 0.05);
    CHECK(r.friction.impulse.value < 0.5);
  }
  // An object that cannot fit over the floor is refused: 8 long along x over 4 spheres.
  d.direction = 0.0;
  d.surface.count = 4;
  CHECK_THROWS_AS(make_3d(d), std::invalid_argument);
  d.surface.count = 30;
  d.direction = std::nan("");
  CHECK_THROWS_AS(make_3d(d), std::invalid_argument);
}

TEST_CASE("In 2D the slide goes towards -x with direction 180", "[sliding]") {
  scenes::SlidingObjectDefinition d;
  d.direction = 180.0;
  d.v0 = 6.0;
  const auto s = fixed_step(0.002, 10.0);
  const auto r = experiments::run_slide<2, CircleSurface>(d, s, experiments::plan_slide_time_step<2, CircleSurface>(d, s));
  CHECK(r.travel[0] == -1.0);
  CHECK(r.end == "left_surface");
  CHECK(r.friction.impulse.value > 0.05);
  d.direction = 90.0;
  CHECK_THROWS_AS(scenes::make_sliding_object(d), std::invalid_argument);
}

TEST_CASE("An interrupted sweep counts only the runs that finished and draws no conclusion", "[sliding][sweep]") {
  scenes::SlidingObjectDefinition d;
  const auto s = fixed_step(0.002, 10.0);
  const auto plan = experiments::plan_slide_time_step<2, CircleSurface>(d, s);
  // Ctrl-C arrives after the second run: no worker starts another.
  const auto r = experiments::run_slide_sweep<2, CircleSurface>(d, s, plan, {3.0, 5.0}, 3, 1, [](std::size_t i) {
    if (i == 1) springs::detail::springs_on_interrupt(2);
  });
  springs::detail::interrupt_flag() = 0;
  CHECK(r.partial);
  CHECK(r.finished == 2);
  CHECK(r.groups[0].runs == 2);
  CHECK(r.groups[1].runs == 0);
  CHECK_FALSE(r.has_dependence);  // v0 = 5 has no run: no statement about dmu/dv0
  // Uninterrupted, the same sweep finishes every run and fits the dependence.
  const auto full = experiments::run_slide_sweep<2, CircleSurface>(d, s, plan, {3.0, 5.0}, 3, 2);
  CHECK_FALSE(full.partial);
  CHECK(full.finished == 6);
  CHECK(full.has_dependence);
  CHECK(full.runs[0].outcome.friction.mu == r.runs[0].outcome.friction.mu);  // same floor, same run
}
