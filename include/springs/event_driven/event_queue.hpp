#pragma once
/// \file event_queue.hpp
/// EventQueue: an indexed binary min-heap holding one key (the time of its next event) per
/// particle. Changing a particle's key moves it up or down in O(log N); the earliest is read in
/// O(1). Storage is two index arrays and the keys, allocated once (O(N) memory, no allocation per
/// event). Ties are broken by the smaller particle index, so the order never depends on history.

#include <cassert>
#include <cstdint>
#include <vector>

namespace springs::event_driven {

class EventQueue {
 public:
  EventQueue() = default;

  /// A queue of n particles with every key 0; set the keys with set_key() and rebuild(), or update().
  explicit EventQueue(std::int32_t n) { reset(n); }

  void reset(std::int32_t n) {
    heap_.resize(static_cast<std::size_t>(n));
    position_.resize(static_cast<std::size_t>(n));
    key_.assign(static_cast<std::size_t>(n), 0.0);
    for (std::int32_t i = 0; i < n; ++i) {
      heap_[static_cast<std::size_t>(i)] = i;
      position_[static_cast<std::size_t>(i)] = i;
    }
  }

  std::int32_t size() const { return static_cast<std::int32_t>(heap_.size()); }

  /// The particle with the earliest key, and that key.
  std::int32_t top() const {
    assert(!heap_.empty() && "EventQueue::top on an empty queue");
    return heap_[0];
  }
  double top_key() const { return key_[static_cast<std::size_t>(heap_[0])]; }
  double key(std::int32_t i) const { return key_[static_cast<std::size_t>(i)]; }

  /// Sets particle i's key and restores the heap order: O(log N).
  void update(std::int32_t i, double key) {
    const double old = key_[static_cast<std::size_t>(i)];
    key_[static_cast<std::size_t>(i)] = key;
    const std::int32_t at = position_[static_cast<std::size_t>(i)];
    if (key < old) {
      sift_up(at);
    } else {
      sift_down(at);
    }
  }

  /// Rebuilds the heap order from all keys at once (after setting them with set_key): O(N).
  void set_key(std::int32_t i, double key) { key_[static_cast<std::size_t>(i)] = key; }
  void rebuild() {
    for (std::int32_t at = size() / 2 - 1; at >= 0; --at) sift_down(at);
  }

 private:
  bool before(std::int32_t a, std::int32_t b) const {
    const double ka = key_[static_cast<std::size_t>(a)], kb = key_[static_cast<std::size_t>(b)];
    return ka < kb || (ka == kb && a < b);
  }
  void place(std::int32_t at, std::int32_t particle) {
    heap_[static_cast<std::size_t>(at)] = particle;
    position_[static_cast<std::size_t>(particle)] = at;
  }
  void sift_up(std::int32_t at) {
    const std::int32_t p = heap_[static_cast<std::size_t>(at)];
    while (at > 0) {
      const std::int32_t parent = (at - 1) / 2;
      const std::int32_t q = heap_[static_cast<std::size_t>(parent)];
      if (!before(p, q)) break;
      place(at, q);
      at = parent;
    }
    place(at, p);
  }
  void sift_down(std::int32_t at) {
    const std::int32_t n = size();
    const std::int32_t p = heap_[static_cast<std::size_t>(at)];
    for (;;) {
      std::int32_t child = 2 * at + 1;
      if (child >= n) break;
      const std::int32_t right = child + 1;
      if (right < n && before(heap_[static_cast<std::size_t>(right)], heap_[static_cast<std::size_t>(child)])) child = right;
      const std::int32_t c = heap_[static_cast<std::size_t>(child)];
      if (!before(c, p)) break;
      place(at, c);
      at = child;
    }
    place(at, p);
  }

  std::vector<std::int32_t> heap_;      ///< particle at each heap slot
  std::vector<std::int32_t> position_;  ///< heap slot of each particle
  std::vector<double> key_;             ///< each particle's next event time
};

}  // namespace springs::event_driven
