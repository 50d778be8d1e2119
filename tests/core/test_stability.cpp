// The stability estimate against closed forms, and leap-frog's behaviour on either side of it.
#include <springs/constants.hpp>
#include <springs/energy_guard.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/model.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinRel;

namespace {

/// A chain of n free particles of mass m between two fixed ends, springs ks at rest length:
/// its highest longitudinal frequency is omega = 2 sqrt(ks/m) sin(n pi / (2 (n + 1))).
Model<2, ForceSet<SpringForce>> chain(int n, double ks, double m) {
  Model<2, ForceSet<SpringForce>> model;
  model.system.resize(n + 2, m);
  std::vector<Spring> springs;
  for (int i = 0; i < n + 2; ++i) model.system.x(i, 0) = i;
  for (int i = 0; i + 1 < n + 2; ++i) springs.push_back(Spring{i, i + 1, 1.0, ks, 0.0});
  model.system.set_fixed(0);
  model.system.set_fixed(n + 1);
  model.forces.get<SpringForce>().springs = SpringList::build(n + 2, springs);
  return model;
}

}  // namespace

TEST_CASE("Spectral radius of a 3 x 3 matrix: known eigenvalues, close real pairs, complex pairs",
          "[stability]") {
  // S = I + N (N strictly upper triangular, S^-1 = I - N + N^2) hides the eigenvalues of a block
  // matrix B in a full matrix S B S^-1 with entries of order one. The moduli are exact for B, so
  // the error is the method's: a few eps for separated eigenvalues, hence 1e-13.
  Eigen::Matrix3d n;
  n << 0, 0.7, -1.3, 0, 0, 0.4, 0, 0, 0;
  const Eigen::Matrix3d s = Eigen::Matrix3d::Identity() + n;
  const Eigen::Matrix3d s_inv = Eigen::Matrix3d::Identity() - n + n * n;
  const auto hidden = [&](const Eigen::Matrix3d& b) { return Eigen::Matrix3d(s * b * s_inv); };
  Eigen::Matrix3d b;
  b << 0.5, 0, 0, 0, -3.0, 0, 0, 0, 2.0;  // real, the largest negative
  CHECK_THAT(detail::spectral_radius(hidden(b)), WithinRel(3.0, 1e-13));
  const double a = 0.9, w = 0.6;          // complex pair 0.9 +- 0.6i, |lambda| = sqrt(1.17)
  b << a, -w, 0, w, a, 0, 0, 0, 0.3;
  CHECK_THAT(detail::spectral_radius(hidden(b)), WithinRel(std::sqrt(a * a + w * w), 1e-13));
  const double phi = 0.01;                // a rotation: a pair on the unit circle, and zero
  b << std::cos(phi), -std::sin(phi), 0, std::sin(phi), std::cos(phi), 0, 0, 0, 0;
  CHECK_THAT(detail::spectral_radius(hidden(b)), WithinRel(1.0, 1e-13));
  // An overdamped mode at a small step: eigenvalues 1 and 1 - 1e-4, whose polynomial roots alone
  // would be off by eps / 1e-4 ~ 1e-12 (as much as the stability test's margin); the polish on
  // det(lambda I - A) keeps them to a few eps.
  b << 1.0, 1e-4, 0, 0, 1.0 - 1e-4, 0, 0.2, 0.1, 0;
  CHECK(std::abs(detail::spectral_radius(hidden(b)) - 1.0) < 1e-14);
}

TEST_CASE("Stability estimate: two-body spring, omega = sqrt(2 ks/m), limits 2/omega and c/omega^2",
          "[stability]") {
  scenes::TwoBodyDefinition d;
  d.kd = 0.5;
  const auto model = scenes::make_two_body(d);
  const auto est = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
  const double omega = std::sqrt(2 * d.ks / d.mass);
  const double c = 2 * d.kd / d.mass;  // relative coordinate: r'' + 2(kd/m) r' + ...
  CHECK_THAT(est.omega_max, WithinRel(omega, 1e-9));
  CHECK_THAT(est.damping_rate, WithinRel(c, 1e-9));
  CHECK_THAT(est.leapfrog_dt, WithinRel((-c + std::sqrt(c * c + 4 * omega * omega)) / (omega * omega), 1e-9));
  CHECK_THAT(est.euler_dt, WithinRel(c / (omega * omega), 1e-9));
}

TEST_CASE("Stability estimate: a fixed-end chain's highest frequency by power iteration", "[stability]") {
  for (int n : {3, 10, 40}) {
    const auto model = chain(n, 50.0, 2.0);
    const auto est = estimate_stability(model.system, model.forces.get<SpringForce>().springs, 20000, 1e-13);
    const double omega = 2 * std::sqrt(50.0 / 2.0) * std::sin(n * pi / (2.0 * (n + 1)));
    INFO("chain of " << n);
    // Power iteration converges as (lambda_2/lambda_1)^k; for n = 40 that ratio is 0.9985, so
    // 2e4 iterations bring the Rayleigh quotient within ~1e-6 (it errs on the low side).
    CHECK_THAT(est.omega_max, WithinRel(omega, 1e-5));
    CHECK_THAT(est.leapfrog_dt, WithinRel(2.0 / omega, 1e-5));
  }
}

TEST_CASE("Leap-frog is bounded just below the predicted limit and blows up just above it", "[stability]") {
  const scenes::TwoBodyDefinition d;
  auto probe = scenes::make_two_body(d);
  const double limit = estimate_stability(probe.system, probe.forces.get<SpringForce>().springs).leapfrog_dt;
  auto run_at = [&](double dt) {
    auto model = scenes::make_two_body(d);
    LeapFrog integrator;
    RunSettings rs;
    rs.dt = dt;
    rs.steps = 400;
    rs.stability_limit = limit;
    const EnergyGuard guard(model.energies(model.system.v), dt, limit);
    run_synchronized(model, integrator, rs, [&](long n, double t, const Matrix2& v) {
      guard.check(n, t, model.energies(v));
      return true;
    });
  };
  // The spring is nonlinear in 2D only through its direction, which stays fixed here, so the
  // linear analysis is exact: at 0.95 of the limit the energy error stays bounded ...
  CHECK_NOTHROW(run_at(0.95 * limit));
  // ... and at 1.05 of it the amplification |z| > 1 grows the energy past the guard in 400 steps.
  CHECK_THROWS_AS(run_at(1.05 * limit), SimulationError);
  CHECK_THROWS_WITH(run_at(1.05 * limit), Catch::Matchers::Contains("above the estimated stability limit"));
}
