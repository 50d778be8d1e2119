// The fast SpringForce kernel (chunked, vectorised, optionally threaded) against a plain loop
// that applies Eq. (5) spring by spring, on perturbed lattices and random spring graphs in 2D and
// 3D with kd > 0, for 1, 2 and 3 threads.
#include <springs/forces/spring_force.hpp>
#include <springs/scenes/lattice.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace springs;

namespace {

/// Eq. (5) straight from the text, one spring at a time:
///   f_ab = -[ ks (|r| - L) + kd (rdot . r)/|r| ] r/|r|,  f_b -= f_ab.
template <int Dim>
Matrix<Dim> reference_forces(const ParticleSystem<Dim>& s, const std::vector<Spring>& springs) {
  Matrix<Dim> f = Matrix<Dim>::Zero(s.size(), Dim);
  for (const Spring& sp : springs) {
    const Vector<Dim> r = s.x.row(sp.from) - s.x.row(sp.to);
    const Vector<Dim> rdot = s.v.row(sp.from) - s.v.row(sp.to);
    const double length = r.norm();
    const Vector<Dim> fab = -(sp.ks * (length - sp.rest_length) + sp.kd * rdot.dot(r) / length) * r / length;
    f.row(sp.from) += fab;
    f.row(sp.to) -= fab;
  }
  return f;
}

/// A lattice of `counts` with each particle moved by up to 0.2 L and given a random velocity;
/// `mixed`: ks varies per spring (else every spring has ks = 100 and the given kd).
template <int Dim>
std::pair<ParticleSystem<Dim>, std::vector<Spring>> perturbed_lattice(const std::array<long, Dim>& counts,
                                                                       std::uint64_t seed, bool mixed = true,
                                                                       double kd = 0.7) {
  scenes::LatticeDefinition<Dim> d;
  d.counts = counts;
  d.ks = 100.0;
  d.kd = kd;
  const auto lattice = scenes::make_lattice(d);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSystem<Dim> s(lattice.positions.rows());
  for (Index i = 0; i < s.size(); ++i) {
    for (int k = 0; k < Dim; ++k) {
      s.x(i, k) = lattice.positions(i, k) + 0.2 * u(gen);
      s.v(i, k) = 3.0 * u(gen);
    }
  }
  auto springs = lattice.springs;
  if (mixed) {
    for (auto& sp : springs) sp.ks *= 1.0 + 0.5 * u(gen);  // non-uniform parameters
  }
  return {s, springs};
}

/// n particles scattered in a box with `count` springs between random pairs (any distance
/// apart in index, so blocks receive springs from every earlier block).
template <int Dim>
std::pair<ParticleSystem<Dim>, std::vector<Spring>> random_graph(Index n, Index count, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSystem<Dim> s(n);
  for (Index i = 0; i < n; ++i) {
    for (int k = 0; k < Dim; ++k) {
      s.x(i, k) = 5.0 * u(gen);
      s.v(i, k) = u(gen);
    }
  }
  std::vector<Spring> springs;
  std::vector<std::vector<bool>> used(static_cast<std::size_t>(n), std::vector<bool>(static_cast<std::size_t>(n)));
  std::uniform_int_distribution<Index> pick(0, n - 1);
  while (static_cast<Index>(springs.size()) < count) {
    Index a = pick(gen), b = pick(gen);
    if (a == b || used[a][b]) continue;
    used[a][b] = used[b][a] = true;
    springs.push_back(Spring{a, b, 1.0 + 0.5 * u(gen), 50.0 * (1.5 + u(gen)), 0.5 * (1.0 + u(gen))});
  }
  return {s, springs};
}

/// The kernel's result with `threads` threads, onto f preloaded with `base` (a force term before
/// it in a ForceSet).
template <int Dim>
Matrix<Dim> fast_forces(const ParticleSystem<Dim>& s, const std::vector<Spring>& springs, int threads,
                        const Matrix<Dim>& base) {
  SpringForce force;
  force.springs = SpringList::build(s.size(), springs);
  force.threads = threads;
  force.springs_per_thread = 0;  // every requested thread, even on these small lists
  Matrix<Dim> f = base;
  force.accumulate(s, f);
  return f;
}

/// The fast kernel agrees with the reference to round-off: each component within 1e-12 of the
/// largest per-particle force (the two forms of Eq. 5 differ by a few ulps per spring, and a
/// particle sums at most 26 springs). Threads change nothing, not even the last bit.
template <int Dim>
void check_kernel(const ParticleSystem<Dim>& s, const std::vector<Spring>& springs) {
  const Matrix<Dim> expected = reference_forces(s, springs);
  const double tolerance = 1e-12 * expected.cwiseAbs().maxCoeff();
  const Matrix<Dim> base = Matrix<Dim>::Constant(s.size(), Dim, 0.25);
  const Matrix<Dim> one = fast_forces(s, springs, 1, base);
  CHECK(((one - base) - expected).cwiseAbs().maxCoeff() <= tolerance);
  for (int threads : {2, 3}) {
    const Matrix<Dim> many = fast_forces(s, springs, threads, base);
    INFO("threads = " << threads);
    CHECK((many.array() == one.array()).all());
  }
}

}  // namespace

