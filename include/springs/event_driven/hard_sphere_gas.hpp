#pragma once
/// \file hard_sphere_gas.hpp
/// HardSphereGas<Dim>: the event-driven driver of a gas of elastic hard spheres in a box
/// (bonus exercise 3, section 3.8). Between collisions nothing acts, so every sphere flies
/// straight and the exact method jumps from one contact to the next: there is no time step.
/// SI units throughout this scene: m, s, kg, J.
///
/// How it works (after Lubachevsky's one-event-per-particle scheme, as in most event-driven MD):
/// - Every particle stores its position at its own last-update time t_i ("delayed states"), so an
///   event touches only the particles in it; its position at time t is x_i + v_i (t - t_i). The
///   state an event reads of each candidate partner (x, t_i, v, collision counter) is one 64-byte
///   record, one cache line.
/// - Every particle holds one scheduled event, the earliest of: its predicted contact with a
///   sphere in its own or an adjacent cell of a CellList, a contact with one of the 2 Dim walls,
///   or the crossing into the next cell. An EventQueue (a calendar queue: a small heap of the
///   current block of time, unsorted lists for the later blocks) gives the earliest; most new
///   event times go to a later block, an O(1) list insertion. The queue holds exactly N entries
///   whatever happens.
/// - A pair prediction records the partner's collision counter; when the partner has collided
///   since, the event is stale and the particle's contact is predicted anew (invalidation
///   counters). Every particle that changes velocity rescans its 3^Dim cells, so the earliest true
///   event is always in some particle's slot.
/// - A cell crossing changes no velocity, so a current prediction stays valid: the particle only
///   scans the 3^(Dim-1) cells that have just become adjacent (Rapaport's scheme).
/// - The particles are stored in the order of their cells, re-sorted every few N events as the gas
///   mixes, so that the neighbours an event reads lie close together in memory.
/// - At N = 10^5 the state (190-210 bytes a particle) is far larger than the caches, so an event
///   is bound by the latency of its cache misses. An event therefore gathers the candidates'
///   indices first and prefetches their records before testing them (the misses overlap), and
///   prefetches the records of the likely next event (the queue's runner-up) before its own work.
/// Memory is O(N), and after construction no event allocates.

#include <springs/event_driven/box.hpp>
#include <springs/event_driven/cell_list.hpp>
#include <springs/event_driven/collision_time.hpp>
#include <springs/event_driven/event_queue.hpp>
#include <springs/event_driven/permutation.hpp>
#include <springs/interrupt.hpp>
#include <springs/particle_system.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::event_driven {

enum class EventKind : std::uint8_t {
  none,  ///< nothing ahead (a particle at rest in a static box)
  pair,  ///< two spheres touch
  wall,  ///< a sphere touches a wall
  cell,  ///< a centre crosses into the next cell (bookkeeping, no physics)
  stale  ///< a scheduled pair event whose partner had collided since; only rescheduled
};

/// One processed event: its time [s], kind, the particle, and the partner (pair), wall index
/// k = 2 axis + (0 lower | 1 upper) (wall) or axis (cell).
struct Event {
  double time = 0.0;
  EventKind kind = EventKind::none;
  std::int32_t particle = -1;
  std::int32_t other = -1;
};

/// Running totals, from the start of the run.
template <int Dim>
struct GasTally {
  std::int64_t pair_collisions = 0;
  std::int64_t wall_collisions = 0;
  std::int64_t cell_crossings = 0;
  std::int64_t stale_events = 0;
  std::int64_t pair_tests = 0;                 ///< candidate pairs whose contact time was computed (cost, not events)
  std::array<double, 2 * Dim> wall_impulse{};  ///< momentum delivered to each wall along its outward normal [kg m/s]
  std::array<double, 2 * Dim> wall_work{};     ///< work each wall did on the gas [J] (0 for static walls)
  double pair_virial = 0.0;                    ///< sum over pair collisions of r_ij . J_i [kg m^2/s] (J_i the impulse on i)
  std::int64_t events() const { return pair_collisions + wall_collisions + cell_crossings + stale_events; }
};

