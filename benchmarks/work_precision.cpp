// Work-precision of every springs integrator (integrator_names()) and of Boost.Odeint's steppers
// on the same force function (Model::compute_forces), on three problems:
//   oscillator  one spring on a fixed particle, ks = 4, m = 1, kd = 0, released 0.3 from rest:
//               error = |x(T) - (L + A cos(omega T))|, T = 10 (closed form)
//   rotating    exercise 2d, two masses on a spring spinning at speed 5 (analysis/rotating_spring.hpp):
//               the reference is the reduced orbit  mu l'' = J^2/(mu l^3) - ks (l - L),
//               theta' = J/(mu l^2)  solved by Dopri5 at tolerance 1e-14; error = distance of the
//               relative position x_2 - x_1 from l(T) (cos theta, sin theta), T = 5
//   lattice     ex3's 8 x 4 object without collisions (ks = 100, kd = 0.5, g = 1), perturbed by
//               up to 0.05 L, v0 = 5: error = max |x_i(T) - x_ref,i(T)| against Dopri5 at 1e-13, T = 2
// CPU time is process CPU time (std::clock) per run, repeated until it exceeds 20 ms; the least
// of three such means is reported.
// The drift study runs the undamped lattice (kd = 0, no gravity) to T = 1000 and reports the
// largest relative energy error |E - E0|/E0 seen and the CPU time per step.
// The adaptive springs integrators (dopri5, tsit5) and Odeint's controlled runge_kutta_dopri5
// run at tolerances atol = rtol from 1e-3 to 1e-11 in half decades, the springs ones with their
// dense output giving the state at T; springs counts force evaluations from the integrators
// (fixed-step: evaluations per step from each header), Odeint's through the wrapped system.
// Odeint's symplectic steppers take forces of positions only, so they run on the undamped
// problems (oscillator, rotating, drift) and not on the damped lattice.
//
// Usage: work_precision [RESULTS.csv] [--quick]   (--quick: a few dt per method, short drift)

#include "perturbed_lattice.hpp"

#include <springs/analysis/rotating_spring.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/scenes/two_body.hpp>

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using namespace springs;
namespace odeint = boost::numeric::odeint;

namespace {

using State = std::vector<double>;
using benchmarks::LatticeModel;
using SpringModel2 = Model<2, ForceSet<SpringForce>>;

/// A problem: its initial model, end time, and the error of a final model against the reference.
template <class M>
struct Problem {
  std::string name;
  M initial;
  double end_time = 1.0;
  bool damped = false;
  std::function<double(const M&)> error;
};

struct Row {
  std::string study, problem, method, library;
  double dt = 0.0, tolerance = 0.0;
  long steps = 0, force_evaluations = 0;
  double error = 0.0, energy_error = 0.0, cpu_seconds = 0.0;
};

std::ofstream csv;
void write(const Row& r) {
  std::printf("%-6s %-10s %-8s %-32s dt %-9.3g tol %-8.1g steps %-8ld error %-10.3e dE/E %-10.3e cpu %.3e s\n",
              r.study.c_str(), r.problem.c_str(), r.library.c_str(), r.method.c_str(), r.dt, r.tolerance, r.steps,
              r.error, r.energy_error, r.cpu_seconds);
  if (csv) {
    csv << r.study << ',' << r.problem << ',' << r.method << ',' << r.library << ',' << r.dt << ',' << r.tolerance << ','
        << r.steps << ',' << r.force_evaluations << ',' << r.error << ',' << r.energy_error << ',' << r.cpu_seconds
        << ',' << (r.steps > 0 ? 1e9 * r.cpu_seconds / static_cast<double>(r.steps) : 0.0) << '\n';
  }
}

/// CPU seconds of one call of run(): the mean over calls repeated until 20 ms have passed, the
/// least of three such means (the machine is shared: the minimum is the least disturbed).
template <class Fn>
double cpu_time(Fn&& run) {
  double best = std::numeric_limits<double>::infinity();
  for (int repetition = 0; repetition < 3; ++repetition) {
    long calls = 0;
    const std::clock_t t0 = std::clock();
    std::clock_t t1 = t0;
    do {
      run();
      ++calls;
      t1 = std::clock();
    } while (static_cast<double>(t1 - t0) < 0.02 * CLOCKS_PER_SEC);
    best = std::min(best, static_cast<double>(t1 - t0) / CLOCKS_PER_SEC / static_cast<double>(calls));
  }
  return best;
}

double relative_energy_error(double e, double e0) { return std::abs(e - e0) / std::abs(e0); }

// ---- the same force function, seen by Odeint ---------------------------------------------------

/// Odeint's view of a model: state [x, v] (or x and v apart), acceleration M^{-1} F(x, v) through
/// the model's own compute_forces.
template <class M>
struct OdeintSystem {
  M* model;
  long* evaluations;
  static constexpr int dim = M::dimension;

