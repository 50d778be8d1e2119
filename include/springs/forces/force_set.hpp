#pragma once
/// \file force_set.hpp
/// ForceSet<Forces...>: the forces a scene needs, composed at compile time.

#include <springs/energies.hpp>
#include <springs/particle_system.hpp>

#include <tuple>
#include <type_traits>
#include <utility>

namespace springs {

/// Eq. (7): f_a = sum of every force term acting on a. A scene lists only the terms it uses, so
/// a scene without gravity has no gravity code in its step. Each term is a plain struct with
///   void accumulate(const ParticleSystem<Dim>&, Matrix<Dim>& f)   (adds its force to f)
///   void add_energy(const ParticleSystem<Dim>&, Energies&) const  (adds its potential, if any)
namespace detail {
template <class F, class = void>
struct drives : std::false_type {};
template <class F>
struct drives<F, std::void_t<decltype(std::declval<const F&>().driving_force_bound())>> : std::true_type {};
}  // namespace detail

/// F's driving_force_bound() if it has one (a driving term, or a ForceSet), else 0 [force].
template <class F>
double term_driving_force_bound(const F& term) {
  if constexpr (detail::drives<F>::value) {
    return term.driving_force_bound();
  } else {
    return 0.0;
  }
}

template <class... Forces>
struct ForceSet {
  std::tuple<Forces...> terms;

  ForceSet() = default;
  /// Takes one object per member, in order (with no members, use the default constructor).
  template <class... Args, class = std::enable_if_t<(sizeof...(Args) > 0)>>
  explicit ForceSet(Args... args) : terms(std::move(args)...) {}

  /// Sets f to the total force (Eq. 7) at the system's current x and v.
  template <int Dim>
  void compute(const ParticleSystem<Dim>& s, Matrix<Dim>& f) {
    f.setZero();
    std::apply([&](auto&... term) { (term.accumulate(s, f), ...); }, terms);
  }

  /// Adds every term's potential energy to e (kinetic energy is the caller's: it needs the
  /// velocity at the same instant as x, see Integrator::synchronized_velocity).
  template <int Dim>
  void add_energy(const ParticleSystem<Dim>& s, Energies& e) const {
    std::apply([&](const auto&... term) { (term.add_energy(s, e), ...); }, terms);
  }

  /// The largest force component [force] the driving terms (those with driving_force_bound(),
  /// such as RandomForce) can exert on one particle, summed over them: the bound on the work a
  /// run's EnergyGuard allows. 0 when no term drives the system.
  double driving_force_bound() const {
    double bound = 0.0;
    std::apply([&](const auto&... term) { ((bound += term_driving_force_bound(term)), ...); }, terms);
    return bound;
  }

  template <class T>
  T& get() {
    return std::get<T>(terms);
  }
  template <class T>
  const T& get() const {
    return std::get<T>(terms);
  }
};

}  // namespace springs
