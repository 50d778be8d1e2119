// The errors of block_jackknife.hpp on synthetic series whose answer is known: the mean of an
// AR(1) series, the mean of an oscillating AR(2) series (a vibration), and the slope of a line
// under AR(1) noise. Over many independent series the 95 % interval must cover the truth 95 % of
// the time; and two correlated estimates are compared with their covariance (statistics.hpp).
#include <springs/analysis/block_jackknife.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/random.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// The share of `sets` series whose 95 % interval (estimate +- t_{0.975, B-1} jackknife error)
// covers `truth`. make(random, x) fills one series; sums(i, x_i) are the per-sample sums the
// estimate needs and estimate(sums) the estimate.
template <int K, class Make, class Sums, class Estimate>
double coverage(int sets, std::size_t n, double truth, Make make, Sums sums, Estimate estimate) {
  Random random(20261222);
  std::vector<double> x(n);
  int covered = 0;
  for (int s = 0; s < sets; ++s) {
    make(random, x);
    const double tau = analysis::correlation_length(x.data(), n);
    const long blocks = analysis::block_count(n, tau);
    REQUIRE(blocks >= 8);
    std::vector<Eigen::Matrix<double, K, 1>> block_sums(static_cast<std::size_t>(blocks),
                                                        Eigen::Matrix<double, K, 1>::Zero());
    for (long k = 0; k < blocks; ++k) {
      for (std::size_t i = analysis::block_begin(n, blocks, k); i < analysis::block_begin(n, blocks, k + 1); ++i) {
        block_sums[static_cast<std::size_t>(k)] += sums(i, x[i]);
      }
    }
    const auto jk = analysis::block_jackknife(block_sums, estimate);
    const double half = analysis::student_t_975(blocks - 1) * jk.error(0);
    if (std::abs(jk.value[0] - truth) <= half) ++covered;
  }
  return static_cast<double>(covered) / sets;
}

// x_t = phi x_{t-1} + e_t, e ~ N(0, 1), started from its stationary distribution.
void ar1(Random& random, std::vector<double>& x, double phi) {
  x[0] = random.normal() / std::sqrt(1.0 - phi * phi);
  for (std::size_t i = 1; i < x.size(); ++i) x[i] = phi * x[i - 1] + random.normal();
}

}  // namespace

// 1000 sets: the observed coverage of a true 95 % rate has a binomial standard deviation of
// sqrt(0.95 x 0.05 / 1000) = 0.0069, so +-0.03 is more than four of them; a bias in the error
// (blocks too short for the correlation, the wrong jackknife factor) of 20 % in the error moves the
// coverage by more than that (to 0.89 or 0.98).
constexpr int sets = 1000;
constexpr double coverage_tolerance = 0.03;

TEST_CASE("The block jackknife's interval for the mean of an AR(1) series covers at 95 %", "[statistics]") {
  // phi = 0.9: integrated correlation time (1 + phi)/(2(1 - phi)) = 9.5 samples, so the naive
  // standard error (independent samples) would be sqrt(19) = 4.4 times too small.
  const double phi = 0.9;
  const auto mean = [](const Eigen::Vector2d& s) { return Eigen::Matrix<double, 1, 1>(s[1] / s[0]); };
  const double c = coverage<2>(
      sets, 4000, 0.0, [&](Random& r, std::vector<double>& x) { ar1(r, x, phi); },
      [](std::size_t, double v) { return Eigen::Vector2d(1.0, v); }, mean);
  CHECK_THAT(c, WithinAbs(0.95, coverage_tolerance));
  // The correlation length of one long series is near the integrated time: the window sum of
  // |rho| is the sum of rho for a positive correlation, within its statistical error (about
  // tau sqrt(2 (2W + 1)/n) = 9.5 x 0.1 for W = 50, n = 40000) and the window's tail (phi^W).
  Random random(7);
  std::vector<double> x(40000);
  ar1(random, x, phi);
  CHECK_THAT(analysis::correlation_length(x.data(), x.size()), WithinAbs(9.5, 2.0));
}

TEST_CASE("The block jackknife's interval covers at 95 % for an oscillating correlation", "[statistics]") {
  // AR(2) with complex roots r e^{+-i w}: a damped vibration of period 2 pi/w = 21 samples that
  // decays over 1/(1 - r) = 20 samples; the signed correlation sum is small while neighbouring
  // samples are strongly correlated. The mean is 1 (a constant added).
  const double r = 0.95, w = 0.3, a1 = 2.0 * r * std::cos(w), a2 = -r * r;
  const auto make = [&](Random& random, std::vector<double>& x) {
    double x1 = 0.0, x2 = 0.0;
    for (int i = 0; i < 500; ++i) {  // burn-in: 500 samples forget the start to r^500
      const double v = a1 * x1 + a2 * x2 + random.normal();
      x2 = x1;
      x1 = v;
    }
    for (double& v : x) {
      v = a1 * x1 + a2 * x2 + random.normal();
      x2 = x1;
      x1 = v;
      v += 1.0;
    }
  };
  const auto mean = [](const Eigen::Vector2d& s) { return Eigen::Matrix<double, 1, 1>(s[1] / s[0]); };
  const double c = coverage<2>(sets, 4000, 1.0, make, [](std::size_t, double v) { return Eigen::Vector2d(1.0, v); }, mean);
  CHECK_THAT(c, WithinAbs(0.95, coverage_tolerance));
}

