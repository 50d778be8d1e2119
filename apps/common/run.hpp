#pragma once
/// \file run.hpp
/// Run: the one skeleton every app's run goes through. It owns the output folder, the summary,
/// the CSV files and the frame recorders of the run, and ends the run in one place: on success
/// (results, status, the console's answer block, the files written), on a blow-up (the files
/// closed whole, the failure recorded, the summary written, exit 3), on energy books that left
/// their tolerance (status "energy drift", the files whole, exit 3; with --allow-drift the run
/// goes to its end, exit 0, with status "energy drift allowed" and the drift in the notes), on a
/// headline answer that is not supported (status "untrusted", the reason given, exit 3) and on a
/// signal (status "interrupted", what finished kept).
///
/// The summary's layout, the same for every app: the head (app, version, parameters and their
/// sources), the entries the app records (the time step, the scene's settings), the status
/// (with the steps and time reached for a single run, or the error of a failed one), the
/// results, and the files of the run. OUT/schema.json describes every file: the CSV columns
/// and the summary's result fields, each with its unit and meaning, from the same field tables.

#include "app.hpp"
#include "json.hpp"
#include "memory.hpp"
#include "parameters.hpp"
#include "results.hpp"

#include <springs/energy_ledger.hpp>
#include <springs/interrupt.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/describe.hpp>
#include <springs/io/output_file.hpp>
#include <springs/simulation.hpp>
#include <springs/simulation_error.hpp>

#include <deque>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace springs::app {

class Run {
 public:
  /// Creates the output folder (every input was validated before this) and clears an earlier
  /// run's files from it (make_output_dir).
  /// The outputs write units in the parameters' unit system (Parameters::units).
  Run(const std::string& app_name, const Parameters& params, const std::string& out_dir)
      : app_(app_name), units_(params.units()), folder_(make_output_dir(out_dir)),
        summary_(summary_head(app_name, params)) {}

  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  const std::filesystem::path& folder() const { return folder_; }

  /// Opens OUT/file for rows of Row, its header from Row's field table; the file is listed in
  /// the summary and its columns in the schema. The writer lives as long as the Run.
  template <class Row>
  io::CsvWriter& table(const std::string& file, const Row& prototype = Row{}) {
    files_.emplace_back();
    File& f = files_.back();
    f.name = file;
    f.columns = csv_schema(prototype, units_);
    io::open_table(f.csv, (folder_ / file).string(), prototype, units_);
    return f.csv;
  }

  /// Records a top-level summary entry (the time step, the scene's settings) from a described
  /// value; its fields go into the schema too.
  template <class T>
  void record(const std::string& key, const T& value) {
    extras_.emplace_back(key, to_json(value));
    extras_schema_[key] = schema_of(value, units_);
  }

  /// The results of a single-part run.
  template <class R>
  void results(const R& r) {
    results_ = to_json(r);
    results_schema_ = schema_of(r, units_);
    answers_ = answer_lines(r, "", units_);
    missing_ = io::missing_answers(r);
  }

  /// The results of one part of a run (results.<part>), in the order the parts ran; the schema
  /// describes it as `description` ("part <name>" without one).
  template <class R>
  void part(const std::string& name, const R& r, const std::string& description = "") {
    results_[name] = to_json(r);
    results_schema_.push_back(Json{{"name", name},
                                   {"kind", "group"},
                                   {"description", description.empty() ? "part " + name : description},
                                   {"fields", schema_of(r, units_)}});
    for (const auto& line : answer_lines(r, name + ".", units_)) answers_.push_back(line);
    for (auto& m : io::missing_answers(r, name + ".")) missing_.push_back(std::move(m));
  }

  /// Frames of the run, drawn by `recorder` (any of the apps' recorders: finish(run_seconds)
  /// returns its render::FramesReport, recorded as the summary's "frames", or frames.<part> for
  /// one part of a run); returns the recorder, or null without one (no --frames).
  template <class Recorder>
  Recorder* frames(std::unique_ptr<Recorder> recorder, const std::string& part = "") {
    if (!recorder) return nullptr;
    Recorder* r = recorder.get();
    auto owner = std::shared_ptr<Recorder>(std::move(recorder));
    recorders_.push_back({part, [owner](double seconds) { return to_json(owner->finish(seconds)); }, false});
    return r;
  }
  /// Waits for the recorders that are still drawing and records their timings.
  void finish_frames(double run_seconds) {
    for (auto& r : recorders_) {
      if (r.done) continue;
      r.done = true;
      if (r.part.empty()) {
        frames_ = r.finish(run_seconds);
      } else {
        frames_[r.part] = r.finish(run_seconds);
      }
    }
  }

