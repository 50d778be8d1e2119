#pragma once
/// \file spring_list.hpp
/// SpringList: the springs of a system in compressed sparse row (CSR) form.

#include <springs/types.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace springs {

/// One spring as a user describes it (the exercise's spring(n) struct, section 3.9.1).
struct Spring {
  Index from = 0;            ///< first particle
  Index to = 0;              ///< second particle
  double rest_length = 1.0;  ///< rest length L [length], > 0
  double ks = 0.0;           ///< spring constant kappa_s [force/length], >= 0
  double kd = 0.0;           ///< damping constant kappa_d [force time/length], >= 0
};

/// Springs grouped by their first particle (the smaller index): the springs of particle a are
/// [offsets[a], offsets[a+1]); for each, `other` is the second particle (> a) and rest_length,
/// ks, kd its parameters. Setup data only: the force kernels read it, nothing writes it after
/// build().
class SpringList {
 public:
  std::vector<Index> offsets;       ///< N+1 row offsets
  std::vector<Index> other;         ///< second particle of each spring
  std::vector<double> rest_length;  ///< L [length]
  std::vector<double> ks;           ///< kappa_s [force/length]
  std::vector<double> kd;           ///< kappa_d [force time/length]

  SpringList() : offsets(1, 0) {}

  /// Builds the CSR list for `n_particles` particles from `springs`, validating each spring:
  /// indices in range, no self-springs, no duplicates (a-b and b-a are the same spring),
  /// rest length > 0 and finite, ks >= 0, kd >= 0. Throws std::invalid_argument naming the spring.
  static SpringList build(Index n_particles, std::vector<Spring> springs) {
    for (std::size_t s = 0; s < springs.size(); ++s) {
      Spring& sp = springs[s];
      auto fail = [&](const std::string& what) {
        std::ostringstream msg;
        msg << "spring " << s << " (" << sp.from << " -> " << sp.to << "): " << what;
        throw std::invalid_argument(msg.str());
      };
      if (sp.from < 0 || sp.from >= n_particles || sp.to < 0 || sp.to >= n_particles) {
        fail("particle index out of range [0, " + std::to_string(n_particles - 1) + "]");
      }
      if (sp.from == sp.to) fail("connects a particle to itself");
      if (!(sp.rest_length > 0.0) || !std::isfinite(sp.rest_length)) {
        fail("rest length must be > 0 and finite, got " + std::to_string(sp.rest_length));
      }
      if (!(sp.ks >= 0.0) || !std::isfinite(sp.ks)) fail("ks must be >= 0 and finite, got " + std::to_string(sp.ks));
      if (!(sp.kd >= 0.0) || !std::isfinite(sp.kd)) fail("kd must be >= 0 and finite, got " + std::to_string(sp.kd));
      if (sp.from > sp.to) std::swap(sp.from, sp.to);
    }
    std::vector<std::size_t> order(springs.size());
    for (std::size_t s = 0; s < order.size(); ++s) order[s] = s;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::make_pair(springs[a].from, springs[a].to) < std::make_pair(springs[b].from, springs[b].to);
    });
    for (std::size_t k = 1; k < order.size(); ++k) {
      const Spring& prev = springs[order[k - 1]];
      const Spring& cur = springs[order[k]];
      if (prev.from == cur.from && prev.to == cur.to) {
        std::ostringstream msg;
        msg << "spring " << order[k] << " (" << cur.from << " - " << cur.to << "): duplicates spring " << order[k - 1];
        throw std::invalid_argument(msg.str());
      }
    }
    SpringList list;
    list.offsets.assign(static_cast<std::size_t>(n_particles) + 1, 0);
    list.other.reserve(springs.size());
    list.rest_length.reserve(springs.size());
    list.ks.reserve(springs.size());
    list.kd.reserve(springs.size());
    for (std::size_t k : order) {
      const Spring& sp = springs[k];
      ++list.offsets[static_cast<std::size_t>(sp.from) + 1];
      list.other.push_back(sp.to);
      list.rest_length.push_back(sp.rest_length);
      list.ks.push_back(sp.ks);
      list.kd.push_back(sp.kd);
    }
    for (std::size_t a = 0; a + 1 < list.offsets.size(); ++a) list.offsets[a + 1] += list.offsets[a];
    return list;
  }

  /// Number of springs.
  Index size() const { return static_cast<Index>(other.size()); }
  /// Number of particles the list was built for.
  Index particle_count() const { return static_cast<Index>(offsets.size()) - 1; }
  bool empty() const { return other.empty(); }

  /// First particle of spring s (a binary search over the offsets; for tools, not kernels).
  Index from(Index s) const {
    auto it = std::upper_bound(offsets.begin(), offsets.end(), s);
    return static_cast<Index>(it - offsets.begin()) - 1;
  }

  /// The springs as (from, to, parameters) records, in CSR order.
  std::vector<Spring> to_springs() const {
    std::vector<Spring> out;
    out.reserve(other.size());
    for (Index a = 0; a < particle_count(); ++a) {
      for (Index s = offsets[a]; s < offsets[a + 1]; ++s) {
        out.push_back(Spring{a, other[s], rest_length[s], ks[s], kd[s]});
      }
    }
    return out;
  }
};

}  // namespace springs
