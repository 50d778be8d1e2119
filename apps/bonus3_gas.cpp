/// bonus3_gas: bonus exercise 3 (section 3.8), a hard-sphere gas in a box, event-driven.
///   (a) PV = NkT (Eq. 35) with P = (dp/dt) / A (Eq. 36) measured on the walls; E_k over time.
///   (b) compression from 64 times the volume of (a) to it at a constant wall speed; T against the side.
/// SI units throughout (m, s, kg, J, K, Pa), as the exercise asks.

#include "common/app.hpp"
#include "common/frames.hpp"
#include "common/gas_frames.hpp"

#include <springs/experiments/gas.hpp>
#include <springs/io/csv_writer.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

using namespace springs;
using namespace springs::analysis;
using namespace springs::experiments;
using namespace springs::scenes;
using springs::io::CsvWriter;
using springs::app::Json;

namespace {

struct GasAppDefinition {
  GasDefinition gas;
  std::string part = "both";             ///< a, b or both
  std::string velocities = "maxwell";    ///< maxwell (Maxwell-Boltzmann) or text (the literal f(v))
  GasLawSettings law;
  CompressionSettings compression;
  std::string sweep_speeds;              ///< comma-separated wall speeds for a sweep of part b [m/s]
  double radius_scale = 4.0;             ///< spheres drawn this many times their radius in frames
  std::string out = "out/bonus3_gas";
  app::FrameOptions frames;
};

Json mean_error_json(const MeanError& m) {
  Json j = Json::object();
  j["mean"] = m.mean;
  j["standard_error"] = m.error;
  return j;
}

/// Frames for one part, when asked for: a recorder and the experiment's hook.
struct PartFrames {
  std::unique_ptr<app::GasFrameRecorder> recorder;
  GasFrames<3> hook;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  /// Waits for the encoder: the frame timings, with the share of the part's wall time they took.
  Json finish() {
    return recorder->finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  }
};
PartFrames make_frames(const GasAppDefinition& d, const std::filesystem::path& dir, double unit) {
  PartFrames f;
  if (!d.frames.enabled) return f;
  f.recorder = std::make_unique<app::GasFrameRecorder>(d.frames, dir, unit, d.radius_scale);
  f.hook.interval = d.frames.speed / d.frames.fps;
  app::GasFrameRecorder* r = f.recorder.get();
  f.hook.draw = [r](const event_driven::HardSphereGas<3>& gas) { r->draw(gas); };
  return f;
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
                      "V = NkT/P is the volume the centres reach: the walls are L = V^(1/3) + 2r apart.");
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
    p.add_text("out", d.out, "output folder");
    d.frames.speed = 1e-9;  // 1 ns of gas per second of video
    d.frames.size = "960x720";
    app::add_frame_options(p, d.frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(d.frames);
    g.velocities = d.velocities == "text" ? VelocityReading::text : VelocityReading::maxwell_boltzmann;
    const std::vector<double> sweep =
        d.sweep_speeds.empty() ? std::vector<double>{} : app::parse_number_list(d.sweep_speeds, "sweep-speeds", app::Range::positive(3000.0));
    const bool run_a = d.part != "b", run_b = d.part != "a";

    // Everything is checked before any output: the spheres must fit in the box of (a), which is
    // also where (b) ends, so no wall speed crushes them.
    const double lc = centre_side<3>(g);
    const double box_side = lc + 2.0 * g.radius;
    try {
      validate<3>(g, lc);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("options --particles/--radius/--pressure/--temperature: ") + e.what());
    }
    const auto start = initial_state<3>(g, lc);
    const double t_drawn = temperature_of<3>(0.5 * g.mass * start.v.squaredNorm(), g.particles);
    std::cout << "N = " << g.particles << " molecules at T = " << g.temperature << " K, P = " << g.pressure
              << " Pa: the centres reach V = NkT/P = " << centre_volume<3>(g) << " m^3, a cube of side L_c = " << lc
              << " m; the walls are L = L_c + 2r = " << box_side << " m apart (L^3 = " << std::pow(box_side, 3)
              << " m^3). Packing fraction " << packing_fraction<3>(g.particles, g.radius, centre_volume<3>(g)) << ".\n"
              << "velocities: " << (g.velocities == VelocityReading::text ? "the text's f(v), variance 3kT/2m" : "Maxwell-Boltzmann, variance kT/m")
              << " per component; drawn temperature " << t_drawn << " K"
              << (g.exact_temperature ? " (rescaled to " + io::format_number(g.temperature) + " K)" : "") << "\n";

