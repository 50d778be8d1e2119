// A custom collider: a flat, rigid, frictionless floor. An object of springs thrown onto it bounces;
// the impulse the collider reports balances the momentum books to round-off.
#include <springs/springs.hpp>

#include <cmath>
#include <cstdio>

using namespace springs;

/// The plane y = height. A particle below it is mirrored back above it, and if it moves downward
/// its vertical velocity is reversed (the elastic reflection of section 3.9.4 on a flat surface).
/// A collider is a struct with apply(system, dt), run after every step's position update.
struct FlatFloor {
  double height = 0.0;          ///< y of the plane [length]
  long contacts = 0;            ///< reflections so far
  Vector2 impulse = Vector2::Zero();  ///< J = sum m (v_new - v) [mass length/time]

  void apply(ParticleSystem<2>& s, double /*dt*/) {
    for (Index i = 0; i < s.size(); ++i) {
      if (s.x(i, 1) >= height) continue;
      s.x(i, 1) = 2.0 * height - s.x(i, 1);
      if (s.v(i, 1) < 0.0) {
        impulse[1] -= 2.0 * s.mass[i] * s.v(i, 1);
        s.v(i, 1) = -s.v(i, 1);
        ++contacts;
      }
    }
  }
};

int main() {
  scenes::LatticeDefinition<2> box;  // the 4 x 8 object of exercise 3, 2 above the floor
  box.counts = {8, 4};
  box.ks = 100.0;
  box.origin = Vector2(0.0, 2.0);
  const scenes::Lattice<2> lattice = scenes::make_lattice(box);

  Model<2, ForceSet<SpringForce, Gravity>, ColliderSet<FlatFloor>> model;
  model.system.resize(lattice.positions.rows(), 1.0);
  model.system.x = lattice.positions;
  model.system.v.col(0).setConstant(3.0);  // thrown sideways
  model.forces.get<SpringForce>().springs = SpringList::build(model.system.size(), lattice.springs);
  model.forces.get<Gravity>().g = 1.0;

  LeapFrog integrator;
  RunSettings settings;
  settings.dt = 0.002;
  settings.steps = 10000;  // t = 20: several bounces
  settings.sample_every = 1;
  bool above = true;  // no particle below the floor after any step
  run(model, integrator, settings, [&](long, double) {
    above = above && model.system.x.col(1).minCoeff() >= 0.0;
    return true;
  });
  // Momentum books: the springs' forces cancel in pairs, gravity adds -M g per time, the floor J.
  // After N steps leap-frog stores V^{N-1/2}, which its start-up half kick set half a step of
  // gravity back from V^0: P(T - dt/2) = P(0) - M g (T - dt/2) + J, with T = N dt.
  const FlatFloor& floor = model.colliders.get<FlatFloor>();
  const double mg = model.system.total_mass() * 1.0;
  const double t = settings.steps * settings.dt;
  const double expected = 0.0 - mg * (t - 0.5 * settings.dt) + floor.impulse[1];
  const double residual = std::abs(model.system.linear_momentum()[1] - expected) / (mg * t);
  std::printf("springs %s: %ld reflections, momentum books close to %.3g of M g t\n", version, floor.contacts, residual);
  // Round-off: each step adds a sum of 32 forces of magnitude ~ks L, cancelling to ~1e-14 of M g.
  return above && floor.contacts > 0 && residual < 1e-9 ? 0 : 1;
}
