// Bonus exercise 3's hard-sphere theory against its closed forms: adiabats, virial coefficients,
// Carnahan-Starling.
#include <springs/analysis/hard_spheres.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using namespace springs::analysis;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("gas theory: adiabats, virial coefficients and the Carnahan-Starling closed form", "[gas]") {
  // 64 times the volume: the ideal monatomic adiabat T V^(2/3) = const gives a factor 16.
  CHECK_THAT(adiabat_temperature_ratio<3>(50, 1e-12, 64.0, 1.0, true), WithinRel(16.0, 1e-15));
  // The Carnahan-Starling adiabat in closed form: (3/2) ln T + ln V - A(eta) = const with the
  // excess entropy A = (4 eta - 3 eta^2)/(1 - eta)^2; Simpson with 512 steps is good to ~1e-10.
  const long n = 100;
  const double r = 0.05, v0 = 8.0, v1 = 1.0;
  auto a = [](double eta) { return (4 * eta - 3 * eta * eta) / ((1 - eta) * (1 - eta)); };
  const double eta0 = packing_fraction<3>(n, r, v0), eta1 = packing_fraction<3>(n, r, v1);
  const double closed = std::exp((2.0 / 3.0) * (std::log(v0 / v1) + a(eta1) - a(eta0)));
  CHECK_THAT(adiabat_temperature_ratio<3>(n, r, v0, v1), WithinRel(closed, 1e-9));
  // Z = 1 + B2 n + ...: 4 eta at first order, B2 = 2 pi sigma^3 / 3 = 4 v_sphere.
  CHECK_THAT(second_virial<3>(2 * r) / sphere_volume<3>(r), WithinRel(4.0, 1e-15));
  CHECK_THAT((compressibility<3>(1e-6) - 1) / 1e-6, WithinRel(4.0, 1e-5));
  CHECK_THAT(compressibility<2>(0.0), WithinAbs(1.0, 0.0));
}