  void set(const double* x, const double* v) const {
    auto& s = model->system;
    std::copy(x, x + s.x.size(), s.x.data());
    std::copy(v, v + s.v.size(), s.v.data());
    model->compute_forces();
    ++*evaluations;
  }
  void acceleration(double* a) const {
    const auto& s = model->system;
    for (Index i = 0; i < s.size(); ++i) {
      for (int d = 0; d < dim; ++d) a[i * dim + d] = s.inverse_mass[i] * s.f(i, d);
    }
  }
  /// First-order form for the Runge-Kutta steppers: d[x, v]/dt = [v, a(x, v)].
  void operator()(const State& y, State& dydt, double) const {
    const std::size_t n = y.size() / 2;
    set(y.data(), y.data() + n);
    std::copy(y.begin() + static_cast<long>(n), y.end(), dydt.begin());
    acceleration(dydt.data() + n);
  }
};

template <class M>
State pack(const M& m) {
  State y(m.system.x.data(), m.system.x.data() + m.system.x.size());
  y.insert(y.end(), m.system.v.data(), m.system.v.data() + m.system.v.size());
  return y;
}

template <class M>
void unpack(const State& y, M& m) {
  const std::size_t n = y.size() / 2;
  std::copy(y.begin(), y.begin() + static_cast<long>(n), m.system.x.data());
  std::copy(y.begin() + static_cast<long>(n), y.end(), m.system.v.data());
}

/// Runs an Odeint Runge-Kutta stepper at fixed dt or Dopri5 with controlled steps at tolerance
/// tol; returns the final model.
template <class M>
M odeint_rk(const M& initial, double end_time, const std::string& method, double dt, double tol, long& evaluations) {
  M m = initial;
  OdeintSystem<M> sys{&m, &evaluations};
  State y = pack(m);
  if (method == "runge_kutta4") {
    odeint::integrate_n_steps(odeint::runge_kutta4<State>(), sys, y, 0.0, dt,
                              static_cast<std::size_t>(std::llround(end_time / dt)));
  } else {
    odeint::integrate_adaptive(odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<State>()), sys, y, 0.0,
                               end_time, dt);
  }
  unpack(y, m);
  return m;
}

