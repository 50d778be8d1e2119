#pragma once
/// \file spring_partition.hpp
/// SpringPartition: how the CSR kernel of SpringForce splits a SpringList's rows over threads so
/// that no two threads write the same row of f.

#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace springs::detail {

/// How the springs are split over threads. Block t owns particles [first[t], first[t+1]) and
/// the springs of their CSR rows, [offsets[first[t]], offsets[first[t+1]]); the blocks are cut
/// so that each holds about the same number of springs. A spring whose second particle lies in a
/// later block is "incoming" there: that block's thread adds -f_ab to its particle, the owner adds
/// +f_ab to its own. So no two threads write the same row of f.
struct SpringPartition {
  std::vector<Index> first;                  ///< threads + 1 particle offsets
  std::vector<std::vector<Index>> incoming;  ///< per block: springs from earlier blocks, ascending
  std::vector<Index> incoming_from;          ///< first particle of each incoming spring, same order

  // The list this partition was built from (see SpringForce::refresh).
  const Index* offsets_data = nullptr;
  const Index* other_data = nullptr;
  std::size_t particle_count = 0;
  std::size_t spring_count = 0;

  bool built_for(const SpringList& list, int threads) const {
    return static_cast<int>(first.size()) == threads + 1 && offsets_data == list.offsets.data() &&
           other_data == list.other.data() && particle_count == list.offsets.size() &&
           spring_count == list.other.size();
  }

  static SpringPartition build(const SpringList& list, int threads) {
    SpringPartition p;
    const Index n = list.particle_count();
    const Index total = list.size();
    p.first.assign(static_cast<std::size_t>(threads) + 1, n);
    p.first[0] = 0;
    Index a = 0;
    for (int t = 1; t < threads; ++t) {
      const Index target = total * t / threads;
      while (a < n && list.offsets[static_cast<std::size_t>(a)] < target) ++a;
      p.first[static_cast<std::size_t>(t)] = a;
    }
    p.incoming.assign(static_cast<std::size_t>(threads), {});
    std::vector<std::vector<Index>> from(static_cast<std::size_t>(threads));
    auto block_of = [&](Index i) {
      return static_cast<std::size_t>(std::upper_bound(p.first.begin(), p.first.end(), i) - p.first.begin()) - 1;
    };
    for (Index i = 0; i < n; ++i) {
      const std::size_t own = block_of(i);
      for (Index k = list.offsets[static_cast<std::size_t>(i)]; k < list.offsets[static_cast<std::size_t>(i) + 1]; ++k) {
        const std::size_t target = block_of(list.other[static_cast<std::size_t>(k)]);
        if (target != own) {
          p.incoming[target].push_back(k);
          from[target].push_back(i);
        }
      }
    }
    p.incoming_from.clear();
    for (auto& f : from) p.incoming_from.insert(p.incoming_from.end(), f.begin(), f.end());
    p.offsets_data = list.offsets.data();
    p.other_data = list.other.data();
    p.particle_count = list.offsets.size();
    p.spring_count = list.other.size();
    return p;
  }

  /// Position of block t's first incoming spring in incoming_from.
  std::size_t incoming_begin(std::size_t t) const {
    std::size_t begin = 0;
    for (std::size_t u = 0; u < t; ++u) begin += incoming[u].size();
    return begin;
  }
};

}  // namespace springs::detail
