#pragma once
/// \file gas.hpp
/// Bonus exercise 3 (section 3.8): a hard-sphere gas in a box, event-driven (HardSphereGas).
/// (a) the gas law PV = NkT (Eq. 35) with the pressure measured as the momentum delivered to the
///     walls per time and area, P = (dp/dt) / A (Eq. 36), and the kinetic energy over time;
/// (b) compression from 64 times the volume of (a) to that volume at a constant wall speed, the
///     temperature against the box side.
/// Apps and tests both run these. SI units throughout: m, s, kg, J, K, Pa.
/// Volumes and areas are those of the box the centres reach (scenes/gas_box.hpp): V = L_c^Dim,
/// A = L_c^(Dim-1), L_c = L - 2 r.

#include <springs/analysis/hard_spheres.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/event_driven/hard_sphere_gas.hpp>
#include <springs/interrupt.hpp>
#include <springs/scenes/gas_box.hpp>
#include <springs/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace springs::experiments {

/// Draws frames at simulation times t = 0, interval, 2 interval, ...: the experiments advance the
/// gas to each frame time (free flight) and call `draw`. interval 0 = no frames.
template <int Dim>
struct GasFrames {
  double interval = 0.0;  ///< simulation time between frames [s]
  std::function<void(const event_driven::HardSphereGas<Dim>&)> draw;
};

/// Events between two checks for a stop request: about 0.05-0.2 s of work at any N (the cost of
/// an event grows only slowly with N), so a signal ends a run of any size within a second.
inline constexpr std::int64_t gas_stop_check_events = std::int64_t{1} << 17;

/// Advances `gas` to time t, drawing the frames due on the way (`next_frame` is the next frame
/// time). Returns false, short of t, when a stop was requested (interrupt_requested()) on the way.
template <int Dim>
[[nodiscard]] bool advance_with_frames(event_driven::HardSphereGas<Dim>& gas, double t, const GasFrames<Dim>& frames,
                                       double& next_frame) {
  const auto advance = [&gas](double to) {
    while (!gas.advance_toward(to, gas_stop_check_events)) {
      if (interrupt_requested()) return false;
    }
    return true;
  };
  if (frames.interval > 0.0 && frames.draw) {
    while (next_frame <= t) {
      if (!advance(next_frame)) return false;
      frames.draw(gas);
      next_frame += frames.interval;
    }
  }
  return advance(t);
}

/// Stops with a SimulationError when the kinetic energy is not what the walls' work made it: the
/// collisions are elastic, so E_k(t) - E_k(0) - W(t) is round-off (about 1e-16 per event).
template <int Dim>
void check_energy(const event_driven::HardSphereGas<Dim>& gas, double e0) {
  double work = 0.0;
  for (double w : gas.tally().wall_work) work += w;
  const double e = gas.kinetic_energy();
  const double scale = std::max(e0, e);
  if (!std::isfinite(e) || std::abs(e - e0 - work) > 1e-9 * scale) {
    std::ostringstream m;
    m << "kinetic energy " << e << " J differs from the initial " << e0 << " J plus the walls' work " << work
      << " J by more than 1e-9 relative after " << gas.tally().events()
      << " events; likely cause: a collision was missed or an overlap grew (a bug, please report)";
    throw SimulationError(static_cast<long>(gas.tally().events()), gas.time(), -1, m.str());
  }
}

// ---- Part (a): the gas law -------------------------------------------------------------------

struct GasLawSettings {
  double block_crossings = 50.0;  ///< block length in box-crossing times L_c / sqrt(kT/m)
  double target_error = 0.003;    ///< stop when the wall pressure's relative standard error is below this
  long min_blocks = 20;           ///< at least this many blocks
  long max_blocks = 100000;       ///< at most this many
};

