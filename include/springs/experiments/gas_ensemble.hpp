#pragma once
/// \file gas_ensemble.hpp
/// Bonus exercise 3 over independent gases: the study of the given seed (already run, with its
/// CSV and frames), then the same study on gases drawn with the seeds seed+1, seed+2, ... (new
/// positions and velocities), side by side. One run measures P/(NkT/V) from its own blocks;
/// independent gases give the spread between draws, which one run cannot see, and check the
/// runs' own errors against it. Every answer over the gases is their mean with the standard
/// error of their spread, sd / sqrt(n), on n - 1 degrees of freedom.

#include <springs/analysis/statistics.hpp>
#include <springs/experiments/gas.hpp>
#include <springs/interrupt.hpp>
#include <springs/io/format.hpp>
#include <springs/simulation_error.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace springs::experiments {

/// One gas of the ensemble.
struct GasRun {
  std::uint64_t seed = 0;
  GasStudy study;
  bool finished = false;  ///< ran every part it was asked for (not interrupted, no error)
  std::string error;      ///< the SimulationError that stopped it (empty when none)
};

/// An answer over the gases that have it.
struct GasAnswer {
  long runs = 0;                ///< gases that gave this answer
  analysis::Estimate estimate;  ///< mean, sd / sqrt(runs), dof runs - 1
  /// sqrt(sum e_i^2) / runs: the runs' own errors combined [unit of the answer]; NaN where the
  /// runs have none. A spread much larger than this says the runs' errors are too small.
  double within_runs_error = std::numeric_limits<double>::quiet_NaN();
};

/// T_final/T_0 at one wall speed of part (b)'s sweep, over the gases.
struct GasSpeedPoint {
  double wall_speed = 0.0;             ///< [m/s]
  GasAnswer ratio;                     ///< T_final / T_0
  double ratio_adiabat_hard_spheres = 0.0;  ///< the same for every gas (it depends on N, r, V only)
  double ratio_adiabat_closed_box = 0.0;    ///< likewise
};

/// The ensemble's answers.
struct GasEnsemble {
  long gases = 0;               ///< gases run (seeds seed ... seed + gases - 1)
  bool part_a = true, part_b = true;  ///< the parts each gas ran
  long finished = 0, failed = 0;
  bool partial = false;         ///< interrupted before every gas finished
  unsigned threads = 1;
  // Part (a), over the gases whose pressure reached --target-error (converged), and over all.
  long converged = 0;
  GasAnswer ratio_wall_to_ideal;          ///< P_wall V / (N k T), converged gases
  GasAnswer ratio_wall_to_ideal_all;      ///< the same over every finished gas
  GasAnswer ratio_wall_to_finite_box;     ///< P_wall / P_box: 1 if the closed-box theory holds
  GasAnswer ratio_virial_to_wall;         ///< P_virial / P_wall: 1 (two estimates of one pressure)
  // Part (b).
  GasAnswer temperature_ratio;            ///< T_final / T_0
  double ratio_adiabat_ideal = 0.0, ratio_adiabat_hard_spheres = 0.0, ratio_adiabat_closed_box = 0.0;
  std::vector<GasSpeedPoint> sweep;
  double wall_seconds = 0.0;              ///< run time of the other gases [s]
  std::string answer;                     ///< the answers in words
};

namespace detail {

/// The mean of `values` over the gases, and the runs' own errors combined.
inline GasAnswer gas_answer(const std::vector<double>& values, const std::vector<double>& errors = {}) {
  GasAnswer a;
  a.runs = static_cast<long>(values.size());
  a.estimate = analysis::mean_estimate(values);
  if (!errors.empty() && !values.empty()) {
    double ss = 0.0;
    for (double e : errors) ss += e * e;
    a.within_runs_error = std::sqrt(ss) / static_cast<double>(values.size());
  }
  return a;
}

}  // namespace detail