TEST_CASE("spring kernel equals the Eq. 5 reference on perturbed 2D lattices", "[spring_kernel]") {
  for (auto counts : {std::array<long, 2>{8, 4}, std::array<long, 2>{37, 23}, std::array<long, 2>{100, 100}}) {
    INFO("lattice " << counts[0] << " x " << counts[1]);
    const auto [s, springs] = perturbed_lattice<2>(counts, 7);
    check_kernel(s, springs);
  }
}

TEST_CASE("spring kernel equals the Eq. 5 reference on perturbed 3D lattices", "[spring_kernel]") {
  for (auto counts : {std::array<long, 3>{2, 3, 4}, std::array<long, 3>{11, 9, 13}}) {
    INFO("lattice " << counts[0] << " x " << counts[1] << " x " << counts[2]);
    const auto [s, springs] = perturbed_lattice<3>(counts, 11);
    check_kernel(s, springs);
  }
}

TEST_CASE("spring kernel equals the Eq. 5 reference on random spring graphs", "[spring_kernel]") {
  {
    const auto [s, springs] = random_graph<2>(300, 1500, 3);
    check_kernel(s, springs);
  }
  {
    const auto [s, springs] = random_graph<3>(200, 1000, 5);
    check_kernel(s, springs);
  }
  {
    const auto [s, springs] = random_graph<2>(5, 1, 9);  // fewer springs than threads
    check_kernel(s, springs);
  }
}

TEST_CASE("spring kernel follows a newly assigned list and thread count", "[spring_kernel]") {
  const auto [s, first] = perturbed_lattice<2>({12, 7}, 1);
  const auto [t, second] = random_graph<2>(84, 400, 2);
  SpringForce force;
  force.springs = SpringList::build(s.size(), first);
  force.threads = 2;
  force.springs_per_thread = 0;
  Matrix<2> f = Matrix<2>::Zero(s.size(), 2);
  force.accumulate(s, f);
  force.springs = SpringList::build(s.size(), second);
  f.setZero();
  force.accumulate(s, f);
  const Matrix<2> expected = reference_forces(s, second);
  const double tolerance = 1e-12 * expected.cwiseAbs().maxCoeff();
  CHECK((f - expected).cwiseAbs().maxCoeff() <= tolerance);
  force.threads = 3;
  Matrix<2> g = Matrix<2>::Zero(s.size(), 2);
  force.accumulate(s, g);
  CHECK((g.array() == f.array()).all());
  const SpringForce copy = force;  // a copy builds its own pool
  Matrix<2> h = Matrix<2>::Zero(s.size(), 2);
  copy.accumulate(s, h);
  CHECK((h.array() == f.array()).all());
}