/// One block of part (a).
struct GasLawBlock {
  double t_end = 0.0;           ///< [s]
  double kinetic_energy = 0.0;  ///< E_k at the block's end [J]
  double pressure_wall = 0.0;   ///< sum |dp| / (t A) over the block, Eq. 36 [Pa]
  double pressure_virial = 0.0; ///< (N k T + W / (Dim t)) / V over the block [Pa]
  std::int64_t pair_collisions = 0, wall_collisions = 0;  ///< in the block
};

struct GasLawResult {
  RunStatus status = RunStatus::completed;
  double centre_side = 0.0, box_side = 0.0, volume = 0.0;  ///< L_c, L [m]; V = L_c^Dim [m^Dim]
  double packing_fraction = 0.0;
  double temperature = 0.0;              ///< from the kinetic energy [K]
  double block_duration = 0.0;           ///< [s]
  long blocks = 0;
  double time = 0.0;                     ///< simulated [s]
  analysis::MeanError pressure_wall, pressure_virial;  ///< [Pa]
  double pressure_wall_error_double_blocks = 0.0;  ///< the standard error from blocks twice as long [Pa]
  double pressure_ideal = 0.0;           ///< N k T / V [Pa]
  double pressure_ideal_box_volume = 0.0;///< N k T / L^Dim, the wall-to-wall volume [Pa]
  double pressure_second_virial = 0.0;   ///< N k T / V (1 + B2 N / V) [Pa]
  double pressure_carnahan_starling = 0.0; ///< N k T Z(eta) / V [Pa]
  double pressure_finite_box = 0.0;      ///< N k T Z_box / V, the walls' effect on the pair term included [Pa]
  double kinetic_energy_initial = 0.0, kinetic_energy_max_relative_change = 0.0;
  std::int64_t pair_collisions = 0, wall_collisions = 0, events = 0;
  double mean_free_time = 0.0;           ///< measured N t / (2 pair collisions) [s]
  double mean_free_time_enskog = 0.0;    ///< [s]
  std::string answer;                    ///< the answer in words (part of GasStudy's)
};

