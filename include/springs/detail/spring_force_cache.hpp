#pragma once
/// \file spring_force_cache.hpp
/// SpringForceCache: what SpringForce derives from its list and thread count (the diagonal form,
/// the CSR partition, the thread pool), and the split of rows into ranges on the diagonal
/// kernel's chunk grid that its threads and the fused leap-frog step share.

#include <springs/detail/spring_diagonals.hpp>
#include <springs/detail/spring_partition.hpp>
#include <springs/detail/thread_pool.hpp>
#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <memory>

namespace springs::detail {

/// What SpringForce derives from its list and thread count: the partition and the thread pool.
/// Copying gives an empty cache (the copy builds its own pool on first use).
struct SpringForceCache {
  SpringPartition partition;
  SpringDiagonals diagonals;
  bool prepared = false;  ///< diagonals.prepare() has run for the current diagonals
  std::unique_ptr<ThreadPool> pool;

  SpringForceCache() = default;
  SpringForceCache(const SpringForceCache&) {}
  SpringForceCache& operator=(const SpringForceCache&) {
    partition = SpringPartition{};
    diagonals = SpringDiagonals{};
    prepared = false;
    pool.reset();
    return *this;
  }
  SpringForceCache(SpringForceCache&&) noexcept = default;
  SpringForceCache& operator=(SpringForceCache&&) noexcept = default;

  /// Builds the diagonal form of `springs` when the list or Dim changed, and its runs. False
  /// when the list does not take the diagonal kernel.
  template <int Dim>
  bool prepare_diagonals(const SpringList& springs) {
    auto& diag = diagonals;
    if (!diag.built_for(springs, Dim)) {
      diag = SpringDiagonals::build(springs, Dim);
      prepared = false;
    }
    if (!diag.usable()) return false;
    if (!prepared) {
      diag.prepare();
      prepared = true;
    }
    return true;
  }

  /// The pool for `parts` threads (made on first use and when the count changes).
  ThreadPool& pool_of(int parts) {
    if (!pool || pool->size() != parts) pool = std::make_unique<ThreadPool>(parts);
    return *pool;
  }
};

/// Start of thread t's rows of n in a split into `parts` ranges on the diagonal kernel's chunk grid.
inline Index diagonal_range_bound(Index n, int t, int parts) {
  if (t >= parts) return n;
  const Index chunk = SpringDiagonals::chunk;
  return n * t / parts / chunk * chunk;
}

/// Every range of the split holds at least `rows` rows.
inline bool diagonal_ranges_hold(Index n, int parts, Index rows) {
  for (int t = 0; t < parts; ++t) {
    if (diagonal_range_bound(n, t + 1, parts) - diagonal_range_bound(n, t, parts) < rows) return false;
  }
  return true;
}

}  // namespace springs::detail
