#pragma once
/// \file permutation.hpp
/// Reordering arrays in place: new[k] = old[order[k]] for every k, by following the cycles of
/// the permutation, so that no second copy of the array is needed. The event-driven driver uses it
/// to keep particles that are close in space close in memory (HardSphereGas::sort_by_cell).

#include <cstdint>
#include <utility>
#include <vector>

namespace springs::event_driven {

/// Applies new[k] = old[order[k]] to `a` (anything with operator[] and size n = order.size()).
/// `done` is scratch of n flags, resized once. O(n) time, O(1) extra elements.
template <class Array>
void permute_in_place(Array& a, const std::vector<std::int32_t>& order, std::vector<std::uint8_t>& done) {
  const auto n = order.size();
  done.assign(n, 0);
  for (std::size_t start = 0; start < n; ++start) {
    if (done[start]) continue;
    // The cycle start <- order[start] <- order[order[start]] <- ... <- start.
    auto saved = std::move(a[start]);
    std::size_t k = start;
    for (;;) {
      done[k] = 1;
      const auto from = static_cast<std::size_t>(order[k]);
      if (from == start) {
        a[k] = std::move(saved);
        break;
      }
      a[k] = std::move(a[from]);
      k = from;
    }
  }
}

}  // namespace springs::event_driven
