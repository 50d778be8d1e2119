/// bonus3_gas: bonus exercise 3 (section 3.8), a hard-sphere gas in a box, event-driven.
///   (a) PV = NkT (Eq. 35) with P = (dp/dt) / A (Eq. 36) measured on the walls; E_k over time.
///   (b) compression from 64 times the volume of (a) to it at a constant wall speed; T against the side.
///   --seeds N: the answers over N independent gases (experiments/gas_ensemble.hpp).
/// SI units throughout (m, s, kg, J, K, Pa), as the exercise asks.

#include "common/app.hpp"
#include "common/memory.hpp"
#include "common/frames.hpp"
#include "common/gas_frames.hpp"

#include "common/run.hpp"

#include <springs/experiments/gas.hpp>
#include <springs/experiments/gas_ensemble.hpp>
#include <springs/io/describe.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace springs;
using namespace springs::analysis;
using namespace springs::experiments;
using namespace springs::scenes;

namespace {

struct GasAppDefinition {
  GasDefinition gas;
  std::string part = "both";             ///< a, b or both
  std::string velocities = "maxwell";    ///< maxwell (Maxwell-Boltzmann) or text (the literal f(v))
  GasLawSettings law;
  CompressionSettings compression;
  std::string sweep_speeds;              ///< comma-separated wall speeds for a sweep of part b [m/s]
  long seeds = 1;                        ///< independent gases (seeds seed, seed+1, ...)
  long threads = 0;                      ///< their worker threads; 0 = one per core
  double radius_scale = 4.0;             ///< spheres drawn this many times their radius in frames
  double max_memory = 0.0;  ///< --max-memory [GiB]
  std::string out = "out/bonus3_gas";
  app::FrameOptions frames;
};

/// The frames of one part in OUT/frames_<part>, when asked for: the recorder (owned by the run)
/// and the experiment's hook that draws into it.
GasFrames<3> part_frames(app::Run& run, const GasAppDefinition& d, const std::string& part, double unit) {
  GasFrames<3> hook;
  if (!d.frames.enabled) return hook;
  auto* r = run.frames(std::make_unique<app::GasFrameRecorder>(d.frames, run.folder() / ("frames_" + part), unit,
                                                                d.radius_scale),
                       part);
  hook.interval = d.frames.speed / d.frames.fps;
  hook.draw = [r](const event_driven::HardSphereGas<3>& gas) { r->draw(gas); };
  return hook;
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("bonus3_gas", [&]() -> int {
    GasAppDefinition d;
    GasDefinition& g = d.gas;
    app::Parameters p("bonus3_gas",
                      "Bonus exercise 3 (section 3.8): N hard spheres in a box, exact event-driven dynamics (no dt).\n"
                      "(a) the pressure on the walls, P = sum |dp| / (t A) (Eq. 36), against PV = NkT (Eq. 35) and the\n"
                      "hard-sphere corrections, and the kinetic energy over time; (b) the walls close at --wall-speed from\n"
                      "--volume-factor times the volume of (a) to it, the temperature against the box side. SI units.\n"
                      "V = NkT/P is the volume the centres reach: the walls are L = V^(1/3) + 2r apart.",
                      io::UnitSystem::si);
    p.add("part", d.part, "which part to run", {"a", "b", "both"});
    p.add("particles", g.particles, "number of molecules N", "1", app::Range::closed(1, 1e7));
    p.add("radius", g.radius, "molecule radius r", "m", app::Range::positive(1e-3));
    p.add("mass", g.mass, "molecule mass m (29 u: N2 is 28 u, O2 32 u)", "kg", app::Range::positive(1.0));
    p.add("temperature", g.temperature, "temperature T of the drawn velocities", "K", app::Range::positive(1e9));
    p.add("pressure", g.pressure, "pressure P that sets N/V = P/(kT)", "Pa", app::Range::positive(1e12));
    p.add("velocities", d.velocities,
          "initial velocities: maxwell = N(0, kT/m) per component; text = the text's f(v) = c exp(-m v^2/3kT) "
          "taken literally, N(0, 3kT/2m), a temperature 1.5 T",
          {"maxwell", "text"});
    p.add_flag("exact-temperature", g.exact_temperature, "rescale the drawn velocities to the temperature T exactly");
    p.add_seed(g.seed);
    p.add("seeds", d.seeds,
          "independent gases (positions and velocities of seeds seed, seed+1, ...) the answers are measured "
          "over, each running the same parts; 1 = this gas alone",
          "gases", app::Range::closed(1, 4096));
    p.add("threads", d.threads, "worker threads of the gases; 0 = one per core", "threads", app::Range::closed(0, 256));
    p.add("target-error", d.law.target_error, "(a) run until the wall pressure's relative standard error is this", "1",
          app::Range{1e-5, 0.5, false, false});
    p.add("block-crossings", d.law.block_crossings, "(a) block length for the error, in box-crossing times L_c/sqrt(kT/m)",
          "1", app::Range{0.1, 1e6, false, false});
    p.add("max-blocks", d.law.max_blocks, "(a) at most this many blocks", "blocks", app::Range::closed(20, 1e8));
    p.add("volume-factor", d.compression.volume_factor, "(b) initial volume / final volume (that of part a)", "1",
          app::Range{1.0, 1e6, true, false});
    p.add("wall-speed", d.compression.wall_speed, "(b) speed u of every wall inward; the side shrinks at 2u", "m/s",
          app::Range::positive(3000.0));
    p.add("samples", d.compression.samples, "(b) rows of T against the side", "rows", app::Range::closed(1, 1e6));
    p.add_optional_text("sweep-speeds", d.sweep_speeds,
                        "(b) also run these wall speeds [m/s], comma-separated, for T_final/T_0 against u",
                        [](const std::string& text) { app::number_list(text, app::Range::positive(3000.0)); });
    p.add("radius-scale", d.radius_scale, "frames: draw the spheres this many times their radius", "1", app::Range::closed(1, 100));
    app::add_memory_option(p, d.max_memory);
    p.add_text("out", d.out, "output folder");
    d.frames.speed = 1e-9;  // 1 ns of gas per second of video
    d.frames.size = "960x720";
    app::add_frame_options(p, d.frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(d.frames);
    g.velocities = d.velocities == "text" ? VelocityReading::text : VelocityReading::maxwell_boltzmann;
    const std::vector<double> sweep =
        d.sweep_speeds.empty() ? std::vector<double>{} : app::parse_number_list(d.sweep_speeds, "sweep-speeds", app::Range::positive(3000.0));
    GasStudySettings study;
    study.part_a = d.part != "b";
    study.part_b = d.part != "a";
    study.law = d.law;
    study.compression = d.compression;
    study.sweep_speeds = sweep;

    // Everything is checked before any output: the spheres must fit in the box of (a), which is
    // also where (b) ends, so no wall speed crushes them.
    const double lc = centre_side<3>(g);
    const double box_side = lc + 2.0 * g.radius;
    try {
      validate<3>(g, lc);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("options --particles/--radius/--pressure/--temperature: ") + e.what());
    }
    // Part (b) lasts (L_c0 - L_c1)/(2u), (f^(1/3) - 1) sqrt(kT/m)/(2u) crossing times of its final
    // box, each with N wall hits and more collisions. A wall slower than 1e-5 of the thermal speed
    // is slower than any adiabat needs and would run for hours: refused before any output.
    if (study.part_b) {
      double slowest = d.compression.wall_speed;
      for (double u : sweep) slowest = std::min(slowest, u);
      const double thermal = std::sqrt(analysis::boltzmann * g.temperature / g.mass);
      const double crossings = (std::cbrt(d.compression.volume_factor) - 1.0) * thermal / (2.0 * slowest);
      constexpr double max_crossings = 1e5;
      if (crossings > max_crossings) {
        throw app::UsageError(
            "options --wall-speed/--sweep-speeds/--temperature/--mass/--volume-factor: the compression at u = " +
            io::format_number(slowest, 3) + " m/s lasts " + io::format_number(crossings, 3) +
            " box-crossing times (sqrt(kT/m) = " + io::format_number(thermal, 3) +
            " m/s; allowed: at most 1e+05, u >= " +
            io::format_number((std::cbrt(d.compression.volume_factor) - 1.0) * thermal / (2.0 * max_crossings), 3) +
            " m/s here): raise the wall speed");
      }
    }
    // One gas per worker: part (b) and its sweep build theirs after (a)'s is gone.
    const long at_once = d.seeds > 1 ? std::min<long>(app::sweep_threads(d.threads), d.seeds) : 1;
    app::MemoryEstimate memory;
    memory.options = at_once > 1 ? "--particles/--threads" : "--particles";
    memory.add(static_cast<double>(g.particles) * static_cast<double>(at_once), app::memory_cost::gas_particle,
               "molecules");
    memory.bytes += app::memory_cost::frames(d.frames.enabled, d.frames.width, d.frames.height, d.frames.supersample);
    app::check_memory(memory, d.max_memory);
    std::cout << "N = " << g.particles << " molecules at T = " << g.temperature << " K, P = " << g.pressure
              << " Pa: the centres reach V = NkT/P = " << centre_volume<3>(g) << " m^3, a cube of side L_c = " << lc
              << " m; the walls are L = L_c + 2r = " << box_side << " m apart (L^3 = " << std::pow(box_side, 3)
              << " m^3). Packing fraction " << packing_fraction<3>(g.particles, g.radius, centre_volume<3>(g)) << ".\n"
              << "velocities: " << (g.velocities == VelocityReading::text ? "the text's f(v), variance 3kT/2m" : "Maxwell-Boltzmann, variance kT/m")
              << " per component" << (g.exact_temperature ? ", rescaled to " + io::format_number(g.temperature) + " K" : "")
              << "\n";

    app::Run run("bonus3_gas", p, d.out);
    GasStudyObservers<3> observers;
    if (study.part_a) {
      auto& csv = run.table<GasLawBlock>("a_energy_pressure.csv");
      observers.on_block = [&csv](const GasLawBlock& b) { io::write_row(csv, b); };
      observers.frames_a = part_frames(run, d, "a", box_side);
    }
    if (study.part_b) {
      auto& csv = run.table<CompressionSample>("b_temperature.csv");
      observers.on_sample = [&csv](const CompressionSample& c) { io::write_row(csv, c); };
      observers.frames_b = part_frames(run, d, "b", lc * std::cbrt(d.compression.volume_factor) + 2.0 * g.radius);
    }
    if (study.part_b && !sweep.empty()) {
      auto& csv = run.table<WallSpeedRow>("b_sweep.csv");
      observers.on_sweep_point = [&csv](const CompressionResult& c) { io::write_row(csv, WallSpeedRow{&c}); };
    }
    const GasStudy r = run.guard([&] { return run_gas_study<3>(g, study, observers); });
    run.results(r);
    run.set_status(r.status);
    if (d.seeds > 1 && r.status != RunStatus::interrupted) {
      std::vector<GasRun> gases;
      const GasEnsemble e = run_gas_ensemble<3>(g, study, r, d.seeds, app::sweep_threads(d.threads), gases);
      run.part("gases", e, "the answers over the gases of seeds seed, seed+1, ... (--seeds)");
      auto& csv = run.table<GasRunRow>("gases.csv", GasRunRow{nullptr, study.part_a, study.part_b});
      for (const GasRun& x : gases) io::write_row(csv, GasRunRow{&x, study.part_a, study.part_b});
      std::cout << e.answer;
      if (e.partial) run.set_status(RunStatus::interrupted);
      if (e.failed > 0) {
        run.distrust(std::to_string(e.failed) + " of " + std::to_string(e.gases) +
                     " gases stopped with an error and are left out of the answers over the gases (see their seeds in "
                     "gases.csv, finished = 0)");
      }
      if (study.part_a && e.converged < 2) {
        run.distrust("(a): " + std::to_string(e.converged) + " of " + std::to_string(e.finished) +
                     " gases reached --target-error, too few for an error from their spread (raise --max-blocks "
                     "or --target-error)");
      }
    }
    return run.finish(r.wall_seconds);
  });
}
