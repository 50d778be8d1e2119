// A custom force policy: a harmonic trap holding a spinning square of springs. Every force here is
// central, so leap-frog keeps the angular momentum about the trap's centre to round-off.
#include <springs/springs.hpp>

#include <cmath>
#include <cstdio>

using namespace springs;

/// f_i += -k x_i, pulling every particle towards the origin;  E_p = sum k |x_i|^2 / 2.
/// A force term is a struct with accumulate() (adds its force to f) and add_energy().
struct HarmonicTrap {
  double k = 1.0;  ///< trap stiffness [force/length]

  template <int Dim>
  void accumulate(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    f.noalias() -= k * s.x;
  }
  template <int Dim>
  void add_energy(const ParticleSystem<Dim>& s, Energies& e) const {
    e.potential += 0.5 * k * s.x.squaredNorm();
  }
};

/// Angular momentum about the origin, sum m (x v_y - y v_x) [mass length^2/time].
double angular_momentum(const ParticleSystem<2>& s, const Matrix2& v) {
  return (s.mass.array() * (s.x.col(0).array() * v.col(1).array() - s.x.col(1).array() * v.col(0).array())).sum();
}

int main() {
  scenes::LatticeDefinition<2> square;  // 3 x 3 particles with diagonal springs, centred off the origin
  square.counts = {3, 3};
  square.ks = 50.0;
  square.kd = 0.5;  // damping acts along each spring, so it is central too
  square.origin = Vector2(1.0, 0.0);
  const scenes::Lattice<2> lattice = scenes::make_lattice(square);

  Model<2, ForceSet<SpringForce, HarmonicTrap>> model;
  model.system.resize(lattice.positions.rows(), 1.0);
  model.system.x = lattice.positions;
  for (Index i = 0; i < model.system.size(); ++i) {  // spin about the origin at 1 rad per time unit
    model.system.v.row(i) << -model.system.x(i, 1), model.system.x(i, 0);
  }
  model.forces.get<SpringForce>().springs = SpringList::build(model.system.size(), lattice.springs);
  model.forces.get<HarmonicTrap>().k = 2.0;

  LeapFrog integrator;
  RunSettings settings;
  settings.dt = 0.01;
  settings.steps = 20000;  // t = 200: the square turns about 30 times
  settings.sample_every = 100;
  const double l0 = angular_momentum(model.system, model.system.v);
  double worst = 0.0;
  run(model, integrator, settings, [&](long, double) {
    // Leap-frog keeps x^{n+1} x v^{n+1/2}: a kick by central forces adds no torque, a drift adds
    // x x v = 0, and the start's half kick adds none. So the stored v is the one to use here.
    worst = std::max(worst, std::abs(angular_momentum(model.system, model.system.v) - l0) / std::abs(l0));
    return true;
  });
  // Round-off only: some 1e-16 per operation over 2e4 steps of a few dozen terms each.
  std::printf("springs %s: L = %.6f, largest relative change %.3g\n", version, l0, worst);
  return worst < 1e-10 ? 0 : 1;
}