/// Part (a): the gas at rest in its box, the pressure measured in blocks until its relative
/// standard error is at most the target. `on_block` sees every block (CSV rows).
template <int Dim>
GasLawResult run_gas_law(const scenes::GasDefinition& g, const GasLawSettings& s,
                         const std::function<void(const GasLawBlock&)>& on_block = {}, const GasFrames<Dim>& frames = {}) {
  GasLawResult r;
  r.centre_side = scenes::centre_side<Dim>(g);
  r.box_side = r.centre_side + 2.0 * g.radius;
  r.volume = std::pow(r.centre_side, Dim);
  r.packing_fraction = analysis::packing_fraction<Dim>(g.particles, g.radius, r.volume);
  event_driven::HardSphereGas<Dim> gas(scenes::initial_state<Dim>(g, r.centre_side), g.radius,
                                       event_driven::Box<Dim>::cube(r.box_side));
  const double n = static_cast<double>(g.particles);
  r.kinetic_energy_initial = gas.kinetic_energy();
  r.temperature = analysis::temperature_of<Dim>(r.kinetic_energy_initial, g.particles);
  // Block length: the wall impulse forgets its past within a few box-crossing (and free-flight)
  // times, so blocks of 50 crossing times are nearly independent; merge_pairs checks it.
  r.block_duration = s.block_crossings * r.centre_side / std::sqrt(analysis::boltzmann * r.temperature / g.mass);
  const double area = 2.0 * Dim * std::pow(r.centre_side, Dim - 1);  // all walls of the centre box
  const double nkt = n * analysis::boltzmann * r.temperature;
  std::vector<double> p_wall, p_virial;
  double impulse_before = 0.0, virial_before = 0.0, next_frame = 0.0;
  std::int64_t pairs_before = 0, walls_before = 0;
  for (long b = 0; b < s.max_blocks; ++b) {
    const double t_end = static_cast<double>(b + 1) * r.block_duration;
    if (interrupt_requested() || !advance_with_frames(gas, t_end, frames, next_frame)) {
      r.status = RunStatus::interrupted;  // a block cut short is not one: it is left out
      break;
    }
    check_energy(gas, r.kinetic_energy_initial);
    const auto& tally = gas.tally();
    double impulse = 0.0;
    for (double i : tally.wall_impulse) impulse += i;
    GasLawBlock block;
    block.t_end = t_end;
    block.kinetic_energy = gas.kinetic_energy();
    block.pressure_wall = (impulse - impulse_before) / (r.block_duration * area);
    block.pressure_virial = (nkt + (tally.pair_virial - virial_before) / (Dim * r.block_duration)) / r.volume;
    block.pair_collisions = tally.pair_collisions - pairs_before;
    block.wall_collisions = tally.wall_collisions - walls_before;
    impulse_before = impulse;
    virial_before = tally.pair_virial;
    pairs_before = tally.pair_collisions;
    walls_before = tally.wall_collisions;
    p_wall.push_back(block.pressure_wall);
    p_virial.push_back(block.pressure_virial);
    r.kinetic_energy_max_relative_change =
        std::max(r.kinetic_energy_max_relative_change, std::abs(block.kinetic_energy / r.kinetic_energy_initial - 1.0));
    if (on_block) on_block(block);
    r.blocks = b + 1;
    r.pressure_wall = analysis::mean_and_error(p_wall);
    if (r.blocks >= s.min_blocks && r.pressure_wall.error <= s.target_error * r.pressure_wall.mean) break;
  }
  r.time = gas.time();
  r.pressure_wall = analysis::mean_and_error(p_wall);
  r.pressure_virial = analysis::mean_and_error(p_virial);
  r.pressure_wall_error_double_blocks = analysis::mean_and_error(analysis::merge_pairs(p_wall)).error;
  r.pressure_ideal = nkt / r.volume;
  r.pressure_ideal_box_volume = nkt / std::pow(r.box_side, Dim);
  r.pressure_second_virial = r.pressure_ideal * (1.0 + analysis::second_virial<Dim>(2.0 * g.radius) * n / r.volume);
  r.pressure_carnahan_starling = r.pressure_ideal * analysis::compressibility<Dim>(r.packing_fraction);
  r.pressure_finite_box =
      r.pressure_ideal * analysis::finite_box_compressibility<Dim>(g.particles, 2.0 * g.radius, r.centre_side);
  r.pair_collisions = gas.tally().pair_collisions;
  r.wall_collisions = gas.tally().wall_collisions;
  r.events = gas.tally().events();
  r.mean_free_time = r.pair_collisions > 0 ? n * r.time / (2.0 * static_cast<double>(r.pair_collisions)) : 0.0;
  r.mean_free_time_enskog =
      analysis::mean_free_time<Dim>(n / r.volume, 2.0 * g.radius, r.temperature, g.mass, r.packing_fraction);
  std::ostringstream a;
  a << "(a) P on the walls = " << r.pressure_wall.mean << " +- " << r.pressure_wall.error << " Pa over " << r.blocks
    << " blocks of " << r.block_duration << " s (" << r.pair_collisions << " pair and " << r.wall_collisions
    << " wall collisions); NkT/V = " << r.pressure_ideal << " Pa at the measured T = " << r.temperature
    << " K, ratio " << r.pressure_wall.mean / r.pressure_ideal << " +- " << r.pressure_wall.error / r.pressure_ideal
    << ". Hard spheres: B2 " << r.pressure_second_virial << ", Carnahan-Starling " << r.pressure_carnahan_starling
    << ", with the walls' cut of the pair term " << r.pressure_finite_box << " Pa. Virial pressure "
    << r.pressure_virial.mean << " +- " << r.pressure_virial.error << " Pa. E_k conserved to "
    << r.kinetic_energy_max_relative_change << " relative.\n";
  r.answer = a.str();
  return r;
}

// ---- Part (b): compression -------------------------------------------------------------------