/// Runs an Odeint symplectic stepper (positions and velocities apart, force of positions only).
template <class M>
M odeint_symplectic(const M& initial, double end_time, const std::string& method, double dt, long& evaluations) {
  M m = initial;
  OdeintSystem<M> sys{&m, &evaluations};
  const std::size_t n = static_cast<std::size_t>(m.system.x.size());
  State q(m.system.x.data(), m.system.x.data() + n), p(m.system.v.data(), m.system.v.data() + n);
  const State zero(n, 0.0);
  const long steps = std::lround(end_time / dt);
  if (method == "velocity_verlet") {
    odeint::velocity_verlet<State> stepper;
    auto accel = [&](const State& x, const State& v, State& a, double) {
      sys.set(x.data(), v.data());
      sys.acceleration(a.data());
    };
    for (long k = 0; k < steps; ++k) stepper.do_step(accel, std::make_pair(std::ref(q), std::ref(p)), k * dt, dt);
  } else {
    odeint::symplectic_rkn_sb3a_mclachlan<State> stepper;
    auto drift = [](const State& v, State& dxdt) { dxdt = v; };
    auto kick = [&](const State& x, State& dvdt) {
      sys.set(x.data(), zero.data());
      sys.acceleration(dvdt.data());
    };
    for (long k = 0; k < steps; ++k) stepper.do_step(std::make_pair(drift, kick), std::make_pair(std::ref(q), std::ref(p)), k * dt, dt);
  }
  std::copy(q.begin(), q.end(), m.system.x.data());
  std::copy(p.begin(), p.end(), m.system.v.data());
  return m;
}

/// Force evaluations per step of a fixed-step springs integrator (as its header documents;
/// backward Euler's depend on its Newton iterations and are counted from them).
long evaluations_per_step(const std::string& name) {
  if (name == "rk4") return 4;
  if (name == "forest-ruth") return 3;
  if (name == "blanes-moan4") return 6;
  if (name == "blanes-moan6") return 11;
  if (name == "dopri5-fixed") return 6;
  return 1;
}

/// Runs a springs integrator for `steps` steps of dt; returns the final model (x at T) and
/// counts the force evaluations.
template <class M, class I>
M springs_run(const M& initial, I integrator, double dt, long steps, long& evaluations) {
  M m = initial;
  integrator.start(m, dt);
  for (long k = 0; k < steps; ++k) integrator.step(m, dt);
  evaluations = steps * evaluations_per_step(I::name) + 1;
  if constexpr (std::is_same_v<I, BackwardEuler>) evaluations = steps + integrator.newton_iterations + 1;
  return m;
}

/// Runs an adaptive springs integrator at tolerance tol (atol = rtol) to T, the end state from
/// its dense output; counts force evaluations and accepted/rejected steps.
template <class M, class I>
M springs_adaptive(const M& initial, I integrator, double end_time, double tol, AdaptiveStatistics& stats) {
  M m = initial;
  integrator.absolute_tolerance = integrator.relative_tolerance = tol;
  integrator.start(m, end_time);
  integrator.step(m, end_time);
  stats = integrator.statistics();
  return m;
}

// ---- the studies ------------------------------------------------------------------------------

template <class M>
void accuracy_study(const Problem<M>& p, const std::vector<long>& step_counts, const std::vector<double>& tolerances) {
  const double T = p.end_time;
  for (const std::string& name : integrator_names()) {
    with_integrator(parse_integrator(name), [&](auto integrator) {
      using I = decltype(integrator);
      if constexpr (is_adaptive_v<I>) {
        for (double tol : tolerances) {
          AdaptiveStatistics st;
          M last;
          const double cpu = cpu_time([&] { last = springs_adaptive(p.initial, integrator, T, tol, st); });
          write({"accuracy", p.name, name, "springs", 0.0, tol, st.accepted, st.force_evaluations, p.error(last), 0.0,
                 cpu});
        }
      } else {
        for (long steps : step_counts) {
          const double dt = T / static_cast<double>(steps);
          long evaluations = 0;
          M last;
          const double cpu = cpu_time([&] { last = springs_run(p.initial, integrator, dt, steps, evaluations); });
          write({"accuracy", p.name, name, "springs", dt, 0.0, steps, evaluations, p.error(last), 0.0, cpu});
        }
      }
    });
  }
  for (long steps : step_counts) {
    const double dt = T / static_cast<double>(steps);
    long evaluations = 0;
    M last;
    const double cpu = cpu_time([&] {
      evaluations = 0;
      last = odeint_rk(p.initial, T, "runge_kutta4", dt, 0.0, evaluations);
    });
    write({"accuracy", p.name, "runge_kutta4", "odeint", dt, 0.0, steps, evaluations, p.error(last), 0.0, cpu});
    if (p.damped) continue;
    for (const char* method : {"velocity_verlet", "symplectic_rkn_sb3a_mclachlan"}) {
      const double c = cpu_time([&] {
        evaluations = 0;
        last = odeint_symplectic(p.initial, T, method, dt, evaluations);
      });
      write({"accuracy", p.name, method, "odeint", dt, 0.0, steps, evaluations, p.error(last), 0.0, c});
    }
  }
  for (double tol : tolerances) {
    long evaluations = 0;
    M last;
    const double cpu = cpu_time([&] {
      evaluations = 0;
      last = odeint_rk(p.initial, T, "runge_kutta_dopri5", T / 100.0, tol, evaluations);
    });
    write({"accuracy", p.name, "runge_kutta_dopri5", "odeint", 0.0, tol, 0, evaluations, p.error(last), 0.0, cpu});
  }
}

