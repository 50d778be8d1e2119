// Exercise 1: the random walk's velocity variance against the stationary discrete
// Ornstein-Uhlenbeck value, and its standard error against the spread of independent walks.
#include <springs/analysis/ornstein_uhlenbeck.hpp>
#include <springs/experiments/random_walk.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace springs;

namespace {

/// Exercise 1's walk (1500 steps of dt = 0.1, drag 0.1) with `seed`, no output.
experiments::RandomWalkResult walk(std::uint64_t seed) {
  scenes::ThreeParticlesDefinition d;
  d.seed = seed;
  StabilityEstimate est;
  est.damping_rate = d.drag / d.mass;
  TimeStepRequest request;
  request.dt = 0.1;
  const auto plan = plan_time_step(IntegratorKind::leapfrog, est, request);
  experiments::RandomWalkSettings s;
  return experiments::run_random_walk(d, plan, s, nullptr, [](double, const scenes::ThreeParticlesModel&) {});
}

}  // namespace

namespace {

/// Variance of `series` AR(1) series of n samples (phi, unit noise, started stationary) about
/// their pooled mean, corrected for it as the random walk does, and its standard error.
struct Ar1Variance {
  double variance = 0.0, error = 0.0;
};
Ar1Variance ar1_variance(std::mt19937_64& rng, double phi, int series, int n) {
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sigma2 = 1.0 / (1.0 - phi * phi);
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < series; ++k) {
    double x = std::sqrt(sigma2) * noise(rng);
    for (int i = 0; i < n; ++i) {
      x = phi * x + noise(rng);
      sum += x;
      sum2 += x * x;
    }
  }
  const double count = static_cast<double>(series) * n, mean = sum / count;
  Ar1Variance r;
  r.variance = (sum2 / count - mean * mean) / (1.0 - analysis::ar1_mean_variance_ratio(phi, n, series));
  r.error = analysis::ar1_variance_error(r.variance, phi, count);
  return r;
}

/// The mean and standard deviation of repeated estimates, and the mean of their reported errors.
struct Spread {
  double sum = 0.0, sum2 = 0.0, errors = 0.0;
  int n = 0;
  void add(double value, double error) {
    sum += value;
    sum2 += value * value;
    errors += error;
    ++n;
  }
  double mean() const { return sum / n; }
  double deviation() const { return std::sqrt(sum2 / n - mean() * mean()); }
  double mean_error() const { return errors / n; }
};

}  // namespace

TEST_CASE("the AR(1) variance error covers the true variance at the stated rate", "[analysis][random_walk]") {
  // Six series with phi = 0.99 (exercise 1's velocities), 7500 samples each: a 6.6 % error, so
  // that the interval's own scale (the measured variance) hardly moves its coverage. Over 1000
  // sets +-1.96 errors must cover the true variance 95 % of the time; the binomial spread of the
  // rate is sqrt(0.95 0.05/1000) = 0.7 %, so 95 +- 3 % is a 4-sigma band; an error 20 % too small
  // (coverage 88 %) or 25 % too large (98.6 %) fails it.
  const double phi = 0.99, sigma2 = 1.0 / (1.0 - phi * phi);
  std::mt19937_64 rng(7);
  int covered = 0;
  const int sets = 1000;
  for (int set = 0; set < sets; ++set) {
    const auto v = ar1_variance(rng, phi, 6, 7500);
    if (std::abs(v.variance - sigma2) <= 1.96 * v.error) ++covered;
  }
  const double rate = static_cast<double>(covered) / sets;
  CHECK(rate >= 0.92);
  CHECK(rate <= 0.98);
}

TEST_CASE("the AR(1) variance error is the spread of short series, and the mean correction removes their bias",
          "[analysis][random_walk]") {
  // Exercise 1's size: six series of 750 samples, about 45 independent ones, a 21 % error.
  // Over 2000 sets the standard deviation of the variances is known to 1/sqrt(2 x 2000) = 1.6 %
  // (plus a little for the chi-square's kurtosis): their ratio to the mean reported error is 1
  // within 8 % (5 sigma). The corrected variances average to the truth within 1.5 %: their mean's
  // error is 21 %/sqrt(2000) = 0.5 %, and the uncorrected mean subtraction would be 3.8 % low.
  const double phi = 0.99, sigma2 = 1.0 / (1.0 - phi * phi);
  std::mt19937_64 rng(11);
  Spread spread;
  for (int set = 0; set < 2000; ++set) {
    const auto v = ar1_variance(rng, phi, 6, 750);
    spread.add(v.variance, v.error);
  }
  CHECK_THAT(spread.deviation() / spread.mean_error(), Catch::Matchers::WithinAbs(1.0, 0.08));
  CHECK_THAT(spread.mean(), Catch::Matchers::WithinRel(sigma2, 0.015));
}

TEST_CASE("exercise 1's velocity variance agrees with the discrete Ornstein-Uhlenbeck value within its error",
          "[experiments][random_walk]") {
  // 400 independent walks (seeds 1 to 400) of the exercise's size. Their variances' standard
  // deviation is known to 1/sqrt(2 x 400) = 3.5 %: it matches the mean reported error within
  // 12 % (3.5 sigma). Their mean is the stationary value sigma^2 dt / (m (2c - c^2 dt/m)) within
  // 4 %: the mean's error is 21 %/sqrt(400) = 1 %, and the velocity the walk samples lags the
  // stationary v_{n-1/2} by at most c dt/m = 1 %.
  Spread spread;
  double reference = 0.0;
  for (int seed = 1; seed <= 400; ++seed) {
    const auto r = walk(static_cast<std::uint64_t>(seed));
    REQUIRE(r.velocity_variance_stationary);
    reference = *r.velocity_variance_stationary;
    REQUIRE(r.velocity_variance_error > 0.0);
    spread.add(r.velocity_variance, r.velocity_variance_error);
  }
  CHECK_THAT(spread.deviation() / spread.mean_error(), Catch::Matchers::WithinAbs(1.0, 0.12));
  CHECK_THAT(spread.mean(), Catch::Matchers::WithinRel(reference, 0.04));
}
