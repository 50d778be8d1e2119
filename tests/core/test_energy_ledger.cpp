// EnergyLedger (energy_ledger.hpp) against closed forms: the damped oscillator's books close to
// the trapezoid rule's error, second order in the sampling interval; lumps of lost energy close
// exactly; the tolerance crossing is found at its sample; dissipation_rate is Eq. 5's power.
#include <springs/energy_ledger.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace springs;

namespace {

/// m = 1, k = 1, damping c = 0.2: x = e^{-g t} cos(w t), g = c/2, w = sqrt(1 - g^2). Feeds the
/// exact E = (v^2 + x^2)/2 and power c v^2 every `interval` up to t = 10; returns the ledger.
EnergyLedger damped_oscillator(double interval) {
  const double c = 0.2, g = 0.5 * c, w = std::sqrt(1.0 - g * g);
  auto x = [&](double t) { return std::exp(-g * t) * std::cos(w * t); };
  auto v = [&](double t) { return -std::exp(-g * t) * (g * std::cos(w * t) + w * std::sin(w * t)); };
  auto energy = [&](double t) { return 0.5 * (v(t) * v(t) + x(t) * x(t)); };
  EnergyLedger ledger(1e-3);
  ledger.start(0.0, energy(0.0), 0.0, c * v(0.0) * v(0.0));
  const long n = std::lround(10.0 / interval);
  for (long k = 1; k <= n; ++k) {
    const double t = interval * static_cast<double>(k);
    ledger.record(t, energy(t), c * v(t) * v(t));
  }
  return ledger;
}

}  // namespace

TEST_CASE("Energy ledger: a damped oscillator's books close to the trapezoid error of the power", "[ledger]") {
  const EnergyLedger coarse = damped_oscillator(0.02), fine = damped_oscillator(0.01);
  CHECK(coarse.initial() == Approx(0.505).epsilon(1e-15));  // x = 1, v = -g = -0.1
  // E(10) + dissipated = E(0) exactly; the trapezoid errs by at most T h^2/12 max |P''| with
  // P = c v^2 and |P''| <= c (2 |a|^2 + 2 |v j|) <= 4 c (amplitude and rates <= 1):
  // 10 (0.02)^2 / 12 * 0.8 = 2.7e-4 at h = 0.02.
  CHECK(std::abs(coarse.residual()) < 10.0 * 0.02 * 0.02 / 12.0 * 0.8);
  CHECK(std::abs(coarse.residual()) > 0.0);
  // Second order in the interval: the trapezoid's error is c2 h^2 + O(h^4).
  const double order = std::log2(coarse.residual() / fine.residual());
  CHECK(order == Approx(2.0).margin(0.05));
  CHECK(coarse.dissipated() > 0.4);  // most of E0 = 0.505 is gone (E(10) is about 0.5 e^{-2} = 0.07)
  CHECK(coarse.kept());  // 2.7e-4 / 0.505 < 1e-3
  CHECK(std::isnan(coarse.first_crossing_time()));
  CHECK(coarse.samples() == 501);
}

TEST_CASE("Energy ledger: a steady drift crosses the tolerance at its sample; lumps close exactly", "[ledger]") {
  EnergyLedger drift(0.0201);
  drift.start(0.0, 100.0);
  for (int k = 1; k <= 50; ++k) drift.record(0.5 * k, 100.0 * (1.0 + 0.001 * 0.5 * k));  // +0.1 % per time
  CHECK_FALSE(drift.kept());
  CHECK(drift.first_crossing_time() == 20.5);  // 2.05 % > 2.01 %; 2 % at t = 20 is not past it
  CHECK(drift.max_relative_residual() == Approx(0.025));
  CHECK(drift.max_residual_time() == 25.0);
  CHECK(drift.relative_residual() == Approx(0.025));

  EnergyLedger lumps(1e-12);
  lumps.start(0.0, 10.0);
  lumps.add_dissipated(0.25);  // an inelastic contact took 0.25
  lumps.record(1.0, 9.75);
  lumps.add_dissipated(1.5);
  lumps.record(2.0, 8.25);
  CHECK(lumps.residual() == 0.0);
  CHECK(lumps.dissipated() == 1.75);
  CHECK(lumps.kept());
}

TEST_CASE("dissipation_rate is the spring damping's and the drag's power", "[ledger]") {
  ParticleSystem<2> s(3, 2.0);
  s.x.row(0) << 0.0, 0.0;
  s.x.row(1) << 3.0, 4.0;
  s.x.row(2) << 1.0, 0.0;
  s.set_fixed(2);
  Matrix2 v(3, 2);
  v << 1.0, 0.0, 0.0, 2.0, 0.0, 0.0;
  const SpringList springs = SpringList::build(3, {Spring{0, 1, 5.0, 10.0, 0.5}, Spring{0, 2, 1.0, 10.0, 0.0}});
  // r^ = (-3, -4)/5, dv = (1, -2): r^.dv = (-3 + 8)/5 = 1; kd 1^2 = 0.5. Drag 0.1 (|v0|^2 + |v1|^2) = 0.5,
  // none on the fixed particle.
  CHECK(dissipation_rate(s, springs, v) == Approx(0.5).epsilon(1e-15));
  CHECK(dissipation_rate(s, springs, v, 0.1) == Approx(1.0).epsilon(1e-15));
}