    const auto out = app::make_output_dir(d.out);
    Json summary = app::summary_head("bonus3_gas", p);
    Json& results = summary["results"];
    results["centre_volume_m3"] = centre_volume<3>(g);
    results["centre_side_m"] = lc;
    results["box_side_m"] = box_side;
    results["temperature_drawn_K"] = t_drawn;
    const auto wall_start = std::chrono::steady_clock::now();
    RunStatus status = RunStatus::completed;
    CsvWriter csv_a, csv_b;
    auto save_failure = [&](const SimulationError& e) {
      csv_a.close();
      csv_b.close();
      app::record_failure(summary, e);
      app::save_summary(out, summary);
    };
    // Runs one experiment; a blow-up closes the files, records the failure and goes on to exit 3.
    auto guarded = [&](auto&& run) {
      try {
        return run();
      } catch (const SimulationError& e) {
        save_failure(e);
        throw;
      }
    };
    std::ostringstream answer;

    if (run_a) {
      csv_a.open((out / "a_energy_pressure.csv").string(),
                 {"t [s]", "E_k [J]", "P_wall [Pa]", "P_virial [Pa]", "pair_collisions [1]", "wall_collisions [1]"});
      auto frames = make_frames(d, out / "frames_a", box_side);
      const GasLawResult a = guarded([&] {
        return run_gas_law<3>(g, d.law, [&](const GasLawBlock& b) {
          csv_a.row({b.t_end, b.kinetic_energy, b.pressure_wall, b.pressure_virial, static_cast<double>(b.pair_collisions),
                     static_cast<double>(b.wall_collisions)});
        }, frames.hook);
      });
      csv_a.close();
      if (a.status == RunStatus::interrupted) status = RunStatus::interrupted;
      Json& r = results["a"];
      r["csv"] = "a_energy_pressure.csv";
      r["status"] = run_status_name(a.status);
      r["temperature_K"] = a.temperature;
      r["packing_fraction"] = a.packing_fraction;
      r["block_duration_s"] = a.block_duration;
      r["blocks"] = a.blocks;
      r["time_s"] = a.time;
      r["pressure_wall_Pa"] = mean_error_json(a.pressure_wall);
      r["pressure_wall_error_double_blocks_Pa"] = a.pressure_wall_error_double_blocks;
      r["pressure_virial_Pa"] = mean_error_json(a.pressure_virial);
      r["pressure_ideal_Pa"] = a.pressure_ideal;
      r["pressure_ideal_wall_to_wall_volume_Pa"] = a.pressure_ideal_box_volume;
      r["pressure_second_virial_Pa"] = a.pressure_second_virial;
      r["pressure_carnahan_starling_Pa"] = a.pressure_carnahan_starling;
      r["pressure_finite_box_Pa"] = a.pressure_finite_box;
      r["ratio_wall_to_ideal"] = a.pressure_wall.mean / a.pressure_ideal;
      r["ratio_wall_to_ideal_error"] = a.pressure_wall.error / a.pressure_ideal;
      r["kinetic_energy_initial_J"] = a.kinetic_energy_initial;
      r["kinetic_energy_max_relative_change"] = a.kinetic_energy_max_relative_change;
      r["pair_collisions"] = static_cast<double>(a.pair_collisions);
      r["wall_collisions"] = static_cast<double>(a.wall_collisions);
      r["events"] = static_cast<double>(a.events);
      r["mean_free_time_s"] = a.mean_free_time;
      r["mean_free_time_enskog_s"] = a.mean_free_time_enskog;
      if (frames.recorder) r["frames"] = frames.finish();
      answer << "(a) P on the walls = " << a.pressure_wall.mean << " +- " << a.pressure_wall.error << " Pa over " << a.blocks
             << " blocks of " << a.block_duration << " s (" << a.pair_collisions << " pair and " << a.wall_collisions
             << " wall collisions); NkT/V = " << a.pressure_ideal << " Pa at the measured T = " << a.temperature
             << " K, ratio " << a.pressure_wall.mean / a.pressure_ideal << " +- " << a.pressure_wall.error / a.pressure_ideal
             << ". Hard spheres: B2 " << a.pressure_second_virial << ", Carnahan-Starling " << a.pressure_carnahan_starling
             << ", with the walls' cut of the pair term " << a.pressure_finite_box << " Pa. Virial pressure "
             << a.pressure_virial.mean << " +- " << a.pressure_virial.error << " Pa. E_k conserved to "
             << a.kinetic_energy_max_relative_change << " relative.\n";
    }