/// Runs the gases of seeds g.seed + 1 ... g.seed + gases - 1 without observers (no CSV, no
/// frames) on `threads` workers, beside `first` (the study of g.seed, already run), and gives
/// the answers over all of them. A gas that blows up is counted and left out; after Ctrl-C no
/// worker starts another gas.
template <int Dim>
GasEnsemble run_gas_ensemble(const scenes::GasDefinition& g, const GasStudySettings& s, const GasStudy& first,
                             long gases, unsigned threads, std::vector<GasRun>& runs) {
  const auto wall_start = std::chrono::steady_clock::now();
  GasEnsemble e;
  e.gases = std::max(1L, gases);
  e.threads = std::max(1U, threads);
  e.part_a = s.part_a;
  e.part_b = s.part_b;
  runs.assign(static_cast<std::size_t>(e.gases), GasRun{});
  for (long k = 0; k < e.gases; ++k) runs[static_cast<std::size_t>(k)].seed = g.seed + static_cast<std::uint64_t>(k);
  runs[0].study = first;
  runs[0].finished = first.status != RunStatus::interrupted;
  std::atomic<std::size_t> next{1};
  auto work = [&] {
    for (std::size_t i = next++; i < runs.size() && !interrupt_requested(); i = next++) {
      scenes::GasDefinition d = g;
      d.seed = runs[i].seed;
      try {
        runs[i].study = run_gas_study<Dim>(d, s);
        runs[i].finished = runs[i].study.status != RunStatus::interrupted;
      } catch (const SimulationError& err) {
        runs[i].error = err.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < e.threads; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  std::vector<double> ideal, ideal_err, ideal_all, ideal_all_err, box, box_err, virial, ratio;
  for (const GasRun& r : runs) {
    if (!r.error.empty()) ++e.failed;
    if (!r.finished) continue;
    ++e.finished;
    if (const auto& a = r.study.a) {
      const double q = a->pressure_wall.mean / a->pressure_ideal, q_err = a->pressure_wall.error / a->pressure_ideal;
      ideal_all.push_back(q);
      ideal_all_err.push_back(q_err);
      if (a->pressure_wall.error <= s.law.target_error * a->pressure_wall.mean) {
        ++e.converged;
        ideal.push_back(q);
        ideal_err.push_back(q_err);
        box.push_back(a->pressure_wall.mean / a->pressure_finite_box);
        box_err.push_back(a->pressure_wall.error / a->pressure_finite_box);
        virial.push_back(a->pressure_virial.mean / a->pressure_wall.mean);
      }
    }
    if (const auto& b = r.study.b) {
      ratio.push_back(b->ratio);
      e.ratio_adiabat_ideal = b->ratio_adiabat_ideal;
      e.ratio_adiabat_hard_spheres = b->ratio_adiabat_hard_spheres;
      e.ratio_adiabat_closed_box = b->ratio_adiabat_closed_box;
    }
  }
  e.partial = interrupt_requested() && e.finished + e.failed < e.gases;
  e.ratio_wall_to_ideal = detail::gas_answer(ideal, ideal_err);
  e.ratio_wall_to_ideal_all = detail::gas_answer(ideal_all, ideal_all_err);
  e.ratio_wall_to_finite_box = detail::gas_answer(box, box_err);
  e.ratio_virial_to_wall = detail::gas_answer(virial);
  e.temperature_ratio = detail::gas_answer(ratio);
  for (std::size_t k = 0; k < s.sweep_speeds.size(); ++k) {
    GasSpeedPoint p;
    p.wall_speed = s.sweep_speeds[k];
    std::vector<double> x;
    for (const GasRun& r : runs) {
      if (r.finished && k < r.study.b_sweep.size()) {
        x.push_back(r.study.b_sweep[k].ratio);
        p.ratio_adiabat_hard_spheres = r.study.b_sweep[k].ratio_adiabat_hard_spheres;
        p.ratio_adiabat_closed_box = r.study.b_sweep[k].ratio_adiabat_closed_box;
      }
    }
    p.ratio = detail::gas_answer(x);
    e.sweep.push_back(p);
  }

  std::ostringstream a;
  const auto pm = [&](const GasAnswer& x) {
    std::ostringstream o;
    o << io::format_number(x.estimate.value, 6) << " +- " << io::format_number(x.estimate.error, 2);
    if (x.estimate.dof > 0) {
      o << " (95 %: " << io::format_number(x.estimate.low_95(), 6) << " to " << io::format_number(x.estimate.high_95(), 6)
        << ")";
    }
    return o.str();
  };
  a << "Over " << e.finished << " of " << e.gases << " gases (seeds " << g.seed << " to "
    << g.seed + static_cast<std::uint64_t>(e.gases - 1) << "), the error from their spread:\n";
  if (s.part_a && e.converged > 0) {
    a << "(a) P V / (N k T) = " << pm(e.ratio_wall_to_ideal) << " over the " << e.converged
      << " gases whose pressure reached --target-error (their own errors combined: "
      << io::format_number(e.ratio_wall_to_ideal.within_runs_error, 2) << "); against the closed-box hard-sphere law "
      << pm(e.ratio_wall_to_finite_box) << ", the virial pressure over the wall's " << pm(e.ratio_virial_to_wall)
      << ".\n";
  } else if (s.part_a) {
    a << "(a) no gas's pressure reached --target-error; over all " << e.ratio_wall_to_ideal_all.runs
      << " finished gases P V / (N k T) = " << pm(e.ratio_wall_to_ideal_all) << ".\n";
  }
  if (s.part_b) {
    a << "(b) T_final / T_0 = " << pm(e.temperature_ratio) << " (ideal adiabat " << io::format_number(e.ratio_adiabat_ideal, 6)
      << ", bulk hard spheres " << io::format_number(e.ratio_adiabat_hard_spheres, 6) << ", hard spheres in this closed box "
      << io::format_number(e.ratio_adiabat_closed_box, 6) << ")\n";
    for (const auto& p : e.sweep) {
      a << "    u = " << io::format_number(p.wall_speed, 6) << " m/s: T_final / T_0 = " << pm(p.ratio) << "\n";
    }
  }
  e.answer = a.str();
  e.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return e;
}

// ---- Field tables (springs/io/describe.hpp) ----------------------------------------------------

/// An answer over the gases (a group: its mean, error, interval, the gases behind it).
template <class F>
void describe(F& f, const GasAnswer& x) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  f.answer("mean", x.runs > 0 ? x.estimate.value : none, x.estimate.dof > 0 ? x.estimate.error : none, "1",
           "mean over the gases; its error sd / sqrt(n) from their spread");
  f.field("ci95", analysis::interval_95(x.estimate), "1", "its 95 % interval (Student t, n - 1 dof)");
  f.field("runs", x.runs, "1", "gases behind it");
  f.field("within_runs_error", x.within_runs_error, "1",
          "the runs' own errors combined, sqrt(sum e_i^2) / n (NaN where they have none)");
}

/// One wall speed of the ensemble's sweep.
template <class F>
void describe(F& f, const GasSpeedPoint& p) {
  f.field("u", p.wall_speed, "m/s", "wall speed");
  f.group("T_final/T_0", p.ratio, "temperature ratio of the compression");
  f.field("adiabat_hard_spheres", p.ratio_adiabat_hard_spheres, "1", "the Carnahan-Starling adiabat");
  f.field("adiabat_closed_box", p.ratio_adiabat_closed_box, "1", "the adiabat of hard spheres in this closed box");
}

template <class F>
void describe(F& f, const GasEnsemble& e) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  f.field("gases", e.gases, "1", "independent gases (seeds seed, seed+1, ...)");
  f.field("finished_runs", e.finished, "1", "gases that ran every part");
  f.field("failed_runs", e.failed, "1", "gases that blew up (left out)");
  f.field("partial", e.partial, "", "interrupted before every gas finished");
  f.field("threads", static_cast<long>(e.threads), "1", "worker threads");
  if (e.part_a) {
    f.field("converged_runs", e.converged, "1", "gases whose wall pressure reached --target-error");
    f.group("ratio_wall_to_ideal", e.ratio_wall_to_ideal, "(a) P V / (N k T) over the converged gases");
    f.group("ratio_wall_to_ideal_all", e.ratio_wall_to_ideal_all, "(a) P V / (N k T) over every finished gas");
    f.group("ratio_wall_to_finite_box", e.ratio_wall_to_finite_box,
            "(a) P_wall over the closed-box hard-sphere law (1 if it holds)");
    f.group("ratio_virial_to_wall", e.ratio_virial_to_wall, "(a) P_virial / P_wall (1: one pressure, two estimates)");
  }
  if (e.part_b) {
    f.group("temperature_ratio", e.temperature_ratio, "(b) T_final / T_0");
    f.field("ratio_adiabat_ideal", e.temperature_ratio.runs > 0 ? e.ratio_adiabat_ideal : none, "1",
            "(V_0 / V_1)^(2/3), the ideal gas's adiabat");
    f.field("ratio_adiabat_hard_spheres", e.temperature_ratio.runs > 0 ? e.ratio_adiabat_hard_spheres : none, "1",
            "the Carnahan-Starling adiabat");
    f.field("ratio_adiabat_closed_box", e.temperature_ratio.runs > 0 ? e.ratio_adiabat_closed_box : none, "1",
            "the adiabat of hard spheres in this closed box (the walls' cut of the pair term)");
    f.list("sweep", e.sweep, "(b) T_final / T_0 over the gases at each of --sweep-speeds");
  }
  f.field("wall_seconds", e.wall_seconds, "s", "run time of the other gases");
}

/// One gas of the ensemble, a row of its CSV file; `part_a`/`part_b` say which columns it has
/// (the prototype row's flags set the header).
struct GasRunRow {
  const GasRun* run = nullptr;
  bool part_a = true, part_b = true;
};
template <class F>
void describe(F& f, const GasRunRow& row) {
  static const GasRun none_run;
  const GasRun& r = row.run ? *row.run : none_run;
  const double none = std::numeric_limits<double>::quiet_NaN();
  const auto& a = r.study.a;
  const auto& b = r.study.b;
  f.field("seed", static_cast<double>(r.seed), "1", "seed of the positions and velocities");
  f.field("finished", r.finished ? 1.0 : 0.0, "1", "1 when the gas ran every part");
  f.field("T_drawn", r.study.temperature_drawn, "K", "temperature of the drawn velocities");
  if (row.part_a) {
    f.field("a_blocks", a ? static_cast<double>(a->blocks) : none, "1", "(a) blocks run");
    f.field("a_P_wall", a ? a->pressure_wall.mean : none, "Pa", "(a) pressure on the walls (Eq. 36)");
    f.field("a_P_wall_error", a ? a->pressure_wall.error : none, "Pa", "(a) its standard error from the blocks");
    f.field("a_PV/NkT", a ? a->pressure_wall.mean / a->pressure_ideal : none, "1", "(a) P V / (N k T) at the measured T");
    f.field("a_P_wall/P_box", a ? a->pressure_wall.mean / a->pressure_finite_box : none, "1",
            "(a) over the closed-box hard-sphere law");
  }
  if (row.part_b) {
    f.field("b_T_final/T_0", b ? b->ratio : none, "1", "(b) temperature ratio of the compression");
  }
}

}  // namespace springs::experiments
