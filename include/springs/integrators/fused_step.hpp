#pragma once
/// \file fused_step.hpp
/// The leap-frog step fused with the spring force's diagonal kernel into one sweep over memory
/// (fused_leapfrog_step), and FusedLeapFrog<Model>: whether a model's leap-frog step can run so,
/// decided at compile time from its forces and colliders.

#include <springs/colliders/collider_set.hpp>
#include <springs/detail/spring_diagonals.hpp>
#include <springs/detail/spring_force_cache.hpp>
#include <springs/detail/spring_pack.hpp>
#include <springs/detail/thread_pool.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>
#include <springs/particle_system.hpp>

#include <algorithm>
#include <cassert>
#include <tuple>
#include <type_traits>
#include <utility>

/// [[gnu::flatten]] where it pays: an optimised build without AddressSanitizer. It is a speed
/// hint only; flattening ASan-instrumented code into one function cost minutes of compile time
/// per translation unit (tests/integrators/test_fused_step.cpp: 210 s at -O1 under ASan), for no use there.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
#define SPRINGS_FLATTEN [[gnu::flatten]]
#else
#define SPRINGS_FLATTEN
#endif

namespace springs::detail {

/// Eqs. (32)-(33) and f = 0 for particles [p0, p1), [x y] in one pack (the same operations per
/// component as the unfused Eigen passes: v += dt (m^-1 f), x += dt v). Out of line, so that
/// its loop keeps its pointers in registers inside the flattened fused step.
template <int Dim>
[[gnu::noinline]] void move_particles(double* __restrict x, double* __restrict v, double* __restrict f,
                                      const double* __restrict inverse_mass, double dt, Index p0, Index p1) {
  using Pack = RowPack;
  const Pack step = Pack::broadcast(dt), zero = Pack::broadcast(0.0);
  for (Index i = p0; i < p1; ++i) {
    double* xi = x + i * Dim;
    double* vi = v + i * Dim;
    double* fi = f + i * Dim;
    const Pack vxy = Pack::load(vi) + step * (Pack::broadcast(inverse_mass[i]) * Pack::load(fi));  // Eq. (32)
    vxy.store(vi);
    (Pack::load(xi) + step * vxy).store(xi);  // Eq. (33)
    zero.store(fi);
    if constexpr (Dim == 3) {
      vi[2] += dt * (inverse_mass[i] * fi[2]);
      xi[2] += dt * vi[2];
      fi[2] = 0.0;
    }
  }
}

/// One leap-frog step, Eqs. (32)-(33), fused with the force evaluation that ends it, for a
/// system whose forces are the springs of `force` and (WithGravity) gravity g along -y, in one sweep
/// over memory: chunk by chunk of particles, the kick v += dt M^-1 f, the drift x += dt v and
/// the reset f = 0 run max_delta + 1 particles ahead of the spring pass, and once a chunk's
/// rows have all their spring terms, f -= m g e_y on them. Every spring reads particles that
/// have moved already and every particle is kicked before its force is reset. The same
/// arithmetic, in the same order, as the unfused step (kick, drift, f = 0, springs, gravity):
/// the same bits (tests/integrators/test_fused_step.cpp).
/// Colliders: collide(p0, p1) runs on every particle range [p0, p1) right after its drift, in
/// index order, before any spring reads those particles: for colliders that touch one particle
/// at a time (CircleSurface::apply_particle, SphereFloor::apply_particle) the same as the
/// unfused kick, drift, colliders.apply, forces (tests/integrators/test_fused_step.cpp).
/// Threads: phase 1 moves the first and last max_delta + 1 particles of each thread's range
/// (the ones its neighbours' springs read), phase 2 runs the sweep over each range.
/// Returns false, having done nothing, when the springs do not take the diagonal kernel, or
/// when a collide hook is given and the force is on more than one thread (the hooks would then
/// run out of index order and concurrently on the colliders' counters).
/// Flattened (everything it calls inlined into it) in optimised builds, so that its code does
/// not depend on what else the translation unit holds (measured: the 8 x 4 step otherwise
/// varied by several %); see SPRINGS_FLATTEN.
template <bool WithGravity, int Dim, class Collide = SpringDiagonals::NoHook>
SPRINGS_FLATTEN bool fused_leapfrog_step(const SpringForce& force, ParticleSystem<Dim>& s, double dt, double g,
                                         Collide&& collide = {}) {
  assert(force.springs.particle_count() == s.size() && "springs built for another system");
  constexpr bool colliding = !std::is_same_v<std::decay_t<Collide>, SpringDiagonals::NoHook>;
  if (colliding && force.active_threads() > 1) return false;
  if (!force.cache.prepare_diagonals<Dim>(force.springs)) return false;
  const SpringDiagonals& diag = force.cache.diagonals;
  const Index n = s.size();
  const Index reach = diag.max_delta + 1;
  int parts = force.active_threads();
  while (parts > 1 && !diagonal_ranges_hold(n, parts, 2 * reach)) --parts;  // the edges of a range must not overlap
  double* x = s.x.data();
  double* v = s.v.data();
  double* f = s.f.data();
  const double* inverse_mass = s.inverse_mass.data();
  const double* mass = s.mass.data();
  // Eqs. (32)-(33) and f = 0 per particle (move_particles).
  auto move = [=](Index p0, Index p1) { move_particles<Dim>(x, v, f, inverse_mass, dt, p0, p1); };
  // The spring pass over [lo, hi), moving [moved, move_end) ahead of it.
  auto sweep = [&](Index lo, Index hi, Index moved, Index move_end) {
    auto before = [&](Index, Index c1) {
      const Index want = std::min(c1 + reach, move_end);
      if (want > moved) {
        move(moved, want);
        collide(moved, want);
        moved = want;
      }
    };
    auto after = [&](Index c0, Index c1) {
      if constexpr (WithGravity) {
        for (Index i = c0; i < c1; ++i) f[i * Dim + 1] -= g * mass[i];
      }
    };
    diag.accumulate<Dim>(x, v, f, lo, hi, before, after);
  };
  if (parts == 1) {
    sweep(0, n, 0, n);
    return true;
  }
  ThreadPool& pool = force.cache.pool_of(parts);
  auto edges = [&](int t) {
    const Index lo = diagonal_range_bound(n, t, parts), hi = diagonal_range_bound(n, t + 1, parts);
    move(lo, lo + reach);
    move(hi - reach, hi);
  };
  pool.run(edges);
  auto middle = [&](int t) {
    const Index lo = diagonal_range_bound(n, t, parts), hi = diagonal_range_bound(n, t + 1, parts);
    sweep(lo, hi, lo + reach, hi - reach);
  };
  pool.run(middle);
  return true;
}

/// Whether collider C has a per-particle contact, c.apply_particle(system, i, dt), that touches
/// particle i alone (CircleSurface, SphereFloor, under the mirror and time-of-impact rules): then
/// the fused step can run it right after that particle's drift.
template <class C, int Dim, class = void>
struct HasParticleContact : std::false_type {};
template <class C, int Dim>
struct HasParticleContact<C, Dim,
                          std::void_t<decltype(std::declval<C&>().apply_particle(std::declval<ParticleSystem<Dim>&>(), Index{}, 0.0))>>
    : std::true_type {};

/// Any other model: no fused step (LeapFrog runs its passes one after the other).
template <class M>
struct FusedLeapFrog {
  static constexpr bool applies = false;
  static bool step(M&, double) { return false; }
};

/// Springs, optionally then gravity (in ForceSet's order), and colliders that each touch one
/// particle at a time (none, or CircleSurface / SphereFloor): the step is kick, drift, contact
/// per particle, f = springs (- m g e_y). With colliders, only on one thread (see
/// fused_leapfrog_step; on more, step() returns false and LeapFrog takes the passes).
template <int Dim, class Forces, class... Colliders>
struct FusedSpringStep {
  static constexpr bool with_gravity = std::is_same_v<Forces, ForceSet<SpringForce, Gravity>>;
  static constexpr bool applies = (with_gravity || std::is_same_v<Forces, ForceSet<SpringForce>>) &&
                                  (HasParticleContact<Colliders, Dim>::value && ...);

  static bool step(Model<Dim, Forces, ColliderSet<Colliders...>>& m, double dt) {
    if constexpr (!applies) {
      return false;
    } else {
      double g = 0.0;
      if constexpr (with_gravity) g = m.forces.template get<Gravity>().g;
      const SpringForce& springs = m.forces.template get<SpringForce>();
      auto& s = m.system;
      if constexpr (sizeof...(Colliders) == 0) {
        return fused_leapfrog_step<with_gravity>(springs, s, dt, g);
      } else {
        auto contact = [&](Index p0, Index p1) {
          for (Index i = p0; i < p1; ++i) {
            std::apply([&](auto&... c) { (c.apply_particle(s, i, dt), ...); }, m.colliders.members);
          }
        };
        return fused_leapfrog_step<with_gravity>(springs, s, dt, g, contact);
      }
    }
  }
};

template <int Dim, class... Forces, class... Colliders>
struct FusedLeapFrog<Model<Dim, ForceSet<Forces...>, ColliderSet<Colliders...>>>
    : FusedSpringStep<Dim, ForceSet<Forces...>, Colliders...> {};

}  // namespace springs::detail