TEST_CASE("spring threads follow the list size", "[spring_kernel]") {
  SpringForce force;
  force.springs = SpringList::build(4, {Spring{0, 1, 1.0, 1.0, 0.0}, Spring{1, 2, 1.0, 1.0, 0.0}, Spring{2, 3, 1.0, 1.0, 0.0}});
  force.threads = 4;
  force.springs_per_thread = 2;
  CHECK(force.active_threads() == 1);  // 3 springs: one thread's worth
  force.springs_per_thread = 1;
  CHECK(force.active_threads() == 3);  // one per spring, below the cap of 4
  force.springs_per_thread = 0;
  CHECK(force.active_threads() == 4);  // 0: always the cap
  force.threads = 1;
  CHECK(force.active_threads() == 1);
}

TEST_CASE("spring kernel equals the Eq. 5 reference on uniform lattices, damped and undamped", "[spring_kernel]") {
  // Uniform diagonals (shared ks, L, kd) and kd = 0 take their own specialisations, in the
  // small-system path (one chunk: 8 x 4, 2 x 3 x 4) and in the runs (the larger ones).
  for (double kd : {0.7, 0.0}) {
    INFO("kd = " << kd);
    for (auto counts : {std::array<long, 2>{8, 4}, std::array<long, 2>{37, 23}}) {
      const auto [s, springs] = perturbed_lattice<2>(counts, 13, false, kd);
      check_kernel(s, springs);
    }
    for (auto counts : {std::array<long, 3>{2, 3, 4}, std::array<long, 3>{11, 9, 13}}) {
      const auto [s, springs] = perturbed_lattice<3>(counts, 17, false, kd);
      check_kernel(s, springs);
    }
  }
}

