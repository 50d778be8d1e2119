// The one-sample-at-a-time oscillation meters (analysis/oscillation.hpp) on signals whose
// turning points, periods and windows are known.
#include <springs/analysis/oscillation.hpp>
#include <springs/constants.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace springs;
using Catch::Matchers::WithinAbs;

TEST_CASE("turning points of a sampled cosine, refined by the parabola, and its period", "[analysis][oscillation]") {
  // y = cos(2 pi t / T), T = 1.3, sampled every h = 0.01 from t = 0.005: the samples miss the
  // extrema by up to h/2, the parabola's vertex finds them to O(h^3) in value (1e-6 of the
  // amplitude here) and O(h^2) in time (relative 1e-4 of T).
  const double T = 1.3, h = 0.01;
  analysis::TurningPoints points;
  analysis::PeriodMeter period;
  int found = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.005 + h * i;
    if (const auto e = points.add(t, std::cos(2.0 * pi * t / T))) {
      ++found;
      period.add(*e);
      const double expected_time = std::round(2.0 * e->time / T) * T / 2.0;  // a multiple of T/2
      CHECK_THAT(e->time, WithinAbs(expected_time, 1e-4 * T));
      CHECK_THAT(e->value, WithinAbs(e->maximum ? 1.0 : -1.0, 1e-6));
    }
  }
  CHECK(found == 15);  // the extrema at T/2, T, ..., 15 T/2 = 9.75 < 10.0; t = 0 is no extremum (an end)
  CHECK_THAT(period.period(), WithinAbs(T, 1e-4 * T));
}

TEST_CASE("the energy variation counts complete windows of one period only", "[analysis][oscillation]") {
  // E = 1 + 0.1 t over [0, 3.5] in windows of 1: the spread over a window is 0.1 against its mean
  // 1 + 0.1 (k + 1/2), so the worst is the first, 0.1/1.05; sampled at 0.01 that is exact to the
  // rounding of the sample times.
  analysis::EnergyVariationMeter ramp(1.0);
  for (int i = 0; i <= 350; ++i) ramp.add(0.01 * i, 1.0 + 0.001 * i);
  CHECK_THAT(ramp.result(), WithinAbs(0.1 / 1.05, 1e-12));
  // Flat over the three complete windows, a jump in the incomplete fourth: it does not count.
  analysis::EnergyVariationMeter jump(1.0);
  for (int i = 0; i <= 350; ++i) jump.add(0.01 * i, i > 320 ? 2.0 : 1.0);
  CHECK(jump.result() == 0.0);
  // Shorter than one period: no complete window, no answer.
  analysis::EnergyVariationMeter short_run(1.0);
  for (int i = 0; i < 50; ++i) short_run.add(0.01 * i, 1.0);
  CHECK(std::isnan(short_run.result()));
}
