#pragma once
/// \file collider_set.hpp
/// ColliderSet<Colliders...>: the contact rules a scene needs, composed at compile time.

#include <springs/colliders/contact_rule.hpp>
#include <springs/particle_system.hpp>

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace springs {

namespace detail {

/// Whether collider C reports contact events for the split step (contact_rule.hpp): it has
///   bool splits_steps() const;  void begin_events(double dt);
///   ContactEvent next_event(const ParticleSystem<Dim>&, double h, bool& stuck) const;
///   void resolve_event(ParticleSystem<Dim>&, const ContactEvent&);
///   void resolve_rest(ParticleSystem<Dim>&, double left, bool cut);
template <class C, int Dim, class = void>
struct HasContactEvents : std::false_type {};
template <class C, int Dim>
struct HasContactEvents<C, Dim,
                        std::void_t<decltype(std::declval<const C&>().next_event(
                            std::declval<const ParticleSystem<Dim>&>(), 0.0, std::declval<bool&>()))>>
    : std::true_type {};

}  // namespace detail

/// Colliders run after the drift of each step and change x and v of particles in contact
/// (e.g. the reflection of section 3.9.4). Each is a plain struct with
///   void apply(ParticleSystem<Dim>&, double dt)
/// An empty ColliderSet<> (NoColliders) compiles to nothing. Colliders with contact events
/// (detail::HasContactEvents) whose rule is split-step make leap-frog split its steps at their
/// contacts (integrators/split_step.hpp); the set passes the events between them and it, and
/// runs the other members' apply() after such a step's last drift.
template <class... Colliders>
struct ColliderSet {
  std::tuple<Colliders...> members;

  ColliderSet() = default;
  /// Takes one object per member, in order (with no members, use the default constructor).
  template <class... Args, class = std::enable_if_t<(sizeof...(Args) > 0)>>
  explicit ColliderSet(Args... args) : members(std::move(args)...) {}

  template <int Dim>
  void apply(ParticleSystem<Dim>& s, double dt) {
    std::apply([&](auto&... c) { (c.apply(s, dt), ...); }, members);
  }

  template <class T>
  T& get() {
    return std::get<T>(members);
  }
  template <class T>
  const T& get() const {
    return std::get<T>(members);
  }

  /// Whether some member asks for steps split at its contacts (a run-time choice of its rule).
  template <int Dim>
  bool splits_steps() const {
    bool any = false;
    visit([&](const auto& c, auto) {
      if constexpr (detail::HasContactEvents<std::decay_t<decltype(c)>, Dim>::value) any = any || c.splits_steps();
    });
    return any;
  }

  /// A split step of length dt begins: every member with events restarts its per-step counts.
  template <int Dim>
  void begin_events(double dt) {
    visit([&](auto& c, auto) {
      if constexpr (detail::HasContactEvents<std::decay_t<decltype(c)>, Dim>::value) c.begin_events(dt);
    });
  }

  /// The earliest contact within the sub-step of length h over the members with events (on a
  /// tie the first member's), its `member` set; `stuck` as the members report it.
  template <int Dim>
  ContactEvent next_event(const ParticleSystem<Dim>& s, double h, bool& stuck) const {
    ContactEvent first;
    visit([&](const auto& c, auto index) {
      if constexpr (detail::HasContactEvents<std::decay_t<decltype(c)>, Dim>::value) {
        ContactEvent e = c.next_event(s, h, stuck);
        e.member = decltype(index)::value;
        first.keep_earlier(e);
      }
    });
    return first;
  }

  /// Resolves event e in the member that reported it.
  template <int Dim>
  void resolve_event(ParticleSystem<Dim>& s, const ContactEvent& e) {
    visit([&](auto& c, auto index) {
      if constexpr (detail::HasContactEvents<std::decay_t<decltype(c)>, Dim>::value) {
        if (decltype(index)::value == e.member) c.resolve_event(s, e);
      }
    });
  }

  /// After a split step's last drift, of length `left`: when the step was cut short
  /// (`fallback`), the members with events resolve the rest (resolve_rest; `cut_member` is the
  /// one whose contact was cut off, or -1); the members without events run their apply().
  template <int Dim>
  void finish_split_step(ParticleSystem<Dim>& s, double dt, double left, bool fallback, int cut_member) {
    visit([&](auto& c, auto index) {
      if constexpr (detail::HasContactEvents<std::decay_t<decltype(c)>, Dim>::value) {
        if (fallback) c.resolve_rest(s, left, decltype(index)::value == cut_member);
      } else {
        c.apply(s, dt);
      }
    });
  }

 private:
  /// fn(member, std::integral_constant<int, index>) for every member, in order.
  template <class Fn>
  void visit(Fn&& fn) {
    visit_indexed(members, fn, std::index_sequence_for<Colliders...>{});
  }
  template <class Fn>
  void visit(Fn&& fn) const {
    visit_indexed(members, fn, std::index_sequence_for<Colliders...>{});
  }
  template <class Tuple, class Fn, std::size_t... I>
  static void visit_indexed(Tuple& t, Fn& fn, std::index_sequence<I...>) {
    (fn(std::get<I>(t), std::integral_constant<int, static_cast<int>(I)>{}), ...);
  }
};

using NoColliders = ColliderSet<>;

}  // namespace springs
