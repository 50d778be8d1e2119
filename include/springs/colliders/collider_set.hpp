#pragma once
/// \file collider_set.hpp
/// ColliderSet<Colliders...>: the contact rules a scene needs, composed at compile time.

#include <springs/particle_system.hpp>

#include <tuple>
#include <type_traits>
#include <utility>

namespace springs {

/// Colliders run after the drift of each step and change x and v of particles in contact
/// (e.g. the reflection of section 3.9.4). Each is a plain struct with
///   void apply(ParticleSystem<Dim>&, double dt)
/// An empty ColliderSet<> (NoColliders) compiles to nothing.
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
};

using NoColliders = ColliderSet<>;

}  // namespace springs