struct CompressionSettings {
  double volume_factor = 64.0;  ///< initial centre volume / final (that of part a)
  double wall_speed = 1.0;      ///< u: every wall moves inward at u, the side shrinks at 2u [m/s]
  long samples = 200;           ///< rows of T against the side
};

/// One sample of part (b).
struct CompressionSample {
  double t = 0.0;               ///< [s]
  double box_side = 0.0;        ///< L, wall to wall [m]
  double centre_side = 0.0;     ///< L_c = L - 2r [m]
  double kinetic_energy = 0.0;  ///< [J]
  double temperature = 0.0;     ///< 2 E_k / (Dim N k) [K]
  double temperature_adiabat_ideal = 0.0;  ///< T_0 (V_0 / V)^(2/Dim) [K]
  double temperature_adiabat_hard_spheres = 0.0;  ///< the Carnahan-Starling adiabat [K]
  double wall_work = 0.0;       ///< work done by the walls so far [J]
};

struct CompressionResult {
  RunStatus status = RunStatus::completed;
  double wall_speed = 0.0, thermal_speed = 0.0;  ///< u and sqrt(k T_0 / m) [m/s]
  double centre_side_initial = 0.0, centre_side_final = 0.0;  ///< [m]
  double box_side_initial = 0.0, box_side_final = 0.0;        ///< [m]
  double duration = 0.0;                       ///< (L_c0 - L_c1) / (2u) [s]
  double temperature_initial = 0.0, temperature_final = 0.0;  ///< [K]
  double ratio = 0.0;                          ///< T_final / T_0
  double ratio_adiabat_ideal = 0.0;            ///< (V_0/V_1)^(2/Dim) of the centre volumes (16 for 64x)
  double ratio_adiabat_hard_spheres = 0.0;     ///< Carnahan-Starling adiabat
  double ratio_adiabat_closed_box = 0.0;       ///< the adiabat of hard spheres in this closed box
  double ratio_adiabat_box_volume = 0.0;       ///< the ideal adiabat with wall-to-wall volumes
  double wall_work = 0.0;                      ///< [J]
  double energy_balance_error = 0.0;           ///< |E_k(end) - E_k(0) - W| / E_k(end)
  std::int64_t pair_collisions = 0, wall_collisions = 0, events = 0;
  std::string answer;                          ///< the answer in words (part of GasStudy's)
};

