#pragma once
/// \file app.hpp
/// What every app shares: error handling with exit codes, the output folder and the summary.

#include "parameters.hpp"

#include <springs/interrupt.hpp>
#include <springs/io/json.hpp>
#include <springs/simulation.hpp>
#include <springs/version.hpp>

#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>

namespace springs::app {

/// Exit codes: 0 success, 1 unexpected failure, 2 bad input (nothing written),
/// 3 the simulation blew up (output up to that point kept), 130 interrupted by Ctrl-C.
enum ExitCode : int { exit_ok = 0, exit_failure = 1, exit_usage = 2, exit_blow_up = 3, exit_interrupted = 130 };

/// Thrown by an app when Ctrl-C ended a run, to skip the work after it; run_main reports it.
struct Interrupted {};

/// Runs an app's body, turning exceptions into a one-line message on stderr and an exit code.
inline int run_main(const std::string& name, const std::function<int()>& body) {
  try {
    install_interrupt_handler();
    return body();
  } catch (const Interrupted&) {
    std::cerr << name << ": interrupted; the output written so far is complete\n";
    return exit_interrupted;
  } catch (const UsageError& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    return exit_usage;
  } catch (const SimulationError& e) {
    std::cerr << name << ": simulation stopped: " << e.what() << "\n";
    return exit_blow_up;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    return exit_usage;
  } catch (const std::exception& e) {
    std::cerr << name << ": failed: " << e.what() << "\n";
    return exit_failure;
  }
}

/// Creates the output folder (after every input was validated). Throws with the path on failure.
inline std::filesystem::path make_output_dir(const std::string& dir) {
  std::filesystem::path p(dir);
  std::error_code ec;
  std::filesystem::create_directories(p, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir + ": " + ec.message());
  return p;
}

/// The common head of every summary.json: app, library version, parameters and their sources.
inline io::Json summary_head(const std::string& app_name, const Parameters& params) {
  io::Json s = io::Json::object();
  s["app"] = app_name;
  s["springs_version"] = springs::version;
  s["parameters"] = params.values_json();
  s["parameter_sources"] = params.sources_json();
  if (!params.scenario_path().empty()) s["scenario_file"] = params.scenario_path();
  return s;
}

/// Records how a run ended in the summary ("status", and "error" for a blow-up).
inline void record_status(io::Json& summary, const RunResult& r) {
  summary["status"] = run_status_name(r.status);
  summary["steps_taken"] = r.steps;
  summary["time_reached"] = r.time;
}
inline void record_failure(io::Json& summary, const SimulationError& e) {
  summary["status"] = "failed";
  summary["error"] = e.what();
  summary["failed_at_step"] = e.step();
  summary["failed_at_time"] = e.time();
}

}  // namespace springs::app
