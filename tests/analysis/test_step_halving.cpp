// The step-halving estimate of a discretisation error against answers whose error is known.
#include <springs/analysis/step_halving.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("step halving recovers the order and the error of a power-law error", "[analysis][step_halving]") {
  // A(dt) = A + C dt^p + D dt^(p+1): the estimate is exact for the leading term, and the next term
  // changes it by a relative O(dt) (D dt/C = 1e-2 here, so 3 % bounds both the order and the error).
  const double exact = 2.0;
  for (double p : {1.0, 2.0, 4.0}) {
    const auto a = [&](double dt) { return exact + 0.3 * std::pow(dt, p) + 0.03 * std::pow(dt, p + 1.0); };
    const double dt = 0.1;
    const auto e = analysis::step_halving_error(a(dt), a(dt / 2), a(dt / 4));
    INFO("p = " << p);
    CHECK(e.value == a(dt));
    CHECK_THAT(e.order, WithinAbs(p, 0.03 * p));
    CHECK_THAT(e.error, WithinRel(a(dt) - exact, 0.03));
  }
}

TEST_CASE("step halving claims no order where the answer does not converge", "[analysis][step_halving]") {
  // Differences that grow or change sign: no order, and the error is the distance moved.
  const auto e = analysis::step_halving_error(1.0, 1.1, 0.9);
  CHECK(std::isnan(e.order));
  CHECK_THAT(e.error, WithinRel(0.3, 1e-12));
  // Differences that shrink too slowly for an order (ratio 1.25): the tail still to come,
  // |d1| r/(r - 1) = 5 |d1|, not just the distance moved.
  const auto slow = analysis::step_halving_error(1.0, 0.9, 0.82);
  CHECK(std::isnan(slow.order));
  CHECK_THAT(slow.error, WithinRel(0.1 * 1.25 / 0.25, 1e-9));
  // An answer independent of dt has no discretisation error.
  const auto exact = analysis::step_halving_error(3.0, 3.0, 3.0);
  CHECK(exact.error == 0.0);
  // Converged already at dt/2: the error of A(dt) is its distance from there.
  const auto converged = analysis::step_halving_error(3.5, 3.0, 3.0);
  CHECK(std::isnan(converged.order));
  CHECK_THAT(converged.error, WithinRel(0.5, 1e-12));
}