/// Part (b): start in a cube of volume_factor times part (a)'s centre volume at the temperature
/// of the definition, move all six (2 Dim) walls inward at u until the centre volume is part (a)'s.
template <int Dim>
CompressionResult run_compression(const scenes::GasDefinition& g, const CompressionSettings& s,
                                  const std::function<void(const CompressionSample&)>& on_sample = {},
                                  const GasFrames<Dim>& frames = {}) {
  if (!(s.volume_factor >= 1.0) || !(s.wall_speed > 0.0) || s.samples < 1) {
    throw std::invalid_argument("run_compression: need volume_factor >= 1, wall_speed > 0 and samples >= 1");
  }
  CompressionResult r;
  r.wall_speed = s.wall_speed;
  r.centre_side_final = scenes::centre_side<Dim>(g);
  scenes::validate<Dim>(g, r.centre_side_final);  // the spheres must fit at the end
  r.centre_side_initial = r.centre_side_final * std::pow(s.volume_factor, 1.0 / Dim);
  r.box_side_initial = r.centre_side_initial + 2.0 * g.radius;
  r.box_side_final = r.centre_side_final + 2.0 * g.radius;
  r.duration = (r.centre_side_initial - r.centre_side_final) / (2.0 * s.wall_speed);
  const auto box = event_driven::Box<Dim>::shrinking_cube(r.box_side_initial, s.wall_speed);
  event_driven::HardSphereGas<Dim> gas(scenes::initial_state<Dim>(g, r.centre_side_initial), g.radius, box);
  const double e0 = gas.kinetic_energy();
  r.temperature_initial = analysis::temperature_of<Dim>(e0, g.particles);
  r.thermal_speed = std::sqrt(analysis::boltzmann * r.temperature_initial / g.mass);
  const double v0 = std::pow(r.centre_side_initial, Dim);
  double next_frame = 0.0;
  auto sample = [&](double t) {
    CompressionSample c;
    c.t = t;
    c.box_side = box.side(0, t);
    c.centre_side = c.box_side - 2.0 * g.radius;
    c.kinetic_energy = gas.kinetic_energy();
    c.temperature = analysis::temperature_of<Dim>(c.kinetic_energy, g.particles);
    const double v = std::pow(c.centre_side, Dim);
    c.temperature_adiabat_ideal =
        r.temperature_initial * analysis::adiabat_temperature_ratio<Dim>(g.particles, g.radius, v0, v, true);
    c.temperature_adiabat_hard_spheres =
        r.temperature_initial * analysis::adiabat_temperature_ratio<Dim>(g.particles, g.radius, v0, v);
    c.wall_work = 0.0;
    for (double w : gas.tally().wall_work) c.wall_work += w;
    if (on_sample) on_sample(c);
    return c;
  };
  CompressionSample last = sample(0.0);
  for (long k = 1; k <= s.samples; ++k) {
    // The last sample lands exactly on the end time, the others evenly before it.
    const double t = k == s.samples ? r.duration : r.duration * static_cast<double>(k) / static_cast<double>(s.samples);
    if (interrupt_requested() || !advance_with_frames(gas, t, frames, next_frame)) {
      r.status = RunStatus::interrupted;
      break;
    }
    check_energy(gas, e0);
    last = sample(t);
  }
  r.temperature_final = last.temperature;
  r.ratio = r.temperature_final / r.temperature_initial;
  const double v1 = std::pow(last.centre_side, Dim);
  r.ratio_adiabat_ideal = analysis::adiabat_temperature_ratio<Dim>(g.particles, g.radius, v0, v1, true);
  r.ratio_adiabat_hard_spheres = analysis::adiabat_temperature_ratio<Dim>(g.particles, g.radius, v0, v1);
  r.ratio_adiabat_closed_box = analysis::closed_box_adiabat_temperature_ratio<Dim>(g.particles, g.radius, v0, v1);
  r.ratio_adiabat_box_volume = std::pow(r.box_side_initial / last.box_side, 2.0);
  r.wall_work = last.wall_work;
  r.energy_balance_error = std::abs(last.kinetic_energy - e0 - r.wall_work) / last.kinetic_energy;
  r.pair_collisions = gas.tally().pair_collisions;
  r.wall_collisions = gas.tally().wall_collisions;
  r.events = gas.tally().events();
  std::ostringstream a;
  a << "(b) walls closing at u = " << r.wall_speed << " m/s (u/sqrt(kT/m) = " << r.wall_speed / r.thermal_speed
    << "), side " << r.box_side_initial << " -> " << r.box_side_final << " m in " << r.duration << " s: T "
    << r.temperature_initial << " -> " << r.temperature_final << " K, a factor " << r.ratio
    << "; the adiabat T V^(2/3) = const gives " << r.ratio_adiabat_ideal << ", with hard spheres "
    << r.ratio_adiabat_hard_spheres << ", in this closed box " << r.ratio_adiabat_closed_box << ". The walls did " << r.wall_work
    << " J of work on the molecules they hit, which is where the heat comes from.\n";
  r.answer = a.str();
  return r;
}

// ---- The exercise: both parts and a sweep of wall speeds -------------------------------------

/// What to run of bonus exercise 3.
struct GasStudySettings {
  bool part_a = true, part_b = true;
  GasLawSettings law;
  CompressionSettings compression;
  std::vector<double> sweep_speeds;  ///< part (b) again at each of these wall speeds [m/s]
};