template <int Dim>
class HardSphereGas {
 public:
  using VectorType = Vector<Dim>;
  using MatrixType = Matrix<Dim>;

  /// The most cells of the cell list per particle (fewer when a cell would be narrower than 2 r),
  /// and in a dilute gas (fewer than dilute_centres centres per sigma^Dim of the box at the start).
  static constexpr std::int64_t cells_per_particle = 4;
  static constexpr std::int64_t dilute_cells_per_particle = 2;
  static constexpr double dilute_centres = 0.02;
  /// Events between two re-sorts of the particles' storage by cell, per particle.
  static constexpr std::int64_t sort_interval_per_particle = 8;

  /// A gas of the spheres in `system` (positions and velocities at time t0, per-particle masses),
  /// each of radius `radius` [m], in `box`. Throws std::invalid_argument when a sphere pokes
  /// through a wall or two spheres overlap at t0.
  HardSphereGas(const ParticleSystem<Dim>& system, double radius, const Box<Dim>& box, double t0 = 0.0)
      : mass_(system.mass), inverse_mass_(system.inverse_mass), radius_(radius), sigma_(2.0 * radius), box_(box), time_(t0) {
    if (!(radius > 0.0) || !std::isfinite(radius)) {
      throw std::invalid_argument("HardSphereGas: the radius must be positive, got " + std::to_string(radius));
    }
    const auto n = static_cast<std::int32_t>(system.size());
    if (system.first_non_finite() >= 0) throw std::invalid_argument("HardSphereGas: non-finite position or velocity");
    for (std::int32_t i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) {
        const double x = system.x(i, d);
        if (x - radius < box_.lower_at(d, t0) || x + radius > box_.upper_at(d, t0)) {
          throw std::invalid_argument("HardSphereGas: sphere " + std::to_string(i) + " is not inside the box at the start");
        }
      }
    }
    if (n > 0) {
      common_mass_ = mass_[0];
      common_inverse_mass_ = inverse_mass_[0];
      equal_masses_ = (mass_.array() == common_mass_).all() && (inverse_mass_.array() == common_inverse_mass_).all();
    }
    particles_.resize(static_cast<std::size_t>(n));
    id_.resize(static_cast<std::size_t>(n));
    slot_.resize(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) {
      Particle& p = particles_[static_cast<std::size_t>(i)];
      p.x = system.x.row(i);
      p.v = system.v.row(i);
      p.t = t0;
      p.counter = 0;
      p.kind = EventKind::none;
      p.what = 0;
      id_[static_cast<std::size_t>(i)] = slot_[static_cast<std::size_t>(i)] = i;
    }
    plans_.assign(static_cast<std::size_t>(n), Plan{});
    candidates_.assign(static_cast<std::size_t>(n) + 1, -1);  // a scan meets at most the n - 1 others (cell_list.hpp)
    // The cells cover the box at the start and are at least one contact distance wide (plus a
    // relative 1e-9 so that round-off never makes them narrower), and there are at most
    // cells_per_particle of them per particle. A dense gas (packing 0.3) so gets cells one
    // diameter wide, the narrowest allowed, with 0.57 centres in each on average; at packing 0.1
    // the second limit binds: 1/4 centre per cell. More cells mean fewer candidate pairs per scan
    // but more crossings; 4 was the best of 0.5 ... 8 at N = 10^5 at packing 0.1. A dilute gas
    // (below about packing 0.01 in 3D: n sigma^3 = 6 eta / pi < 0.02) crosses dozens of cells
    // per collision, and there 2 cells per particle gave 10-29 % more collisions/s than 4 at
    // N = 10^4 ... 10^6 (docs/performance.md). Spheres that a growing box lets past the grid stay
    // in its edge cells, which is still correct.
    VectorType lower, upper;
    double volume = 1.0;
    for (int d = 0; d < Dim; ++d) {
      lower[d] = box_.lower_at(d, t0);
      upper[d] = box_.upper_at(d, t0);
      volume *= (upper[d] - lower[d]) / sigma_;
    }
    for (int d = 0; d < Dim; ++d) {
      static_walls_[static_cast<std::size_t>(d)] = box_.lower_velocity[d] == 0.0 && box_.upper_velocity[d] == 0.0;
    }
    const bool dilute = static_cast<double>(n) < dilute_centres * volume;
    const std::int64_t per_particle = dilute ? dilute_cells_per_particle : cells_per_particle;
    cells_ = CellList<Dim>(lower, upper, sigma_ * (1.0 + 1e-9), std::max<std::int64_t>(per_particle * n, 1), n);
    for (std::int32_t i = 0; i < n; ++i) cells_.insert(i, cells_.cell_of(particles_[static_cast<std::size_t>(i)].x));
    // The set-up of 10^7 spheres takes tens of seconds: a signal ends it (Interrupted) within a
    // fraction of one, checked every set_up_check items.
    constexpr std::int32_t set_up_check = 1 << 14;
    for (std::int32_t i = 0; i < n; ++i) {
      if (i % set_up_check == 0) throw_if_interrupted();
      const std::size_t count = cells_.gather_neighbours(i, candidates_.data());
      for (std::size_t k = 0; k < count; ++k) {
        const std::int32_t j = candidates_[k];
        if ((particles_[static_cast<std::size_t>(i)].x - particles_[static_cast<std::size_t>(j)].x).squaredNorm() < sigma_ * sigma_) {
          throw std::invalid_argument("HardSphereGas: spheres " + std::to_string(std::min(i, j)) + " and " +
                                      std::to_string(std::max(i, j)) + " overlap at the start");
        }
      }
    }
    queue_.reset(n);
    sort_by_cell();  // before any plan exists: only the storage order changes
    for (std::int32_t k = 0; k < n; ++k) {
      if (k % set_up_check == 0) throw_if_interrupted();
      find_pair(k);
      queue_.set_key(k, schedule(k));
    }
    queue_.rebuild();
  }

  std::int32_t size() const { return static_cast<std::int32_t>(particles_.size()); }
  double radius() const { return radius_; }
  double time() const { return time_; }
  const Box<Dim>& box() const { return box_; }
  const GasTally<Dim>& tally() const { return tally_; }
  const EventQueue& queue() const { return queue_; }
  const CellList<Dim>& cells() const { return cells_; }

  /// The state at time(): positions, velocities and masses (forces zero), built on each call: O(N).
  ParticleSystem<Dim> system() const {
    ParticleSystem<Dim> s(size());
    for (std::int32_t i = 0; i < size(); ++i) {
      s.x.row(i) = position(i);
      s.v.row(i) = velocity(i);
      s.mass[i] = mass_[slot(i)];
      s.inverse_mass[i] = inverse_mass_[slot(i)];
    }
    return s;
  }

  /// Position of particle i at time() [m].
  VectorType position(std::int32_t i) const { return position_at(slot(i)); }

  /// Velocity of particle i [m/s] (constant between its collisions).
  const VectorType& velocity(std::int32_t i) const { return particles_[static_cast<std::size_t>(slot(i))].v; }

  /// Every position at time() into `out` (resized once) [m].
  void positions(MatrixType& out) const {
    out.resize(size(), Dim);
    for (std::int32_t i = 0; i < size(); ++i) out.row(i) = position(i);
  }

  /// Moves every stored position to time(): O(N). Changes nothing physical.
  void synchronize() {
    for (std::int32_t k = 0; k < size(); ++k) advance_particle(k);
  }

  /// Total kinetic energy  E_k = sum m v^2 / 2  [J]: O(N).
  double kinetic_energy() const {
    double e = 0.0;
    for (std::int32_t k = 0; k < size(); ++k) e += mass_[k] * particles_[static_cast<std::size_t>(k)].v.squaredNorm();
    return 0.5 * e;
  }

  /// Time of the next scheduled queue entry [s] (may be stale or a cell crossing).
  double next_event_time() const { return size() > 0 ? queue_.top_key() : never; }

  /// Processes the earliest queue entry, whatever its kind, and returns it (particles by the
  /// index they have in the ParticleSystem the gas was made from).
  Event process_next() {
    if (size() > 0 && ++events_since_sort_ > sort_interval_per_particle * size()) sort_by_cell();
    const std::int32_t i = queue_.top();
    // The next event is most likely the runner-up's (this particle's next event is usually
    // later): start loading its records now, so that they arrive while this event is processed
    // instead of after it.
    if (const std::int32_t r = queue_.runner_up(); r >= 0) {
      __builtin_prefetch(&plans_[static_cast<std::size_t>(r)]);
      __builtin_prefetch(&particles_[static_cast<std::size_t>(r)]);
      cells_.prefetch(r);
    }
    Plan& plan = plans_[static_cast<std::size_t>(i)];
    const Particle& p = particles_[static_cast<std::size_t>(i)];
    const std::int32_t other = p.kind == EventKind::pair ? plan.partner : p.kind == EventKind::none ? -1 : p.what;
    Event e{queue_.top_key(), p.kind, i, other};
    if (e.kind == EventKind::none) return named(e);  // nothing will ever happen
    time_ = e.time;
    switch (e.kind) {
      case EventKind::pair: {
        const std::int32_t j = e.other;
        if (!pair_is_current(plan)) {
          e.kind = EventKind::stale;
          ++tally_.stale_events;
          find_pair(i);
          queue_.update(i, schedule(i));
          break;
        }
        collide_pair(i, j);
        find_pair(i);
        queue_.update(i, schedule(i));
        find_pair(j);
        queue_.update(j, schedule(j));
        break;
      }
      case EventKind::wall:
        collide_wall(i, e.other);
        find_pair(i);
        queue_.update(i, schedule(i));
        break;
      case EventKind::cell: {
        const int d = e.other;
        const int step = particles_[static_cast<std::size_t>(i)].v[d] > 0.0 ? 1 : -1;
        cells_.shift(i, d, step);
        ++tally_.cell_crossings;
        // The velocity is unchanged, so a current pair prediction (or the prediction of none)
        // still holds; only the layer of cells that has just become adjacent can hold an earlier
        // contact.
        if (plan.partner < 0 || pair_is_current(plan)) {
          consider_pairs(i, cells_.gather_new_neighbours(i, d, step, candidates_.data()));
        } else {
          find_pair(i);
        }
        queue_.update(i, schedule(i));
        break;
      }
      default: break;
    }
    return named(e);
  }

  /// Processes queue entries up to and including the next pair or wall collision; returns it
  /// (kind none if nothing will ever collide).
  Event next_collision() {
    for (;;) {
      const Event e = process_next();
      if (e.kind == EventKind::pair || e.kind == EventKind::wall || e.kind == EventKind::none) return e;
    }
  }

  /// Processes every event up to time t [s] and sets time() = t. Returns the events processed.
  std::int64_t advance_to(double t) {
    std::int64_t count = 0;
    while (size() > 0 && queue_.top_key() <= t) {
      if (process_next().kind == EventKind::none) break;
      ++count;
    }
    time_ = std::max(time_, t);
    return count;
  }

  /// Processes at most max_events of the events up to time t [s]. Returns true, with time() = t,
  /// when none is left before t; false when it stopped short (call again to go on). A caller
  /// that must react within a bounded wall time (a stop request) advances in such chunks.
  bool advance_toward(double t, std::int64_t max_events) {
    for (std::int64_t count = 0; count < max_events; ++count) {
      if (size() == 0 || queue_.top_key() > t || process_next().kind == EventKind::none) {
        time_ = std::max(time_, t);
        return true;
      }
    }
    if (size() > 0 && queue_.top_key() <= t) return false;
    time_ = std::max(time_, t);
    return true;
  }

  /// Heap memory held by the driver, state and scratch included [bytes].
  std::size_t memory_bytes() const {
    return particles_.capacity() * sizeof(Particle) + plans_.capacity() * sizeof(Plan) +
           static_cast<std::size_t>(mass_.size() + inverse_mass_.size()) * sizeof(double) +
           (id_.capacity() + slot_.capacity() + order_.capacity() + new_slot_.capacity() + candidates_.capacity()) *
               sizeof(std::int32_t) +
           done_.capacity() + queue_.memory_bytes() + cells_.memory_bytes();
  }

 private:
  /// The state an event reads of every candidate partner, in one 64-byte cache line (3D):
  /// the position x at the particle's own last-update time t ("delayed state"), its velocity,
  /// and its collision counter (which invalidates the partners' predictions). The line's spare
  /// bytes hold the kind of the particle's scheduled event and its wall (k) or axis; the event's
  /// time is its key in the queue, and a pair event's partner is the plan's.
  struct alignas(64) Particle {
    VectorType x;
    double t;
    VectorType v;
    std::uint32_t counter;
    EventKind kind;
    std::uint8_t what;
  };

  /// A particle's earliest predicted pair contact: its absolute time, the partner and the
  /// partner's collision counter then (16 bytes, four to a cache line).
  struct Plan {
    double pair_time = never;
    std::int32_t partner = -1;
    std::uint32_t partner_counter = 0;
  };

  // Inside, particles are numbered by their place in storage (k), which sort_by_cell() changes;
  // id_[k] is the particle's index in the ParticleSystem the gas was made from (i), slot_ the
  // inverse.
  std::int32_t slot(std::int32_t i) const { return slot_[static_cast<std::size_t>(i)]; }
  Event named(Event e) const {
    e.particle = id_[static_cast<std::size_t>(e.particle)];
    if (e.kind == EventKind::pair || e.kind == EventKind::stale) e.other = id_[static_cast<std::size_t>(e.other)];
    return e;
  }

  /// Renumbers the particles in the order of the cells they are in, so that the neighbours an
  /// event scans lie close together in memory (the gas mixes, so this is redone every
  /// sort_interval_per_particle N events: O(N) each time, O(1) per event). Changes nothing
  /// physical; ties between exactly simultaneous events may be broken in another order.
  void sort_by_cell() {
    events_since_sort_ = 0;
    const auto n = static_cast<std::size_t>(size());
    cells_.order_by_cell(order_);
    new_slot_.resize(n);
    for (std::size_t k = 0; k < n; ++k) new_slot_[static_cast<std::size_t>(order_[k])] = static_cast<std::int32_t>(k);
    permute_in_place(particles_, order_, done_);
    permute_in_place(plans_, order_, done_);
    permute_in_place(mass_, order_, done_);
    permute_in_place(inverse_mass_, order_, done_);
    permute_in_place(id_, order_, done_);
    for (std::size_t k = 0; k < n; ++k) {
      slot_[static_cast<std::size_t>(id_[k])] = static_cast<std::int32_t>(k);
      Plan& plan = plans_[k];
      if (plan.partner >= 0) plan.partner = new_slot_[static_cast<std::size_t>(plan.partner)];
    }
    cells_.relabel(order_, done_);
    queue_.relabel(new_slot_);
  }

  VectorType position_at(std::int32_t k) const {
    const Particle& p = particles_[static_cast<std::size_t>(k)];
    return p.x + p.v * (time_ - p.t);
  }

  /// Mass and inverse mass of stored particle k. In a gas of one mass (the exercise's air) a
  /// collision reads them from two scalars instead of two more cache lines of the arrays.
  double mass_of(std::int32_t k) const { return equal_masses_ ? common_mass_ : mass_[k]; }
  double inverse_mass_of(std::int32_t k) const { return equal_masses_ ? common_inverse_mass_ : inverse_mass_[k]; }

  bool pair_is_current(const Plan& plan) const {
    return plan.partner >= 0 && particles_[static_cast<std::size_t>(plan.partner)].counter == plan.partner_counter;
  }

  void advance_particle(std::int32_t k) {
    Particle& p = particles_[static_cast<std::size_t>(k)];
    if (p.t != time_) {
      p.x += p.v * (time_ - p.t);
      p.t = time_;
    }
  }

  /// Elastic pair collision at time(): the normal components exchange (collision_time.hpp).
  void collide_pair(std::int32_t i, std::int32_t j) {
    advance_particle(i);
    advance_particle(j);
    Particle& a = particles_[static_cast<std::size_t>(i)];
    Particle& b = particles_[static_cast<std::size_t>(j)];
    const VectorType dr = a.x - b.x;
    const VectorType n = dr / dr.norm();
    const VectorType dv = a.v - b.v;
    const VectorType impulse = elastic_pair_impulse<Dim>(n, dv, mass_of(i), mass_of(j));
    a.v += impulse * inverse_mass_of(i);
    b.v -= impulse * inverse_mass_of(j);
    tally_.pair_virial += dr.dot(impulse);
    ++tally_.pair_collisions;
    ++a.counter;
    ++b.counter;
  }

  /// Reflection off wall k moving at w: v_perp -> 2 w - v_perp (collision_time.hpp).
  void collide_wall(std::int32_t i, int k) {
    advance_particle(i);
    Particle& p = particles_[static_cast<std::size_t>(i)];
    const int d = k / 2;
    const double w = box_.wall_velocity(k);
    const double before = p.v[d];
    const double after = reflect_off_moving_wall(before, w);
    const double m = mass_of(i);
    p.v[d] = after;
    // Outward normal: -e_d for the lower wall, +e_d for the upper one.
    tally_.wall_impulse[static_cast<std::size_t>(k)] += (k % 2 ? 1.0 : -1.0) * m * (before - after);
    tally_.wall_work[static_cast<std::size_t>(k)] += 0.5 * m * (after * after - before * before);
    ++tally_.wall_collisions;
    ++p.counter;
  }

  /// Tests the `count` candidates gathered into candidates_ for a contact with i, keeping in
  /// i's plan the earliest found if it comes before the one there. The candidates' records are
  /// prefetched first, so that their cache misses overlap instead of queueing behind each other
  /// and behind the branches of the contact-time tests.
  void consider_pairs(std::int32_t i, std::size_t count) {
    const std::int32_t* candidates = candidates_.data();
    for (std::size_t k = 0; k < count; ++k) __builtin_prefetch(&particles_[static_cast<std::size_t>(candidates[k])]);
    Plan& plan = plans_[static_cast<std::size_t>(i)];
    const VectorType x = position_at(i);
    const VectorType v = particles_[static_cast<std::size_t>(i)].v;
    for (std::size_t k = 0; k < count; ++k) {
      const std::int32_t j = candidates[k];
      const Particle& b = particles_[static_cast<std::size_t>(j)];
      // Only contacts before the one already predicted matter (the 1e-12 keeps exact ties).
      const double horizon = (plan.pair_time - time_) * (1.0 + 1e-12);
      const double t = time_ + pair_contact_time<Dim>(x - (b.x + b.v * (time_ - b.t)), v - b.v, sigma_, horizon);
      if (t < plan.pair_time) {
        plan.pair_time = t;
        plan.partner = j;
        plan.partner_counter = b.counter;
      }
    }
    tally_.pair_tests += static_cast<std::int64_t>(count);
  }

  /// Predicts i's earliest contact with a sphere in its own or an adjacent cell, from time().
  void find_pair(std::int32_t i) {
    Plan& plan = plans_[static_cast<std::size_t>(i)];
    plan.pair_time = never;
    plan.partner = -1;
    consider_pairs(i, cells_.gather_neighbours(i, candidates_.data()));
  }

  /// Schedules i's earliest event from time(): its predicted pair contact, a wall or the next
  /// cell crossing. Stores its kind and wall or axis, and returns its time (the queue's key).
  double schedule(std::int32_t i) {
    Plan& plan = plans_[static_cast<std::size_t>(i)];
    const VectorType x = position_at(i);
    const VectorType& v = particles_[static_cast<std::size_t>(i)].v;
    double best = never;
    EventKind kind = EventKind::none;
    std::int32_t other = -1;
    for (int d = 0; d < Dim; ++d) {
      const auto c = cells_.coords(i)[static_cast<std::size_t>(d)];
      // The centre reaches the lower wall at lower_d + r and the upper one at upper_d - r. Static
      // walls are the grid's outer faces, and a cell is wider than r, so a centre moving towards
      // one crosses into the next cell strictly before it can touch the wall unless it is in the
      // last cell that way: only then is the wall's time computed (the result is the same).
      const bool lower_reachable = !static_walls_[static_cast<std::size_t>(d)] || (v[d] < 0.0 && c == 0);
      const bool upper_reachable = !static_walls_[static_cast<std::size_t>(d)] || (v[d] > 0.0 && c + 1 == cells_.cells_per_axis(d));
      if (lower_reachable) {
        const double t_lower = plane_contact_time(x[d] - (box_.lower_at(d, time_) + radius_), box_.lower_velocity[d] - v[d]);
        if (t_lower < best) best = t_lower, kind = EventKind::wall, other = 2 * d;
      }
      if (upper_reachable) {
        const double t_upper = plane_contact_time(box_.upper_at(d, time_) - radius_ - x[d], v[d] - box_.upper_velocity[d]);
        if (t_upper < best) best = t_upper, kind = EventKind::wall, other = 2 * d + 1;
      }
      double t_cell = never;
      if (v[d] > 0.0 && c + 1 < cells_.cells_per_axis(d)) {
        t_cell = std::max(0.0, (cells_.cell_upper(i, d) - x[d]) / v[d]);
      } else if (v[d] < 0.0 && c > 0) {
        t_cell = std::max(0.0, (cells_.cell_lower(i, d) - x[d]) / v[d]);
      }
      if (t_cell < best) best = t_cell, kind = EventKind::cell, other = d;
    }
    best += time_;
    if (plan.pair_time < best) best = plan.pair_time, kind = EventKind::pair, other = plan.partner;
    Particle& p = particles_[static_cast<std::size_t>(i)];
    p.kind = kind;
    p.what = static_cast<std::uint8_t>(kind == EventKind::pair ? 0 : other);
    return best;
  }

  std::vector<Particle> particles_;  ///< the hot state, in storage order
  std::vector<Plan> plans_;          ///< each particle's scheduled event
  ScalarArray mass_;                 ///< masses [kg]
  ScalarArray inverse_mass_;         ///< 1 / mass [1/kg]
  std::vector<std::int32_t> id_;     ///< each stored particle's index in the original system
  std::vector<std::int32_t> slot_;   ///< each original particle's place in storage
  bool equal_masses_ = false;  ///< every particle has the mass common_mass_
  double common_mass_ = 0.0, common_inverse_mass_ = 0.0;  ///< [kg], [1/kg]
  double radius_;
  double sigma_;  ///< contact distance 2 r [m]
  Box<Dim> box_;
  std::array<bool, Dim> static_walls_{};  ///< both walls of the axis at rest (the grid's outer faces)
  double time_;
  CellList<Dim> cells_;
  EventQueue queue_;
  GasTally<Dim> tally_;
  std::int64_t events_since_sort_ = 0;
  std::vector<std::int32_t> order_, new_slot_;  ///< sort_by_cell scratch, allocated once
  std::vector<std::uint8_t> done_;              ///< permutation scratch
  std::vector<std::int32_t> candidates_;        ///< consider_pairs scratch: the neighbours of one scan
};

}  // namespace springs::event_driven
