#pragma once
/// \file statistics.hpp
/// Statistics of samples: the mean with its standard error, block means.

#include <numeric>
#include <cmath>
#include <cstddef>
#include <vector>

namespace springs::analysis {

/// Mean and standard error of the mean of independent samples.
struct MeanError {
  double mean = 0.0;
  double error = 0.0;
};
inline MeanError mean_and_error(const std::vector<double>& x) {
  MeanError r;
  const auto n = static_cast<double>(x.size());
  if (x.empty()) return r;
  r.mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  if (x.size() < 2) return r;
  double ss = 0.0;
  for (double v : x) ss += (v - r.mean) * (v - r.mean);
  r.error = std::sqrt(ss / (n - 1.0) / n);
  return r;
}

/// Block means of pairs of blocks (blocks twice as long), to check that blocks are independent.
inline std::vector<double> merge_pairs(const std::vector<double>& x) {
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < x.size(); k += 2) out.push_back(0.5 * (x[k] + x[k + 1]));
  return out;
}

}  // namespace springs::analysis
