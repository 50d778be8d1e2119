// The likely cause a blow-up names (simulation_error.hpp): the step against the stability limit,
// and only the springs and colliders the scene has.
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/model.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <string>

using namespace springs;
using Catch::Matchers::Contains;

TEST_CASE("blow-up cause: the step against the limit, and only what the scene has", "[simulation][blow_up]") {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::string below = "dt = 0.1 is below the estimated stability limit 0.25 (estimated for small motions about "
                            "the start), so look for ";
  struct Case {
    BlowUpContext context;
    std::string cause;
  };
  const Case cases[] = {
      {{0.5, 0.25, true, true}, "dt = 0.5 is above the estimated stability limit 0.25; use a smaller --dt (or --dt auto)"},
      {{0.25, 0.25, false, false}, "dt = 0.25 is at the estimated stability limit 0.25; use a smaller --dt (or --dt auto)"},
      {{0.1, 0.25, true, true},
       below + "a spring shrunk to zero length, a collision pushing particles too far, or a force that grows without "
               "bound, or try a smaller --dt"},
      {{0.1, 0.25, true, false}, below + "a spring shrunk to zero length, or a force that grows without bound, or try a smaller --dt"},
      {{0.1, 0.25, false, true},
       below + "a collision pushing particles too far, or a force that grows without bound, or try a smaller --dt"},
      {{0.1, 0.25, false, false}, below + "a force that grows without bound, or try a smaller --dt"},
      {{0.1, inf, false, false},
       "the integrator is stable at every dt for this scene (estimated for small motions about the start), so look "
       "for a force that grows without bound, or try a smaller --dt"},
      {{0.1, 0.0, true, false},
       "the integrator is unstable at every dt for this scene (estimated stability limit 0): choose another --integrator"},
      {{0.1, nan, true, true}, "no stability limit was estimated for this run; most often dt = 0.1 is too large: try a smaller --dt"}};
  for (const Case& c : cases) {
    CAPTURE(c.context.dt, c.context.stability_limit, c.context.springs, c.context.colliders);
    CHECK(blow_up_cause(c.context) == c.cause);
  }
  // Unless set, a run's limit is "not estimated", not 0 (which says the integrator is unstable).
  CHECK(std::isnan(RunSettings{}.stability_limit));
}

namespace {
/// A force that turns particle 1's force non-finite at its sixth call, below any stability limit.
struct PoisonSixthCall {
  long calls = 0;
  template <int Dim>
  void accumulate(const ParticleSystem<Dim>&, Matrix<Dim>& f) {
    if (calls++ == 5) f(1, 0) = std::numeric_limits<double>::infinity();
  }
  template <int Dim>
  void add_energy(const ParticleSystem<Dim>&, Energies&) const {}
};

template <class M>
std::string blow_up_message(M& model) {
  LeapFrog integrator;
  RunSettings rs;
  rs.dt = 0.01;
  rs.steps = 20;
  rs.stability_limit = 0.25;
  try {
    run(model, integrator, rs, [](long, double) { return true; });
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "no blow-up";
}
}  // namespace

TEST_CASE("blow-up cause: run() names springs only in a scene with springs", "[simulation][blow_up]") {
  Model<2, ForceSet<PoisonSixthCall>> bare;
  bare.system.resize(2);
  const std::string without = blow_up_message(bare);
  CHECK_THAT(without, Contains("non-finite state at step 6 (t = 0.06), particle 1") &&
                          Contains("likely cause: dt = 0.01 is below the estimated stability limit 0.25") &&
                          Contains("so look for a force that grows without bound"));
  CHECK_THAT(without, !Contains("spring") && !Contains("collision"));

  // The spring joins particles 0 and 2, so that particle 1's infinity stays out of its force.
  Model<2, ForceSet<SpringForce, PoisonSixthCall>> sprung;
  sprung.system.resize(3);
  sprung.system.x(2, 0) = 1.0;
  sprung.forces.get<SpringForce>().springs = SpringList::build(3, {Spring{0, 2, 1.0, 1.0, 0.0}});
  CHECK_THAT(blow_up_message(sprung), Contains("so look for a spring shrunk to zero length, or a force"));

  // A SpringForce without springs is a scene without springs (its list is built for the
  // system's 2 particles, as SpringForce::accumulate asserts).
  Model<2, ForceSet<SpringForce, PoisonSixthCall>> empty;
  empty.system.resize(2);
  empty.forces.get<SpringForce>().springs = SpringList::build(2, {});
  CHECK_THAT(blow_up_message(empty), !Contains("spring"));
}
