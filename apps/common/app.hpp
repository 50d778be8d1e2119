#pragma once
/// \file app.hpp
/// What every app shares: error handling with exit codes, the output folder (and the rule for an
/// earlier run's files in it), the summary (written last and atomically) and the step count.

#include "json.hpp"
#include "parameters.hpp"

#include <springs/interrupt.hpp>
#include <springs/io/output_file.hpp>
#include <springs/simulation.hpp>
#include <springs/time_step.hpp>
#include <springs/version.hpp>

#include <cmath>
#include <csignal>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>

namespace springs::app {

/// Exit codes: 0 success, 1 unexpected failure (a write error included), 2 bad input (nothing
/// written), 3 the run failed: the simulation blew up, or its energy drifted beyond the
/// tolerance (Run::energy_check; output up to that point kept), 128 + the signal number
/// when SIGINT (130), SIGTERM (143) or SIGHUP (129) ended the run. An app's body returns
/// exit_interrupted for any of them; run_main turns it into 128 + the signal that arrived.
enum ExitCode : int { exit_ok = 0, exit_failure = 1, exit_usage = 2, exit_run_failed = 3, exit_interrupted = 130 };

/// Thrown when a signal ended a run, to skip the work after it; run_main reports it.
using springs::Interrupted;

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

/// Is `entry` (a name inside an output folder) a file that some springs app writes there? The
/// summary and the schema (and temporary ones left by a killed run), every CSV, and frame
/// folders frames*.
inline bool is_springs_output(const std::filesystem::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  std::error_code ec;
  if (entry.is_directory(ec)) return name.rfind("frames", 0) == 0;
  if (!entry.is_regular_file(ec) && !entry.is_symlink(ec)) return false;
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return name == "summary.json" || name.rfind("summary.json.tmp-", 0) == 0 || name == "schema.json" ||
         name.rfind("schema.json.tmp-", 0) == 0 || ends_with(".csv");
}

/// Creates the output folder (after every input was validated) and clears an earlier run's
/// outputs from it, so that a folder never mixes two runs. The rule, the same for every app:
/// summary.json goes first (a failed rerun can never leave an old "completed" summary beside new
/// files), then every *.csv and, in each frames* folder, every frame_NNNNNN.png (the folder
/// itself too once empty). Other files are left alone. Throws with the path and the system's
/// reason on failure.
inline std::filesystem::path make_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path p(dir);
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir + ": " + ec.message());
  if (!fs::is_directory(p, ec)) throw std::runtime_error("cannot use output folder " + dir + ": not a directory");
  const auto remove = [](const fs::path& f) {
    std::error_code error;
    fs::remove(f, error);
    if (error) throw std::runtime_error("cannot remove " + f.string() + " of an earlier run: " + error.message());
  };
  if (fs::is_symlink(p / "summary.json", ec) || fs::exists(p / "summary.json", ec)) remove(p / "summary.json");
  long removed = 0;
  for (const auto& entry : fs::directory_iterator(p, ec)) {
    if (!is_springs_output(entry)) continue;
    if (!entry.is_directory(ec)) {
      remove(entry.path());
      ++removed;
      continue;
    }
    for (const auto& frame : fs::directory_iterator(entry.path(), ec)) {
      const std::string name = frame.path().filename().string();
      if (name.size() == 16 && name.rfind("frame_", 0) == 0 && frame.path().extension() == ".png") {
        remove(frame.path());
        ++removed;
      }
    }
    if (fs::is_empty(entry.path(), ec)) remove(entry.path());
  }
  if (ec) throw std::runtime_error("cannot list output folder " + dir + ": " + ec.message());
  if (removed > 0) std::cout << "cleared " << removed << " file(s) of an earlier run from " << dir << "\n";
  return p;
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