/// Energy drift on the undamped lattice: largest |E - E0|/E0 over the run, sampled every 1 time
/// unit, against CPU time per step.
void drift_study(const LatticeModel& initial, double end_time, const std::vector<double>& dts) {
  const double e0 = initial.energies(initial.system.v).total();
  for (double dt : dts) {
    const long steps = std::lround(end_time / dt);
    const long every = std::max(1L, std::lround(1.0 / dt));
    for (const std::string& name : integrator_names()) {
      with_integrator(parse_integrator(name), [&](auto integrator) {
        using I = decltype(integrator);
        if constexpr (is_adaptive_v<I>) return;  // fixed dt only: the drift study is per dt
        LatticeModel m = initial;
        Matrix<2> v_n = m.system.v;
        double worst = 0.0;
        const std::clock_t t0 = std::clock();
        integrator.start(m, dt);
        for (long k = 1; k <= steps && std::isfinite(worst); ++k) {
          integrator.step(m, dt);
          if (k % every == 0) {
            integrator.synchronized_velocity(m.system, dt, v_n);
            worst = std::max(worst, relative_energy_error(m.energies(v_n).total(), e0));
          }
        }
        const double cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
        write({"drift", "lattice_undamped", name, "springs", dt, 0.0, steps, steps * evaluations_per_step(name) + 1,
               0.0, worst, cpu});
      });
    }
    for (const char* method : {"velocity_verlet", "symplectic_rkn_sb3a_mclachlan"}) {
      LatticeModel m = initial;
      long evaluations = 0;
      double worst = 0.0;
      const std::clock_t t0 = std::clock();
      for (long k = 0; k < steps / every; ++k) {
        m = odeint_symplectic(m, static_cast<double>(every) * dt, method, dt, evaluations);
        worst = std::max(worst, relative_energy_error(m.energies(m.system.v).total(), e0));
      }
      const double cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
      write({"drift", "lattice_undamped", method, "odeint", dt, 0.0, steps, evaluations, 0.0, worst, cpu});
    }
  }
}

// ---- the problems -----------------------------------------------------------------------------

Problem<SpringModel2> oscillator() {
  const double ks = 4.0, m = 1.0, L = 1.0, A = 0.3, T = 10.0;
  Problem<SpringModel2> p;
  p.name = "oscillator";
  p.end_time = T;
  p.initial.system.resize(2, m);
  p.initial.system.set_fixed(0);
  p.initial.system.x.row(1) << L + A, 0.0;
  p.initial.forces.get<SpringForce>().springs = SpringList::build(2, {Spring{0, 1, L, ks, 0.0}});
  p.error = [=](const SpringModel2& s) { return std::abs(s.system.x(1, 0) - (L + A * std::cos(std::sqrt(ks / m) * T))); };
  return p;
}