/// What the study's runs report as they go: part (a)'s blocks, part (b)'s samples, each wall
/// speed of the sweep, and the frames of (a) and (b).
template <int Dim>
struct GasStudyObservers {
  std::function<void(const GasLawBlock&)> on_block;
  std::function<void(const CompressionSample&)> on_sample;
  std::function<void(const CompressionResult&)> on_sweep_point;
  GasFrames<Dim> frames_a, frames_b;
};

/// Bonus exercise 3 as a whole.
struct GasStudy {
  RunStatus status = RunStatus::completed;
  double centre_volume = 0.0;      ///< V = N k T / P of part (a) [m^3]
  double centre_side = 0.0;        ///< L_c = V^(1/3) [m]
  double box_side = 0.0;           ///< L = L_c + 2 r [m]
  double temperature_drawn = 0.0;  ///< temperature of the drawn velocities [K]
  std::optional<GasLawResult> a;
  std::optional<CompressionResult> b;
  std::vector<CompressionResult> b_sweep;
  double wall_seconds = 0.0;       ///< [s]
  std::string answer;              ///< the answers in words
};

/// Runs part (a), then (b) and its sweep, each only if the one before was not interrupted.
template <int Dim>
GasStudy run_gas_study(const scenes::GasDefinition& g, const GasStudySettings& s,
                       const GasStudyObservers<Dim>& observers = {}) {
  const auto wall_start = std::chrono::steady_clock::now();
  GasStudy r;
  r.centre_volume = scenes::centre_volume<Dim>(g);
  r.centre_side = scenes::centre_side<Dim>(g);
  r.box_side = r.centre_side + 2.0 * g.radius;
  r.temperature_drawn = analysis::temperature_of<Dim>(
      0.5 * g.mass * scenes::initial_state<Dim>(g, r.centre_side).v.squaredNorm(), g.particles);
  std::ostringstream answer;
  if (s.part_a) {
    r.a = run_gas_law<Dim>(g, s.law, observers.on_block, observers.frames_a);
    r.status = r.a->status;
    answer << r.a->answer;
  }
  if (s.part_b && r.status != RunStatus::interrupted) {
    r.b = run_compression<Dim>(g, s.compression, observers.on_sample, observers.frames_b);
    r.status = r.b->status;
    answer << r.b->answer;
    for (std::size_t k = 0; k < s.sweep_speeds.size() && r.status != RunStatus::interrupted; ++k) {
      if (interrupt_requested()) {
        r.status = RunStatus::interrupted;
        break;
      }
      CompressionSettings cs = s.compression;
      cs.wall_speed = s.sweep_speeds[k];
      CompressionResult c = run_compression<Dim>(g, cs);
      if (c.status == RunStatus::interrupted) {
        r.status = RunStatus::interrupted;
        break;
      }
      if (observers.on_sweep_point) observers.on_sweep_point(c);
      answer << "    u = " << cs.wall_speed << " m/s: T_final/T_0 = " << c.ratio << "\n";
      r.b_sweep.push_back(std::move(c));
    }
  }
  r.answer = answer.str();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

// ---- Field tables (springs/io/describe.hpp) ----------------------------------------------------

/// One wall speed of part (b)'s sweep, a row of its CSV file.
struct WallSpeedRow {
  const CompressionResult* result = nullptr;
};
template <class F>
void describe(F& f, const WallSpeedRow& w) {
  static const CompressionResult none;
  const CompressionResult& c = w.result ? *w.result : none;
  f.field("u", c.wall_speed, "m/s", "wall speed");
  f.field("u/v_thermal", c.wall_speed / c.thermal_speed, "1", "wall speed over the thermal speed sqrt(k T_0 / m)");
  f.field("T_final/T_0", c.ratio, "1", "temperature ratio of the compression");
  f.field("adiabat_ideal", c.ratio_adiabat_ideal, "1", "(V_0 / V_1)^(2/3), the ideal gas's adiabat");
  f.field("adiabat_hard_spheres", c.ratio_adiabat_hard_spheres, "1", "the Carnahan-Starling adiabat");
  f.field("adiabat_closed_box", c.ratio_adiabat_closed_box, "1", "the adiabat of hard spheres in this closed box");
}

/// A row of part (a)'s time series, one per block.
template <class F>
void describe(F& f, const GasLawBlock& b) {
  f.field("t", b.t_end, "s", "end of the block");
  f.field("E_k", b.kinetic_energy, "J", "kinetic energy at the block's end");
  f.field("P_wall", b.pressure_wall, "Pa", "wall pressure over the block, sum |dp| / (t A) (Eq. 36)");
  f.field("P_virial", b.pressure_virial, "Pa", "pressure from the collision virial, (N k T + W / (3 t)) / V");
  f.field("pair_collisions", static_cast<double>(b.pair_collisions), "1", "pair collisions in the block");
  f.field("wall_collisions", static_cast<double>(b.wall_collisions), "1", "wall collisions in the block");
}

template <class F>
void describe(F& f, const GasLawResult& r) {
  f.field("status", std::string(run_status_name(r.status)), "", "how part (a) ended");
  f.field("temperature_K", r.temperature, "K", "temperature from the kinetic energy, 2 E_k / (3 N k)");
  f.field("packing_fraction", r.packing_fraction, "1", "N v_sphere / V");
  f.field("block_duration_s", r.block_duration, "s", "length of a block of the pressure's error estimate");
  f.field("blocks", r.blocks, "1", "blocks run");
  f.field("time_s", r.time, "s", "simulated time");
  f.answer("pressure_wall_Pa", r.pressure_wall.mean, r.pressure_wall.error, "Pa",
           "pressure on the walls, sum |dp| / (t A) (Eq. 36); its error from the block means");
  f.field("pressure_wall_error_double_blocks_Pa", r.pressure_wall_error_double_blocks, "Pa",
          "the same error from blocks twice as long (close to it: the blocks are independent)");
  f.answer("pressure_virial_Pa", r.pressure_virial.mean, r.pressure_virial.error, "Pa",
           "pressure from the collision virial, (N k T + W / (3 t)) / V");
  f.answer("pressure_ideal_Pa", r.pressure_ideal, "Pa", "N k T / V, the ideal gas law (Eq. 35)");
  f.field("pressure_ideal_wall_to_wall_volume_Pa", r.pressure_ideal_box_volume, "Pa",
          "N k T / L^3, with the wall-to-wall volume instead of the centres'");
  f.field("pressure_second_virial_Pa", r.pressure_second_virial, "Pa", "N k T / V (1 + B2 N / V), hard spheres");
  f.field("pressure_carnahan_starling_Pa", r.pressure_carnahan_starling, "Pa", "N k T Z(eta) / V, Carnahan-Starling");
  f.answer("pressure_finite_box_Pa", r.pressure_finite_box, "Pa",
           "N k T Z_box / V, hard spheres with the walls' cut of the pair term");
  f.answer("ratio_wall_to_ideal", r.pressure_wall.mean / r.pressure_ideal, r.pressure_wall.error / r.pressure_ideal, "1",
           "P V / (N k T)");
  f.field("kinetic_energy_initial_J", r.kinetic_energy_initial, "J", "kinetic energy at t = 0");
  f.answer("kinetic_energy_max_relative_change", r.kinetic_energy_max_relative_change, "1",
           "largest |E_k / E_k(0) - 1| over the blocks: the collisions are elastic");
  f.field("pair_collisions", static_cast<double>(r.pair_collisions), "1", "pair collisions");
  f.field("wall_collisions", static_cast<double>(r.wall_collisions), "1", "wall collisions");
  f.field("events", static_cast<double>(r.events), "1", "events processed (collisions and cell crossings)");
  f.field("mean_free_time_s", r.mean_free_time, "s", "measured N t / (2 pair collisions)");
  f.field("mean_free_time_enskog_s", r.mean_free_time_enskog, "s", "Enskog's mean time between pair collisions");
}

/// A row of part (b)'s time series.
template <class F>
void describe(F& f, const CompressionSample& c) {
  f.field("t", c.t, "s", "time");
  f.field("L", c.box_side, "m", "wall-to-wall side of the box");
  f.field("L_c", c.centre_side, "m", "side the centres reach, L - 2r");
  f.field("E_k", c.kinetic_energy, "J", "kinetic energy");
  f.field("T", c.temperature, "K", "temperature, 2 E_k / (3 N k)");
  f.field("T_adiabat_ideal", c.temperature_adiabat_ideal, "K", "T_0 (V_0 / V)^(2/3), the ideal gas's adiabat");
  f.field("T_adiabat_hard_spheres", c.temperature_adiabat_hard_spheres, "K", "the Carnahan-Starling adiabat");
  f.field("W_walls", c.wall_work, "J", "work the walls did on the molecules so far");
}

template <class F>
void describe(F& f, const CompressionResult& c) {
  f.field("status", std::string(run_status_name(c.status)), "", "how the compression ended");
  f.field("wall_speed_m_per_s", c.wall_speed, "m/s", "u, the speed of every wall");
  f.field("thermal_speed_m_per_s", c.thermal_speed, "m/s", "sqrt(k T_0 / m)");
  f.field("box_side_initial_m", c.box_side_initial, "m", "wall-to-wall side at the start");
  f.field("box_side_final_m", c.box_side_final, "m", "wall-to-wall side at the end");
  f.field("duration_s", c.duration, "s", "time the walls moved");
  f.field("temperature_initial_K", c.temperature_initial, "K", "temperature at the start");
  f.answer("temperature_final_K", c.temperature_final, "K", "temperature at the end");
  f.answer("ratio", c.ratio, "1", "T_final / T_0");
  f.answer("ratio_adiabat_ideal", c.ratio_adiabat_ideal, "1", "(V_0 / V_1)^(2/3), the ideal gas's adiabat");
  f.field("ratio_adiabat_hard_spheres", c.ratio_adiabat_hard_spheres, "1", "the Carnahan-Starling adiabat");
  f.answer("ratio_adiabat_closed_box", c.ratio_adiabat_closed_box, "1",
           "the adiabat of hard spheres in this closed box (the walls' cut of the pair term)");
  f.field("ratio_adiabat_wall_to_wall_volume", c.ratio_adiabat_box_volume, "1",
          "the ideal adiabat with wall-to-wall volumes");
  f.field("wall_work_J", c.wall_work, "J", "work the walls did");
  f.field("energy_balance_error", c.energy_balance_error, "1", "|E_k(end) - E_k(0) - W| / E_k(end)");
  f.field("pair_collisions", static_cast<double>(c.pair_collisions), "1", "pair collisions");
  f.field("wall_collisions", static_cast<double>(c.wall_collisions), "1", "wall collisions");
}

template <class F>
void describe(F& f, const GasStudy& r) {
  f.field("centre_volume_m3", r.centre_volume, "m^3", "V = N k T / P, the volume the centres reach in part (a)");
  f.field("centre_side_m", r.centre_side, "m", "L_c = V^(1/3)");
  f.field("box_side_m", r.box_side, "m", "L = L_c + 2 r, wall to wall");
  f.field("temperature_drawn_K", r.temperature_drawn, "K", "temperature of the drawn velocities");
  f.optional("a", r.a, "part (a): the gas law");
  f.optional("b", r.b, "part (b): the compression");
  f.list("b_sweep", r.b_sweep, "part (b) at each of --sweep-speeds (empty without them)");
  f.field("wall_seconds", r.wall_seconds, "s", "run time");
  f.answer("answer", r.answer, "", "the answers in words: part (a), part (b) and its sweep");
}

}  // namespace springs::experiments