TEST_CASE("The block jackknife's interval for a slope under AR(1) noise covers at 95 %", "[statistics]") {
  // y_i = 2 - 0.01 i + AR(1) noise (phi = 0.8): the least-squares slope from the sums n, sum i,
  // sum y, sum i^2, sum i y, whose independent-residual error would be 3 times too small.
  // The correlation length is measured on the series itself, as on residuals: the trend adds
  // a slowly varying part that lengthens the blocks (fewer of them), never shortens them.
  const double phi = 0.8, slope = -0.01;
  const std::size_t n = 4000;
  const auto make = [&](Random& random, std::vector<double>& x) {
    ar1(random, x, phi);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 2.0 + slope * static_cast<double>(i) / static_cast<double>(n);
  };
  using Sums = Eigen::Matrix<double, 5, 1>;
  const auto sums = [&](std::size_t i, double y) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    return (Sums() << 1.0, t, y, t * t, t * y).finished();
  };
  const auto fit = [](const Sums& s) {
    const double sxx = s[3] - s[1] * s[1] / s[0], sxy = s[4] - s[1] * s[2] / s[0];
    return Eigen::Matrix<double, 1, 1>(sxy / sxx);
  };
  CHECK_THAT(coverage<5>(sets, n, slope, make, sums, fit), WithinAbs(0.95, coverage_tolerance));
}

TEST_CASE("Blocks are several correlation lengths long, and the jackknife of a linear estimate is its standard error",
          "[statistics]") {
  CHECK(analysis::block_count(1000, 0.5) == 200);  // blocks of 10 x 0.5 = 5 samples
  CHECK(analysis::block_count(1000, 1.01) == 90);  // ceil(10.1) = 11 samples
  CHECK(analysis::block_count(1000, 10.0) == 10);
  CHECK(analysis::block_count(1000000, 0.5) == 1000);  // at most max_blocks
  CHECK(analysis::block_begin(10, 3, 0) == 0);
  CHECK(analysis::block_begin(10, 3, 3) == 10);
  // For the mean of equal-sized blocks the delete-one jackknife variance is exactly the
  // variance of the block means over B: sd(block means)/sqrt(B).
  std::vector<Eigen::Vector2d> b{{2.0, 2.0}, {2.0, 6.0}, {2.0, 4.0}, {2.0, 8.0}};  // block means 1, 3, 2, 4
  const auto jk = analysis::block_jackknife(b, [](const Eigen::Vector2d& s) { return Eigen::Matrix<double, 1, 1>(s[1] / s[0]); });
  CHECK(jk.blocks == 4);
  CHECK_THAT(jk.value[0], WithinRel(2.5, 1e-15));
  CHECK_THAT(jk.error(0), WithinRel(std::sqrt(5.0 / 3.0 / 4.0), 1e-12));  // sample variance of 1..4 is 5/3
  // A constant series has no fluctuation: the shortest correlation length.
  const std::vector<double> flat(100, 3.0);
  CHECK(analysis::correlation_length(flat.data(), flat.size()) == 0.5);
}

TEST_CASE("Two correlated estimates are compared with their covariance", "[statistics]") {
  // Independent: the difference's variance is va + vb.
  auto k = analysis::compare_estimates(1.0, 2.0, 1.0, 4.0, 0.0);
  CHECK_THAT(k.difference_error, WithinRel(std::sqrt(5.0), 1e-15));
  CHECK_THAT(k.z(), WithinRel(-1.0 / std::sqrt(5.0), 1e-15));
  CHECK(k.agree(10));
  // Positively correlated (c = 1.9 of va vb = 1 x 4): var = 1 + 4 - 3.8 = 1.2, and the same
  // difference of 1.2 is now 1.1 errors; a Monte Carlo check of var(a - b) over correlated pairs
  // to its sampling error (relative sqrt(2/N) = 0.45 % for N = 1e5; 2 % is more than four).
  k = analysis::compare_estimates(0.0, 1.2, 1.0, 4.0, 1.9);
  CHECK_THAT(k.difference_error, WithinRel(std::sqrt(1.2), 1e-15));
  Random random(3);
  const int n = 100000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z1 = random.normal(), z2 = random.normal();
    const double a = z1, b = 1.9 * z1 + std::sqrt(4.0 - 1.9 * 1.9) * z2;  // var b = 4, cov = 1.9
    sum += a - b;
    sum2 += (a - b) * (a - b);
  }
  CHECK_THAT(sum2 / n - (sum / n) * (sum / n), WithinRel(k.difference_error * k.difference_error, 0.02));
  // Disagreement: 3 apart with a difference error of 1 is outside t_{0.975, 10} = 2.23.
  CHECK_FALSE(analysis::compare_estimates(0.0, 3.0, 0.5, 0.5, 0.0).agree(10));
  CHECK(analysis::compare_estimates(0.0, 2.0, 0.5, 0.5, 0.0).agree(10));
}
