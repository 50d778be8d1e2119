// A 7 x 7 net of damped springs falls under gravity onto a floor of spheres and comes to rest on it.
#include <springs/springs.hpp>

#include <cmath>
#include <cstdio>

using namespace springs;
using NetOnSpheres = Model<3, ForceSet<SpringForce, Gravity>, ColliderSet<SphereFloor>>;

int main() {
  scenes::LatticeDefinition<3> net;  // one layer along y: a flat net in the x-z plane, 3 m x 3 m
  net.counts = {7, 1, 7};
  net.spacing = 0.5;                      // [m]
  net.ks = 200.0;                         // [N/m]
  net.kd = 1.0;                           // [N s/m]
  net.origin = Vector3(1.0, 2.0, 1.0);    // 1 m above the sphere tops, over the middle of the floor
  const scenes::Lattice<3> lattice = scenes::make_lattice(net);

  CircleSurfaceDefinition floor;  // 10 x 10 spheres of radius 0.5 m, about 0.5 m apart, centres at y = 0.5 m
  floor.count = 10;
  floor.radius = 0.5;
  floor.height = 0.5;

  NetOnSpheres model;
  model.system.resize(lattice.positions.rows(), 0.1);  // 0.1 kg per particle
  model.system.x = lattice.positions;
  model.forces.get<SpringForce>().springs = SpringList::build(model.system.size(), lattice.springs);
  model.forces.get<Gravity>().g = 9.81;
  model.colliders.get<SphereFloor>() = make_sphere_floor(floor, 10);
  SphereFloor& spheres = model.colliders.get<SphereFloor>();

  LeapFrog integrator;
  RunSettings settings;
  const double limit = estimate_stability(model.system, model.forces.get<SpringForce>().springs).leapfrog_dt;
  settings.sample_every = std::lround(std::ceil(5.0 / limit));  // steps per second: dt at most 0.2 of the limit
  settings.dt = 1.0 / settings.sample_every;
  settings.steps = 10 * settings.sample_every;                  // 10 s, a line every second
  const long settled = 8 * settings.sample_every;               // from t = 8 s on, the net lies on the floor
  run_synchronized(model, integrator, settings, [&](long step, double t, const Matrix3& v) {
    std::printf("t = %5.2f s  E = %8.4f J  y_cm = %.4f m\n", t, model.energies(v).total(), model.system.centre_of_mass()[1]);
    if (step == settled) spheres.reset_counters();  // from here on, sum the floor's impulse alone
    return true;
  });
  // A net at rest on the floor is carried by it: over the last 2 s the floor's upward impulse is
  // the weight times the time, up to the net's change of momentum (M |dv_cm| < 0.2 M for a net
  // slower than 0.1 m/s, against M g 2 s: 1 %).
  const double weight = model.system.total_mass() * 9.81;
  const double carried = spheres.impulse[1] / (weight * (settings.steps - settled) * settings.dt);
  std::printf("springs %s: the floor carried %.4f of the weight in the last 2 s\n", version, carried);
  return std::abs(carried - 1.0) < 0.01 ? 0 : 1;
}