  /// Runs `body` (part `part` of the run, if it has parts); if the simulation blows up
  /// (SimulationError), every file is closed whole, the failure (message, step, time, part) is
  /// recorded and the summary written before the error goes on to run_main (exit 3). A signal
  /// that stops a part (Interrupted) writes the summary with status "interrupted" and what
  /// finished before it goes on (exit 128 + signal).
  template <class Body>
  decltype(auto) guard(Body&& body, const std::string& part = "") {
    try {
      return body();
    } catch (const SimulationError& e) {
      close_files_quietly();
      finish_frames(0.0);
      status_ = Json::object();
      status_["status"] = "failed";
      status_["error"] = e.what();
      status_["failed_at_step"] = e.step();
      status_["failed_at_time"] = e.time();
      if (!part.empty()) status_["failed_part"] = part;
      write_schema();
      write_summary();
      throw;
    } catch (const Interrupted&) {
      close_files();
      finish_frames(0.0);
      set_status(RunStatus::interrupted);
      write_schema();
      write_summary();
      throw;
    }
  }

  /// Checks the energy books of the run (or of its part `part`): prints the drift line; books
  /// that left their tolerance add a note to the summary, and unless `allow` (--allow-drift)
  /// finish() ends the run with status "energy drift" and exit 3. `cause`: the likely cause and
  /// what to try (drift_cause).
  void energy_check(const EnergyLedger& ledger, bool allow, const std::string& cause, const std::string& part = "") {
    const auto text = [](double x) {
      std::ostringstream out;
      out << std::setprecision(6) << x;
      return out.str();
    };
    const auto percent = [&](double x) { return text(100.0 * x) + " %"; };
    std::string line = "energy" + (part.empty() ? std::string() : " (" + part + ")") + ": largest |" +
                       ledger.balance() + "| = " + percent(ledger.max_relative_residual()) + " of |E(0)| at t = " +
                       text(ledger.max_residual_time()) + " (tolerance " + percent(ledger.tolerance()) + ")";
    if (!ledger.kept()) {
      line += "; it crossed the tolerance at t = " + text(ledger.first_crossing_time()) +
              "; likely cause: " + cause + (allow ? " (run to the end: --allow-drift)" : "");
      drift_notes_.push_back("energy drift" + line.substr(6));
      drift_failed_ = drift_failed_ || !allow;
    }
    std::cout << line << "\n";
  }

  /// The run's headline answer is not to be trusted, for the reason `why` (a friction
  /// estimate's verdict; the reasons of several parts are joined): a run that otherwise ends as
  /// planned gets status "untrusted" and exit 3, its answers and files written as they are.
  void distrust(const std::string& why) { untrusted_ += (untrusted_.empty() ? "" : "; ") + why; }

  /// The status of a run made of parts, or of a sweep.
  void set_status(RunStatus status) { set_status(status, nullptr); }
  /// The status of a single run: how it ended, the steps taken and the time reached.
  void set_status(const RunResult& r) { set_status(r.status, &r); }