    if (run_b && status != RunStatus::interrupted) {
      csv_b.open((out / "b_temperature.csv").string(),
                 {"t [s]", "L [m]", "L_c [m]", "E_k [J]", "T [K]", "T_adiabat_ideal [K]", "T_adiabat_hard_spheres [K]",
                  "W_walls [J]"});
      const double l0 = lc * std::cbrt(d.compression.volume_factor) + 2.0 * g.radius;
      auto frames = make_frames(d, out / "frames_b", l0);
      const CompressionResult b = guarded([&] {
        return run_compression<3>(g, d.compression, [&](const CompressionSample& c) {
          csv_b.row({c.t, c.box_side, c.centre_side, c.kinetic_energy, c.temperature, c.temperature_adiabat_ideal,
                     c.temperature_adiabat_hard_spheres, c.wall_work});
        }, frames.hook);
      });
      csv_b.close();
      if (b.status == RunStatus::interrupted) status = RunStatus::interrupted;
      auto result_json = [](const CompressionResult& c) {
        Json r = Json::object();
        r["status"] = run_status_name(c.status);
        r["wall_speed_m_per_s"] = c.wall_speed;
        r["thermal_speed_m_per_s"] = c.thermal_speed;
        r["box_side_initial_m"] = c.box_side_initial;
        r["box_side_final_m"] = c.box_side_final;
        r["duration_s"] = c.duration;
        r["temperature_initial_K"] = c.temperature_initial;
        r["temperature_final_K"] = c.temperature_final;
        r["ratio"] = c.ratio;
        r["ratio_adiabat_ideal"] = c.ratio_adiabat_ideal;
        r["ratio_adiabat_hard_spheres"] = c.ratio_adiabat_hard_spheres;
        r["ratio_adiabat_wall_to_wall_volume"] = c.ratio_adiabat_box_volume;
        r["wall_work_J"] = c.wall_work;
        r["energy_balance_error"] = c.energy_balance_error;
        r["pair_collisions"] = static_cast<double>(c.pair_collisions);
        r["wall_collisions"] = static_cast<double>(c.wall_collisions);
        return r;
      };
      results["b"] = result_json(b);
      results["b"]["csv"] = "b_temperature.csv";
      if (frames.recorder) results["b"]["frames"] = frames.finish();
      answer << "(b) walls closing at u = " << b.wall_speed << " m/s (u/sqrt(kT/m) = " << b.wall_speed / b.thermal_speed
             << "), side " << b.box_side_initial << " -> " << b.box_side_final << " m in " << b.duration << " s: T "
             << b.temperature_initial << " -> " << b.temperature_final << " K, a factor " << b.ratio
             << "; the adiabat T V^(2/3) = const gives " << b.ratio_adiabat_ideal << ", with hard spheres "
             << b.ratio_adiabat_hard_spheres << ". The walls did " << b.wall_work
             << " J of work on the molecules they hit, which is where the heat comes from.\n";
      if (!sweep.empty() && b.status != RunStatus::interrupted) {
        CsvWriter csv_s((out / "b_sweep.csv").string(), {"u [m/s]", "u/v_thermal [1]", "T_final/T_0 [1]",
                                                         "adiabat_ideal [1]", "adiabat_hard_spheres [1]"});
        Json& sj = results["b_sweep"];
        sj = Json::array();
        for (double u : sweep) {
          if (interrupt_requested()) {
            status = RunStatus::interrupted;
            break;
          }
          CompressionSettings cs = d.compression;
          cs.wall_speed = u;
          const CompressionResult c = guarded([&] { return run_compression<3>(g, cs); });
          if (c.status == RunStatus::interrupted) {
            status = RunStatus::interrupted;
            break;
          }
          csv_s.row({u, u / c.thermal_speed, c.ratio, c.ratio_adiabat_ideal, c.ratio_adiabat_hard_spheres});
          sj.push_back(result_json(c));
          answer << "    u = " << u << " m/s: T_final/T_0 = " << c.ratio << "\n";
        }
        csv_s.close();
        results["b_sweep_csv"] = "b_sweep.csv";
      }
    }
    results["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    results["answer"] = answer.str();
    std::cout << answer.str();
    summary["status"] = run_status_name(status);
    app::save_summary(out, summary);
    std::cout << "wrote " << (out / "summary.json").string() << "\n";
    return status == RunStatus::interrupted ? app::exit_interrupted : app::exit_ok;
  });
}
