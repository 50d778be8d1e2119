#pragma once
/// \file app.hpp
/// What every app shares: error handling with exit codes, the output folder (and the rule for an
/// earlier run's files in it), the summary (written last and atomically) and the step count.

#include "json.hpp"
#include "parameters.hpp"

#include <springs/interrupt.hpp>
#include <springs/io/output_file.hpp>
#include <springs/io/output_folder.hpp>
#include <springs/simulation.hpp>
#include <springs/time_step.hpp>
#include <springs/version.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

namespace springs::app {

/// Exit codes: 0 success, 1 unexpected failure (a write error included), 2 bad input (nothing
/// written), 3 the run failed: the simulation blew up, or its energy drifted beyond the
/// tolerance (Run::energy_check; output up to that point kept), 128 + the signal number
/// when SIGINT (130), SIGTERM (143) or SIGHUP (129) ended the run. An app's body returns
/// exit_interrupted for any of them; run_main turns it into 128 + the signal that arrived.
enum ExitCode : int { exit_ok = 0, exit_failure = 1, exit_usage = 2, exit_run_failed = 3, exit_interrupted = 130 };

/// Thrown when a signal ended a run, to skip the work after it; run_main reports it.
using springs::Interrupted;

/// The worker threads of a sweep or an ensemble: --threads, or one per core for 0.
inline unsigned sweep_threads(long threads_option) {
  return threads_option > 0 ? static_cast<unsigned>(threads_option) : std::max(1U, std::thread::hardware_concurrency());
}

/// The name of a signal that ends runs, for messages.
inline const char* interrupt_signal_name(int signal_number) {
  switch (signal_number) {
    case SIGINT: return "SIGINT (Ctrl-C)";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
  }
  return "a signal";
}

/// Runs an app's body, turning exceptions into a one-line message on stderr and an exit code.
inline int run_main(const std::string& name, const std::function<int()>& body) {
  const auto interrupted = [&] {
    const int sig = interrupt_signal() != 0 ? interrupt_signal() : SIGINT;
    std::cerr << name << ": interrupted by " << interrupt_signal_name(sig)
              << "; the output written so far is complete\n";
    return 128 + sig;
  };
  try {
    install_interrupt_handler();
    const int code = body();
    return code == exit_interrupted ? interrupted() : code;
  } catch (const Interrupted&) {
    return interrupted();
  } catch (const UsageError& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    return exit_usage;
  } catch (const SimulationError& e) {
    std::cerr << name << ": simulation stopped: " << e.what() << "\n";
    return exit_run_failed;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    return exit_usage;
  } catch (const std::exception& e) {
    std::cerr << name << ": failed: " << e.what() << "\n";
    return exit_failure;
  }
}

/// The output folder of a run (io::prepare_output_folder: created, an earlier run's files
/// cleared), saying on the console what it cleared.
inline std::filesystem::path make_output_dir(const std::string& dir) {
  const io::PreparedFolder folder = io::prepare_output_folder(dir);
  if (folder.removed > 0) std::cout << "cleared " << folder.removed << " file(s) of an earlier run from " << dir << "\n";
  return folder.path;
}

/// Writes OUT/summary.json, the last file of a run: call it after every CSV is closed and every
/// frame written (their errors then have already stopped the run). Written atomically
/// (io::write_file_atomically), so a summary that exists is whole. Refuses to write when a CSV
/// could not be finished while the run was already stopping (io::lost_write_count()).
inline void save_summary(const std::filesystem::path& out, const Json& summary) {
  const auto path = out / "summary.json";
  if (io::lost_write_count() > 0) {
    throw std::runtime_error("not writing " + path.string() + ": an output file could not be completed (see above)");
  }
  io::write_file_atomically(path.string(), json_text(summary));
}

/// Refuses (UsageError) a scene whose start is already out of the range of double: forces or
/// energies (or accelerations f/m) that are not finite at t = 0, from extreme but finite parameters (ks = 1e308,
/// m = 1e-300). Call on the scene's model before any output; it works on a copy.
template <class M>
void check_finite_start(M model, const std::string& scene) {
  model.compute_forces();
  const Energies e = model.energies(model.system.v);
  const bool forces_finite =
      (model.system.f.array().colwise() * model.system.inverse_mass.array()).allFinite();  // accelerations
  if (forces_finite && std::isfinite(e.total()) && std::isfinite(e.kinetic) && std::isfinite(e.spring) &&
      std::isfinite(e.potential)) {
    return;
  }
  std::ostringstream msg;
  msg << scene << ": the parameters are too extreme to simulate: at t = 0 the accelerations are "
      << (forces_finite ? "finite" : "not finite") << " and E_k = " << e.kinetic << ", E_p = " << e.potential
      << ", E_spring = " << e.spring << " (allowed: finite); choose spring constants, masses and speeds whose "
         "products and ratios stay well within the range of double";
  throw UsageError(msg.str());
}

/// The common head of every summary.json: app, library version, parameters and their sources.
inline Json summary_head(const std::string& app_name, const Parameters& params) {
  Json s = Json::object();
  s["app"] = app_name;
  s["springs_version"] = springs::version;
  s["parameters"] = params.values_json();
  s["parameter_sources"] = params.sources_json();
  if (!params.scenario_path().empty()) s["scenario_file"] = params.scenario_path();
  return s;
}

}  // namespace springs::app