namespace {

/// The diagonal form of the springs, prepared; `small`: the path it must take (the small-system
/// path, else the runs).
template <int Dim>
detail::SpringDiagonals prepared_diagonals(const ParticleSystem<Dim>& s, const std::vector<Spring>& springs, bool small) {
  auto diagonals = detail::SpringDiagonals::build(SpringList::build(s.size(), springs), Dim);
  REQUIRE(diagonals.usable());
  diagonals.prepare();
  CHECK(diagonals.small_system() == small);  // the path under test
  return diagonals;
}

/// The diagonal kernel with the portable twin of the build's pack (detail::PortableSpringPack)
/// and with the pack itself (SSE2, or AVX2 + FMA where this file is compiled for it): the same
/// bits (the same IEEE operations in the same order, fused where the AVX2 pack fuses; this file
/// is compiled without FMA contraction of the portable arithmetic), on rows [lo, hi).
template <int Dim>
void check_packs(const ParticleSystem<Dim>& s, const std::vector<Spring>& springs, bool small) {
  const auto diagonals = prepared_diagonals(s, springs, small);
  const Index n = s.size();
  const Index chunk = detail::SpringDiagonals::chunk;
  for (auto [lo, hi] : {std::pair<Index, Index>{0, n}, std::pair<Index, Index>{small ? 0 : chunk, n}}) {
    Matrix<Dim> portable = Matrix<Dim>::Constant(n, Dim, 0.5), simd = portable;
    diagonals.template accumulate<Dim, detail::PortableSpringPack>(s.x.data(), s.v.data(), portable.data(), lo, hi);
    diagonals.template accumulate<Dim>(s.x.data(), s.v.data(), simd.data(), lo, hi);
    INFO("rows " << lo << " to " << hi);
    CHECK((portable.array() == simd.array()).all());
    // Rows outside [lo, hi) are not written.
    CHECK((portable.topRows(lo).array() == 0.5).all());
  }
}

/// The diagonal kernel with Pack (every width the kernel is compiled with, in its portable form,
/// so that this build runs the four-lane FMA arithmetic of the AVX2 pack as well as the
/// two-lane arithmetic of the SSE2 pack):
/// - against the Eq. 5 reference within 1e-12 of the largest per-particle force (as
///   check_kernel: a few ulps per spring, at most 26 springs per particle; a fused multiply-add
///   rounds once where a product and a sum round twice, so it only tightens that bound);
/// - rows split into ranges on the chunk grid (as threads split them), each range accumulated on
///   its own: the same bits as one range [0, n).
template <int Dim, class Pack>
void check_lanes(const ParticleSystem<Dim>& s, const std::vector<Spring>& springs, bool small) {
  const auto diagonals = prepared_diagonals(s, springs, small);
  const Index n = s.size();
  const Index chunk = detail::SpringDiagonals::chunk;
  const Matrix<Dim> expected = reference_forces(s, springs);
  const double tolerance = 1e-12 * expected.cwiseAbs().maxCoeff();
  const Matrix<Dim> base = Matrix<Dim>::Constant(n, Dim, 0.25);
  Matrix<Dim> whole = base;
  diagonals.template accumulate<Dim, Pack>(s.x.data(), s.v.data(), whole.data(), 0, n);
  CHECK(((whole - base) - expected).cwiseAbs().maxCoeff() <= tolerance);
  if (small) return;  // one chunk is one range
  for (Index parts : {2, 3}) {
    Matrix<Dim> split = base;
    for (Index t = 0; t < parts; ++t) {
      const Index lo = std::min(n, t * chunk), hi = t + 1 == parts ? n : std::min(n, (t + 1) * chunk);
      diagonals.template accumulate<Dim, Pack>(s.x.data(), s.v.data(), split.data(), lo, hi);
    }
    INFO(parts << " ranges");
    CHECK((split.array() == whole.array()).all());
  }
}

template <class Pack>
void check_lanes_on_lattices() {
  for (bool mixed : {false, true}) {
    for (double kd : {0.7, 0.0}) {
      INFO((mixed ? "mixed ks" : "uniform") << ", kd = " << kd);
      for (auto [counts, small] : {std::pair{std::array<long, 2>{8, 4}, true}, std::pair{std::array<long, 2>{7, 5}, true},
                                   std::pair{std::array<long, 2>{37, 23}, false}}) {
        INFO("lattice " << counts[0] << " x " << counts[1]);
        const auto [s, springs] = perturbed_lattice<2>(counts, 41, mixed, kd);
        check_lanes<2, Pack>(s, springs, small);
      }
      for (auto [counts, small] : {std::pair{std::array<long, 3>{2, 3, 4}, true}, std::pair{std::array<long, 3>{8, 4, 4}, true},
                                   std::pair{std::array<long, 3>{11, 9, 13}, false}}) {
        INFO("lattice " << counts[0] << " x " << counts[1] << " x " << counts[2]);
        const auto [s, springs] = perturbed_lattice<3>(counts, 43, mixed, kd);
        check_lanes<3, Pack>(s, springs, small);
      }
    }
  }
}

}  // namespace

TEST_CASE("spring kernel gives the same bits with the portable and the SIMD pack", "[spring_kernel]") {
  for (bool mixed : {false, true}) {
    INFO((mixed ? "mixed ks" : "uniform"));
    {
      const auto [s, springs] = perturbed_lattice<2>({8, 4}, 19, mixed);
      check_packs(s, springs, true);
    }
    {
      const auto [s, springs] = perturbed_lattice<2>({37, 23}, 23, mixed);
      check_packs(s, springs, false);
    }
    {
      const auto [s, springs] = perturbed_lattice<3>({2, 3, 4}, 29, mixed);
      check_packs(s, springs, true);
    }
    {
      const auto [s, springs] = perturbed_lattice<3>({11, 9, 13}, 31, mixed);
      check_packs(s, springs, false);
    }
  }
}

TEST_CASE("spring kernel with two lanes (the SSE2 arithmetic) equals the Eq. 5 reference and splits to the same bits",
          "[spring_kernel]") {
  check_lanes_on_lattices<detail::PortablePack<2, false>>();
}

TEST_CASE("spring kernel with four fused lanes (the AVX2 arithmetic) equals the Eq. 5 reference and splits to the same bits",
          "[spring_kernel]") {
  check_lanes_on_lattices<detail::PortablePack<4, true>>();
}
