#pragma once
/// \file block_jackknife.hpp
/// Errors of estimates from one correlated time series: the correlation length of the series,
/// blocks several correlation lengths long, and the delete-one-block jackknife over them.
///
/// Closely spaced samples of a vibrating object are far from independent, so the textbook error
/// of a least-squares slope (residuals independent) is too small, often by a factor of several.
/// Contiguous blocks much longer than the correlation length are nearly independent; leaving out
/// one block at a time and recomputing the estimate gives B pseudo-replicates whose spread is the
/// estimate's error (Efron's jackknife, applied to blocks as in Kunsch 1989), with B - 1 degrees
/// of freedom for the interval. The same replicates give the covariance of several estimates
/// computed from the same run, which is what combining them needs (statistics.hpp).

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace springs::analysis {

/// A correlation length of the series x [samples]: 1/2 + sum_{t=1}^{W} |rho(t)|, with rho the
/// normalised autocorrelation and W Sokal's automatic window, the smallest W >= c (that sum)
/// (c = 5; Sokal, "Monte Carlo methods in statistical mechanics", 1996). |rho| rather than rho:
/// an oscillating correlation (a vibration) makes the signed sum small while neighbouring
/// samples stay correlated, and the blocks must outlast the oscillation. A series longer than
/// max_points is thinned to every k-th sample first (cost O(max_points W)) and the result scaled
/// by k, which overestimates a length below k: blocks come out longer, never shorter. The window
/// search stops once the sum passes 1/50 of the series (a random walk's never converges): fewer
/// than five blocks of ten lengths is no error estimate either way, and the result is then a
/// lower bound.
inline double correlation_length(const double* x, std::size_t n, std::size_t max_points = 1 << 14) {
  if (n < 4) return 0.5;
  const std::size_t k = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  std::vector<double> y;
  y.reserve(n / k + 1);
  for (std::size_t i = 0; i < n; i += k) y.push_back(x[i]);
  const std::size_t m = y.size();
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(m);
  for (double& v : y) v -= mean;
  double c0 = 0.0;
  for (double v : y) c0 += v * v;
  if (!(c0 > 0.0)) return 0.5 * static_cast<double>(k);
  constexpr double c = 5.0;
  double tau = 0.5;
  const double hopeless = static_cast<double>(m) / 50.0;
  for (std::size_t w = 1; w < m / 2; ++w) {
    double cw = 0.0;
    for (std::size_t i = 0; i + w < m; ++i) cw += y[i] * y[i + w];
    tau += std::abs(cw / c0);
    if (static_cast<double>(w) >= c * tau || tau > hopeless) break;
  }
  return tau * static_cast<double>(k);
}

/// How many blocks a series of n samples with correlation length tau makes: blocks of at least
/// block_lengths x tau samples, at most max_blocks of them. Neighbouring blocks are correlated
/// over about tau samples at their common edge, which the jackknife ignores: blocks L samples
/// long make the variance too small by about 2 tau/L (AR(1): 2 phi/((1 - phi)^2 L) of
/// (1 + phi)/(1 - phi)). L = 10 tau keeps that near 10 % of the variance, 5 % of the error; the
/// coverage tests of tests/analysis/test_block_jackknife.cpp check it (5 tau covered 92 % instead
/// of 95 % there).
inline long block_count(std::size_t n, double tau, double block_lengths = 10.0, long max_blocks = 1000) {
  const double length = std::max(1.0, std::ceil(block_lengths * tau));
  return std::min(max_blocks, static_cast<long>(static_cast<double>(n) / length));
}

/// The sample range [begin, end) of block k of `blocks` nearly equal blocks over n samples.
inline std::size_t block_begin(std::size_t n, long blocks, long k) {
  return static_cast<std::size_t>(static_cast<double>(n) * static_cast<double>(k) / static_cast<double>(blocks));
}

/// The jackknife of M estimates over B blocks.
template <int M>
struct Jackknife {
  long blocks = 0;                 ///< B; the errors have B - 1 degrees of freedom
  Eigen::Matrix<double, M, 1> value = Eigen::Matrix<double, M, 1>::Zero();  ///< the estimates from all the data
  Eigen::Matrix<double, M, M> covariance = Eigen::Matrix<double, M, M>::Zero();  ///< of the estimates
  double error(int i) const { return std::sqrt(std::max(0.0, covariance(i, i))); }
};

/// The delete-one-block jackknife of estimates that are functions of sums: block_sums[k] holds
/// the K sums the estimates need over block k (for a line fit: n, sum x, sum y, sum x^2, sum xy),
/// and estimate(sums) returns the M estimates from the sums of any set of samples. With
/// theta_(k) the estimates without block k and theta_(.) their mean,
///   cov = (B - 1)/B sum_k (theta_(k) - theta_(.)) (theta_(k) - theta_(.))^T.
/// O(B K + B cost(estimate)): each replicate is the total minus one block.
template <int K, class Estimate>
auto block_jackknife(const std::vector<Eigen::Matrix<double, K, 1>>& block_sums, Estimate&& estimate) {
  using Value = decltype(estimate(block_sums.front()));
  constexpr int M = Value::RowsAtCompileTime;
  Jackknife<M> r;
  r.blocks = static_cast<long>(block_sums.size());
  Eigen::Matrix<double, K, 1> total = Eigen::Matrix<double, K, 1>::Zero();
  for (const auto& s : block_sums) total += s;
  r.value = estimate(total);
  if (r.blocks < 2) return r;
  std::vector<Eigen::Matrix<double, M, 1>> replicates;
  replicates.reserve(block_sums.size());
  Eigen::Matrix<double, M, 1> mean = Eigen::Matrix<double, M, 1>::Zero();
  for (const auto& s : block_sums) {
    replicates.push_back(estimate(total - s));
    mean += replicates.back();
  }
  const double b = static_cast<double>(r.blocks);
  mean /= b;
  for (const auto& x : replicates) r.covariance += (x - mean) * (x - mean).transpose();
  r.covariance *= (b - 1.0) / b;
  return r;
}

}  // namespace springs::analysis