  /// Ends a run that reached its end: closes every file (a failed write throws and the summary
  /// is not written), waits for the frames, writes schema.json and summary.json, and prints the
  /// answers, the status and the files written. Returns the exit code: 0, or 3 for an energy
  /// drift not allowed (energy_check), for answers without a value (status "incomplete",
  /// io::missing_answers) or for an untrusted headline (distrust), or the interrupted code.
  int finish(double run_seconds = 0.0) {
    close_files();
    finish_frames(run_seconds);
    if (status_.empty()) set_status(RunStatus::completed);
    const bool drift_failed = drift_failed_ && !interrupted_;
    if (!drift_notes_.empty()) status_["notes"] = drift_notes_;
    const std::string ended = status_["status"].get<std::string>();
    const bool as_planned = ended == "completed" || ended == "stopped";
    const bool incomplete = !drift_failed && as_planned && !missing_.empty();
    const bool untrusted = !drift_failed && !incomplete && as_planned && !untrusted_.empty();
    std::string missing_text;
    for (const auto& name : missing_) missing_text += (missing_text.empty() ? "" : ", ") + name;
    if (drift_failed) {
      status_["status"] = "energy drift";
      status_["error"] = drift_notes_.front();
    } else if (incomplete) {  // the simulation ended as planned, but not every answer has a value
      status_["status"] = "incomplete";
      status_["simulation_ended"] = ended;
      status_["missing_answers"] = missing_;
      if (!untrusted_.empty()) status_["untrusted_reason"] = untrusted_;  // why, where the run knows
    } else if (untrusted) {  // ended as planned, every answer has a value, but the headline is not supported
      status_["status"] = "untrusted";
      status_["simulation_ended"] = ended;
      status_["untrusted_reason"] = untrusted_;
    } else if (!drift_notes_.empty() && as_planned) {
      // --allow-drift ran it to its end (exit 0), but books that did not hold are not "completed"
      status_["status"] = "energy drift allowed";
      status_["simulation_ended"] = ended;
    }
    write_schema();
    write_summary();
    std::cout << "answers:\n";
    for (const auto& line : answers_) std::cout << line << "\n";
    std::cout << "status: " << status_["status"].get<std::string>() << "\n";
    if (incomplete) {
      std::cerr << app_ << ": incomplete: no value for " << missing_text
                << (untrusted_.empty() ? " (the run ended as planned but could not measure it; the answer in words says what it saw)"
                                       : " (" + untrusted_ + ")")
                << "\n";
    }
    std::cout << "wrote";
    for (const auto& f : files_) std::cout << " " << (folder_ / f.name).string();
    std::cout << " " << (folder_ / "schema.json").string() << " " << (folder_ / "summary.json").string() << "\n";
    if (drift_failed) std::cerr << app_ << ": " << drift_notes_.front() << "\n";
    if (untrusted) std::cerr << app_ << ": untrusted: " << untrusted_ << "\n";
    if (interrupted_) return exit_interrupted;
    return drift_failed || incomplete || untrusted ? exit_run_failed : exit_ok;
  }

 private:
  struct File {
    std::string name;
    Json columns;
    io::CsvWriter csv;
  };
  struct Frames {
    std::string part;
    std::function<Json(double)> finish;
    bool done;
  };

  void set_status(RunStatus status, const RunResult* r) {
    status_ = Json::object();
    status_["status"] = run_status_name(status);
    if (r) {
      status_["steps_taken"] = r->steps;
      status_["time_reached"] = r->time;
    }
    interrupted_ = status == RunStatus::interrupted;
    if (interrupted_) status_["signal"] = interrupt_signal();
  }

  void close_files() {
    for (auto& f : files_) f.csv.close();
  }
  void close_files_quietly() {
    for (auto& f : files_) {
      try {
        f.csv.close();
      } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        ++io::lost_write_count();
      }
    }
  }

  Json files_json() const {
    Json a = Json::array();
    for (const auto& f : files_) {
      Json j = Json::object();
      j["file"] = f.name;
      j["rows"] = static_cast<long>(f.csv.row_count());
      a.push_back(std::move(j));
    }
    return a;
  }

  void write_summary() {
    Json s = summary_;
    for (const auto& [key, value] : extras_) s[key] = value;
    for (auto& [key, value] : status_.items()) s[key] = value;
    if (!results_.is_null()) s["results"] = results_;
    if (!frames_.empty()) s["frames"] = frames_;
    s["files"] = files_json();
    s["memory"] = memory_json();
    save_summary(folder_, s);
  }

  void write_schema() const {
    Json schema = Json::object();
    schema["app"] = app_;
    Json files = Json::array();
    for (const auto& f : files_) {
      Json j = Json::object();
      j["file"] = f.name;
      j["columns"] = f.columns;
      files.push_back(std::move(j));
    }
    schema["files"] = std::move(files);
    schema["summary"] = extras_schema_;
    schema["results"] = results_schema_;
    io::write_file_atomically((folder_ / "schema.json").string(), json_text(schema));
  }

  std::string app_;
  io::UnitSystem units_;  // the parameters' unit system, for every output
  std::filesystem::path folder_;
  Json summary_;
  std::vector<std::pair<std::string, Json>> extras_;
  Json extras_schema_ = Json::object();
  Json status_ = Json::object();
  Json results_;
  Json results_schema_ = Json::array();
  Json frames_ = Json::object();
  std::vector<std::string> answers_;
  std::vector<std::string> missing_;  ///< answers without a value (io::missing_answers)
  std::deque<File> files_;  // a deque: the writers handed out stay where they are
  std::vector<Frames> recorders_;
  bool interrupted_ = false;
  std::vector<std::string> drift_notes_;  // one per drifted part (energy_check)
  std::string untrusted_;                 // why the headline answer is not trusted (distrust); empty: it is
  bool drift_failed_ = false;             // a drift not allowed: status "energy drift", exit 3
};

}  // namespace springs::app