Problem<scenes::TwoBodyModel> rotating() {
  scenes::TwoBodyDefinition d;
  d.speed = 5.0;
  Problem<scenes::TwoBodyModel> p;
  p.name = "rotating";
  p.end_time = 5.0;
  p.initial = scenes::make_two_body(d);
  analysis::RotatingSpring orbit;
  orbit.mass = d.mass;
  orbit.ks = d.ks;
  orbit.rest_length = d.rest_length;
  orbit.angular_momentum = p.initial.system.angular_momentum();
  // Reduced orbit [l, l', theta], solved tightly.
  const double mu = orbit.reduced_mass(), J = orbit.angular_momentum;
  State y{d.separation, 0.0, 0.0};
  auto radial = [&](const State& s, State& dsdt, double) {
    dsdt[0] = s[1];
    dsdt[1] = (J * J / (mu * s[0] * s[0] * s[0]) - orbit.ks * (s[0] - orbit.rest_length)) / mu;
    dsdt[2] = orbit.angular_velocity(s[0]);
  };
  odeint::integrate_adaptive(odeint::make_controlled(1e-14, 1e-14, odeint::runge_kutta_dopri5<State>()), radial, y,
                             0.0, p.end_time, 1e-4);
  const Vector2 expected(y[0] * std::cos(y[2]), y[0] * std::sin(y[2]));
  p.error = [expected](const scenes::TwoBodyModel& s) {
    return (Vector2(s.system.x.row(1) - s.system.x.row(0)) - expected).norm();
  };
  return p;
}

/// The ex3 object (8 x 4, perturbed) sliding at vx = 5, without collisions.
LatticeModel lattice_model(double kd, double g) {
  LatticeModel m = benchmarks::perturbed_lattice(8, 4, kd, g);
  m.system.v.col(0).setConstant(5.0);
  return m;
}

Problem<LatticeModel> lattice() {
  Problem<LatticeModel> p;
  p.name = "lattice";
  p.end_time = 2.0;
  p.damped = true;
  p.initial = lattice_model(0.5, 1.0);
  long evaluations = 0;
  const LatticeModel reference = odeint_rk(p.initial, p.end_time, "runge_kutta_dopri5", 1e-4, 1e-13, evaluations);
  p.error = [x = reference.system.x](const LatticeModel& s) { return (s.system.x - x).rowwise().norm().maxCoeff(); };
  return p;
}

/// first, first/sqrt(10), first/10, ... down to last (tolerances for the adaptive methods).
std::vector<double> half_decades(double first, double last) {
  std::vector<double> out;
  for (int k = 0; first * std::pow(10.0, -0.5 * k) >= last * 0.999; ++k) out.push_back(first * std::pow(10.0, -0.5 * k));
  return out;
}

std::vector<long> geometric(long first, long last, bool quick) {
  std::vector<long> out;
  for (long n = first; n <= last; n *= quick ? 8 : 2) out.push_back(n);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--quick") {
      quick = true;
    } else if (!arg.empty() && arg[0] != '-') {
      csv_path = arg;
    } else {
      std::fprintf(stderr, "usage: work_precision [RESULTS.csv] [--quick]\n");
      return 2;
    }
  }
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "study,problem,method,library,dt,tolerance,steps,force_evaluations,error,energy_error,cpu_seconds,"
           "ns_per_step\n";
  }
  const std::vector<double> tolerances =
      quick ? std::vector<double>{1e-4, 1e-8} : half_decades(1e-3, 1e-11);
  accuracy_study(oscillator(), geometric(40, quick ? 320 : 81920, quick), tolerances);
  accuracy_study(rotating(), geometric(100, quick ? 800 : 102400, quick), tolerances);
  accuracy_study(lattice(), geometric(50, quick ? 400 : 51200, quick), tolerances);
  drift_study(lattice_model(0.0, 0.0), quick ? 20.0 : 1000.0,
              quick ? std::vector<double>{0.01} : std::vector<double>{0.04, 0.02, 0.01, 0.005, 0.0025});
  return 0;
}
