find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Unit tests of the apps' shared support (apps/common): one Catch2 executable, each TEST_CASE a
# ctest test.
file(GLOB springs_app_unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(springs_app_unit_tests ${springs_app_unit_sources})
target_link_libraries(springs_app_unit_tests PRIVATE springs_app_support springs_test_main)
target_compile_options(springs_app_unit_tests PRIVATE -Wall -Wextra)
catch_discover_tests(springs_app_unit_tests TEST_PREFIX "apps.")

# springs_app_test(NAME <test> APP <target> [ARGS <arg>...] [EXPECT_CODE <n>] [STDERR_REGEX <re>]
#                  [CHECKS <python expression>...] [NO_OUTPUT] [NO_SUMMARY] [STALE]
#                  [FSIZE <bytes>] [WHOLE_ROWS <csv file>])
# Runs the app with --out <fresh folder>, checks its exit code (default 0), optionally that stderr
# matches a regex, that every CHECKS expression holds for s = summary.json, or (NO_OUTPUT) that
# the app wrote nothing at all. NO_SUMMARY: no summary.json (nor a temporary one) exists after
# the run. STALE: the folder first holds an earlier run's files (summary.json, old.csv,
# frames/frame_000099.png) and a user's keep.txt; the first three must be gone, keep.txt kept.
# FSIZE: the app runs with RLIMIT_FSIZE = <bytes> (a write failure). WHOLE_ROWS: that CSV ends
# with a newline (no half row). The argument <empty> stands for the empty string.
function(springs_app_test)
  cmake_parse_arguments(T "NO_OUTPUT;NO_SUMMARY;STALE" "NAME;APP;EXPECT_CODE;STDERR_REGEX;FSIZE;WHOLE_ROWS" "ARGS;CHECKS"
                        ${ARGN})
  if(NOT DEFINED T_FSIZE)
    set(T_FSIZE 0)
  endif()
  if(NOT DEFINED T_EXPECT_CODE)
    set(T_EXPECT_CODE 0)
  endif()
  string(REPLACE ";" "|" args "${T_ARGS}")
  string(REPLACE ";" "|" checks "${T_CHECKS}")
  add_test(NAME app.${T_NAME}
    COMMAND ${CMAKE_COMMAND}
      "-DAPP=$<TARGET_FILE:${T_APP}>" "-DARGS=${args}" "-DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}"
      "-DEXPECT_CODE=${T_EXPECT_CODE}" "-DSTDERR_REGEX=${T_STDERR_REGEX}" "-DCHECKS=${checks}"
      "-DNO_OUTPUT=${T_NO_OUTPUT}" "-DNO_SUMMARY=${T_NO_SUMMARY}" "-DSTALE=${T_STALE}" "-DFSIZE=${T_FSIZE}"
      "-DWHOLE_ROWS=${T_WHOLE_ROWS}" "-DRUNNER=${CMAKE_CURRENT_SOURCE_DIR}/run_limited.py" "-DPYTHON=${Python3_EXECUTABLE}"
      "-DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_app_test.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

set(S ${PROJECT_SOURCE_DIR}/scenarios)

# ---- ex1 ------------------------------------------------------------------------------------------
# The measured velocity variance against the stationary Ornstein-Uhlenbeck value: the second half
# of the run spans 7.5 velocity correlation times m/c = 10 for 3 particles x 2 components, about 45
# independent samples, so the estimate scatters by about 21 %: the app's own standard error from
# the AR(1) correlation must say so (between 15 and 30 %), and the variance lie within 3 of them.
# The normal reading drifts at mean force / drag = 0.25/0.1 = 2.5; over the second half of 3000
# steps (15 correlation times, 45 samples) its mean scatters by sqrt(0.126/45) = 0.053, with
# Var(v) = 0.126 from the same formula for sigma = 0.5: allow 0.25 (5 sigma).
springs_app_test(NAME ex1.default APP ex1_random
  CHECKS "s['status'] == 'completed'" "s['steps_taken'] == 1500" "s['parameters']['seed'] == 1"
         "0.15 < s['results']['velocity_variance_second_half_error'] / s['results']['velocity_variance_stationary'] < 0.3"
         "abs(s['results']['velocity_variance_second_half'] - s['results']['velocity_variance_stationary']) < 3 * s['results']['velocity_variance_second_half_error']")
springs_app_test(NAME ex1.scenario APP ex1_random ARGS --scenario ${S}/ex1_random.toml --steps 200
  CHECKS "s['steps_taken'] == 200" "s['parameter_sources']['steps'] == 'command line'"
         "s['parameter_sources']['dt'] == 'scenario'")
springs_app_test(NAME ex1.normal_drifts APP ex1_random ARGS --distribution normal --steps 3000
  CHECKS "abs(s['results']['velocity_mean_second_half'][0] - 2.5) < 0.25"
         "abs(s['results']['velocity_mean_second_half'][1] - 2.5) < 0.25")
springs_app_test(NAME ex1.bad_dt APP ex1_random ARGS --dt -1 EXPECT_CODE 2
  STDERR_REGEX "option --dt: value -1 is not allowed .allowed: .0, 10. or auto.\n" NO_OUTPUT)
springs_app_test(NAME ex1.dt_auto APP ex1_random ARGS --dt auto --steps 100
  CHECKS "s['stability']['auto']" "s['parameter_sources']['dt'] == 'auto'"
         "abs(s['parameters']['dt'] - 0.5 * 2 / 0.1) < 1e-6" "s['stability']['dt_limit'] > 19.99")
springs_app_test(NAME ex1.bad_choice APP ex1_random ARGS --distribution gauss EXPECT_CODE 2
  STDERR_REGEX "option --distribution: value 'gauss' is not allowed \\(allowed: uniform, normal\\)" NO_OUTPUT)
springs_app_test(NAME ex1.unknown_option APP ex1_random ARGS --frobnicate 3 EXPECT_CODE 2
  STDERR_REGEX "frobnicate" NO_OUTPUT)

# ---- ex2 ------------------------------------------------------------------------------------------
# Parts a, c and d: the step-halving error is the discretisation error itself, so the answer lies
# within it of the closed form, with 50 % to spare for the next order.
springs_app_test(NAME ex2.part_a APP ex2_spring ARGS --part a --t-end 3
  CHECKS "abs(s['results']['a']['period_numeric'] / s['results']['a']['period_analytic'] - 1) < 1e-4"
         "abs(s['results']['a']['period_numeric'] - s['results']['a']['period_analytic']) < 1.5 * s['results']['a']['period_numeric_error']"
         "abs(s['results']['a']['length_min'] - 0.2) < 1e-4")
springs_app_test(NAME ex2.part_b APP ex2_spring ARGS --part b --t-end 3 --sweep-periods 5
  CHECKS "s['results']['b']['energy_variation_per_oscillation'] < 1e-4"
         "0.035 < s['results']['b']['largest_dt_under_tolerance']['leapfrog']['largest_dt'] < 0.055"
         "1e-4 < s['results']['b']['largest_dt_under_tolerance']['euler']['largest_dt'] < 2e-3")
# --tol reaches the adaptive integrator: at 1e-10 dopri5 keeps the energy to ~1e-9 per
# oscillation (the default 1e-6 gives 7e-6, so this fails if --tol is ignored).
springs_app_test(NAME ex2.dopri5_tol APP ex2_spring ARGS --part b --t-end 3 --sweep-periods 5 --integrator dopri5 --tol 1e-10
  CHECKS "s['parameters']['tol'] == 1e-10" "s['results']['b']['energy_variation_per_oscillation'] < 1e-8")
springs_app_test(NAME ex2.part_c APP ex2_spring ARGS --scenario ${S}/ex2c_damped.toml --decay-dts 0.001,0.01
  CHECKS "abs(s['results']['c']['by_dt'][0]['relative_error']) < 2e-3"
         "all(abs(p['decay_time_numeric'] - p['decay_time_analytic']) < 1.5 * p['decay_time_numeric_error'] for p in s['results']['c']['by_dt'])"
         "abs(s['results']['c']['by_dt'][1]['relative_error']) < 2e-2"
         "abs(s['results']['c']['decay_time_analytic'] - 4.605170186) < 1e-8")
springs_app_test(NAME ex2.part_d APP ex2_spring ARGS --scenario ${S}/ex2d_rotating.toml
  CHECKS "abs(s['results']['d']['angular_momentum_initial'] - 9) < 1e-9"
         "abs(s['results']['d']['equilibrium_length_numeric'] - s['results']['d']['equilibrium_length_analytic']) < 1e-3"
         "abs(s['results']['d']['equilibrium_length_numeric'] - s['results']['d']['equilibrium_length_analytic']) < 1.5 * s['results']['d']['equilibrium_length_numeric_error']"
         "abs(s['results']['d']['turning_points_numeric'][1] - s['results']['d']['turning_points_analytic'][1]) < 1e-3")
springs_app_test(NAME ex2.bad_part APP ex2_spring ARGS --part e EXPECT_CODE 2
  STDERR_REGEX "option --part: value 'e' is not allowed" NO_OUTPUT)
springs_app_test(NAME ex2.bad_scenario_key APP ex2_spring ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_key.toml
  EXPECT_CODE 2 STDERR_REGEX "bad_key.toml line 3: key 'spring_constant' is unknown" NO_OUTPUT)
springs_app_test(NAME ex2.bad_scenario_type APP ex2_spring ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_type.toml
  EXPECT_CODE 2 STDERR_REGEX "bad_type.toml line 2: key 'dt': value '.small.' \\(a string\\) is not a number or auto \\(allowed: .0, 1. or auto\\)\n"
  NO_OUTPUT)
springs_app_test(NAME ex2.bad_scenario_range APP ex2_spring ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_range.toml
  EXPECT_CODE 2 STDERR_REGEX "bad_range.toml line 2: key 'ks': value -3 is not allowed .allowed: .0, inf..\n" NO_OUTPUT)
springs_app_test(NAME ex2.unstable_dt_refused APP ex2_spring ARGS --part a --dt 0.5 EXPECT_CODE 2
  STDERR_REGEX "--dt 0.5 is not below the stability limit 0.447214 of leapfrog.*--force to run anyway" NO_OUTPUT)
springs_app_test(NAME ex2.euler_refused APP ex2_spring ARGS --part a --integrator euler EXPECT_CODE 2
  STDERR_REGEX "--dt 0.001 is not below the stability limit 0 of euler" NO_OUTPUT)
# Half of RK4's limit samples the motion 4.4 times a period, too coarsely for the period's
# turning points: the run ends as planned, but without that answer, and says so (exit 3).
springs_app_test(NAME ex2.dt_auto_rk4 APP ex2_spring ARGS --part a --t-end 3 --dt auto --integrator rk4 EXPECT_CODE 3
  STDERR_REGEX "incomplete: no value for a.period_numeric"
  CHECKS "s['parameter_sources']['dt'] == 'auto'" "abs(s['parameters']['dt'] - 0.5 * 2 * 2 ** 0.5 / 20 ** 0.5) < 1e-6"
         "abs(s['stability']['dt_limit'] - 2 * 2 ** 0.5 / 20 ** 0.5) < 1e-6" "s['status'] == 'incomplete'"
         "s['simulation_ended'] == 'completed'" "s['missing_answers'] == ['a.period_numeric']")
springs_app_test(NAME ex2.blow_up_reported APP ex2_spring ARGS --part a --dt 0.5 --force EXPECT_CODE 3
  STDERR_REGEX "runaway energy at step [1-9][0-9]* .t = [0-9.e+-]+.: total energy .*above the estimated stability limit 0.447"
  CHECKS "s['status'] == 'failed'" "s['failed_at_step'] > 0")

# ---- ex3 ------------------------------------------------------------------------------------------
# The README's main job: mu over as many floors as it takes (--seeds auto) is trusted, its 95 %
# interval within +-10 % of it; one 16-circle floor alone has no error of its own.
springs_app_test(NAME ex3.default_v7 APP ex3_micro ARGS --v0 7
  CHECKS "s['status'] == 'stopped'" "s['results']['end'] == 'left_surface'"
         "s['results']['floors']['trusted']" "s['results']['floors']['measured_runs'] >= 8"
         "0.1 < s['results']['floors']['mu'] < 0.3"
         "s['results']['floors']['mu_ci95'][1] - s['results']['floors']['mu_ci95'][0] <= 0.2 * s['results']['floors']['mu']"
         "s['results']['floors']['mu_ci95'][0] < s['results']['floors']['mu'] < s['results']['floors']['mu_ci95'][1]"
         "0.05 < s['results']['friction']['mu'] < 0.4" "s['results']['friction']['error_dof'] == 0"
         "0.6 < s['results']['friction']['normal_force_ratio'] < 1.4"
         "s['results']['energy']['max_total_drift_relative_to_initial_kinetic'] < 2e-3"
         "s['parameters']['v0'] == 7" "s['files'][1]['file'] == 'floors.csv'"
         "s['files'][1]['rows'] == s['results']['floors']['finished_runs']")
springs_app_test(NAME ex3.scenario_v3 APP ex3_micro ARGS --scenario ${S}/ex3_v3.toml
  CHECKS "s['parameter_sources']['v0'] == 'scenario'" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu'] < 0.4")
springs_app_test(NAME ex3.long_surface_trusted APP ex3_micro ARGS --v0 3 --circles 200
  CHECKS "s['results']['end'] == 'stopped'" "s['results']['floors']['trusted']"
         "s['results']['friction']['r_squared'] > 0.95")
# Too short to measure: one stage of floors (more cannot lengthen the phase) and no mu over them:
# status incomplete, exit 3, the verdict saying why.
springs_app_test(NAME ex3.short_run_flagged APP ex3_micro ARGS --t-end 0.2 EXPECT_CODE 3
  STDERR_REGEX "incomplete: no value for floors.mu"
  CHECKS "s['results']['end'] == 't_end'" "not s['results']['friction']['trusted']" "s['status'] == 'incomplete'"
         "s['simulation_ended'] == 'completed'" "s['results']['floors']['floors'] == 8"
         "s['missing_answers'] == ['floors.mu']" "s['results']['floors']['verdict'].startswith('fewer than two runs')")
# 5 floors per speed are too few for +-10 %: every speed is reported, counted untrusted, and the
# sweep ends with status untrusted naming them (exit 3), its files whole.
springs_app_test(NAME ex3.sweep APP ex3_micro ARGS --sweep --surfaces 5 EXPECT_CODE 3
  STDERR_REGEX "untrusted: mu not trusted at v0 = 3: mu too uncertain"
  CHECKS "len(s['results']['by_v0']) == 3" "s['results']['by_v0'][2]['finished_runs'] == 5"
         "s['status'] == 'untrusted'" "s['results']['trusted_speeds'] < 3"
         "all(g['measured_runs'] == 5 and g['mu_error'] > 0 for g in s['results']['by_v0'])"
         "s['results']['failed_runs'] == 0"
         "s['results']['velocity_dependence']['ci95'][0] < s['results']['velocity_dependence']['slope_dmu_dv0'] < s['results']['velocity_dependence']['ci95'][1]")
springs_app_test(NAME ex3.rk4 APP ex3_micro ARGS --v0 7 --integrator rk4
  CHECKS "s['results']['stability']['integrator'] == 'rk4'" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu'] < 0.4")
# kd = 0 on 200 circles: the object creeps at ~0.8 after the deceleration; the fit leaves it out.
# (One floor, --seeds 1: it has no error of its own, so the run is untrusted, exit 3.)
springs_app_test(NAME ex3.long_surface_creep APP ex3_micro ARGS --v0 7 --circles 200 --seeds 1 EXPECT_CODE 3
  CHECKS "s['status'] == 'untrusted'" "s['results']['phases']['creeping']" "s['results']['phases']['creep_duration'] > 5"
         "s['results']['friction']['t_end'] < s['results']['time_reached'] - 5"
         "0.3 < s['results']['phases']['creep_mean_speed'] < 1.5")
springs_app_test(NAME ex3.direction_180_positions APP ex3_micro ARGS --v0 7 --direction 180 --layout positions
  CHECKS "s['results']['direction_of_travel'][0] == -1" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu_impulse'] < 0.4" "s['parameters']['layout'] == 'positions'")
springs_app_test(NAME ex3.bad_direction_2d APP ex3_micro ARGS --direction 90 EXPECT_CODE 2
  STDERR_REGEX "option --direction: value 90.* is not allowed in 2D" NO_OUTPUT)
springs_app_test(NAME ex3.bad_sweep_list APP ex3_micro ARGS --sweep --sweep-v0 3,x EXPECT_CODE 2
  STDERR_REGEX "option --sweep-v0: value 'x' is not a number" NO_OUTPUT)
# Energy drift. An undamped object sliding and creeping over 1000 circles from their middle
# (the long run of docs/contacts.md, cut to t = 1500): the mirror rule's O(dt) energy error per
# contact adds up and crosses the 5 % tolerance at t = 885 (seed 1): status "energy drift", exit 3,
# the CSV whole and ending at the crossing. Split-step keeps the same run to 0.06 % (its O(dt^2)
# per contact; measured), so it completes; with --allow-drift the mirror run reaches t_end too
# (exit 0) and its status says it drifted. Each takes under 2 s.
set(long_slide --circles 1000 --v0 5 --stop-speed 0 --start-x 500 --t-end 1500 --seed 1 --seeds 1)
springs_app_test(NAME ex3.drift_mirror_stops APP ex3_micro ARGS ${long_slide} --contact mirror EXPECT_CODE 3
  STDERR_REGEX "energy drift: largest .E.t. - E.0.. = [0-9.]+ % of .E.0.. at t = [0-9.]+ .tolerance 5 %.; it crossed the tolerance at t = 8[0-9][0-9].[0-9]+; likely cause: the mirror contact rule.*use --contact split-step.*smaller --dt"
  WHOLE_ROWS ex3.csv
  CHECKS "s['status'] == 'energy drift'" "s['parameters']['contact'] == 'mirror'" "s['results']['end'] == 'energy_drift'"
         "not s['results']['energy_ledger']['kept']" "800 < s['results']['energy_ledger']['first_crossing_time'] < 900"
         "s['results']['energy_ledger']['first_crossing_time'] == s['results']['time_reached']"
         "s['results']['energy_ledger']['balance'] == 'E(t) - E(0)'" "'crossed the tolerance' in s['error']")
# One floor alone (--seeds 1) has no error of its own: untrusted (exit 3), its energy books kept.
springs_app_test(NAME ex3.drift_split_step_keeps APP ex3_micro ARGS ${long_slide} EXPECT_CODE 3
  CHECKS "s['status'] == 'untrusted'" "s['simulation_ended'] == 'completed'" "s['parameters']['contact'] == 'split-step'"
         "s['parameter_sources']['contact'] == 'default'" "s['parameters']['start_x'] == 500"
         "s['results']['contact_rule'] == 'split-step'" "s['results']['energy_ledger']['kept']"
         "s['results']['energy_ledger']['max_drift'] < 2e-3" "s['results']['energy_ledger']['first_crossing_time'] is None"
         "s['time_reached'] == 1500" "'notes' not in s")
springs_app_test(NAME ex3.drift_allowed APP ex3_micro ARGS ${long_slide} --contact mirror --allow-drift
  CHECKS "s['status'] == 'energy drift allowed'" "s['simulation_ended'] == 'completed'" "s['time_reached'] == 1500" "s['parameters']['allow_drift']"
         "not s['results']['energy_ledger']['kept']" "s['results']['energy_ledger']['max_drift'] > 0.05"
         "len(s['notes']) == 1" "'energy drift' in s['notes'][0] and '--allow-drift' in s['notes'][0]")
springs_app_test(NAME ex3.drift_tolerance_scenario APP ex3_micro ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/contact_mirror.toml
  CHECKS "s['parameter_sources']['contact'] == 'scenario'" "s['parameters']['contact'] == 'mirror'"
         "s['parameters']['drift_tolerance'] == 0.1" "s['results']['energy_ledger']['tolerance'] == 0.1"
         "s['results']['contact_rule'] == 'mirror'")
springs_app_test(NAME ex3.bad_contact APP ex3_micro ARGS --contact bounce EXPECT_CODE 2
  STDERR_REGEX "option --contact: value 'bounce' is not allowed \\(allowed: mirror, time-of-impact, split-step\\)\n" NO_OUTPUT)
springs_app_test(NAME ex3.bad_start_x APP ex3_micro ARGS --start-x 14 EXPECT_CODE 2
  STDERR_REGEX "option --start-x: value 14.* puts the object beyond the floor .allowed: .0.0+, 8.3" NO_OUTPUT)
springs_app_test(NAME ex3.bad_drift_tolerance APP ex3_micro ARGS --drift-tolerance 0 EXPECT_CODE 2
  STDERR_REGEX "option --drift-tolerance: value 0 is not allowed .allowed: .0, 1..\n" NO_OUTPUT)

# ---- ex4 ------------------------------------------------------------------------------------------
# --sweep: parts a and b, each over its speeds and floors (a_sweep.csv, b_sweep.csv); 4 floors per
# speed are too few for a trusted mu (exit 3, files whole); part c has no mu to sweep.
springs_app_test(NAME ex4.sweep APP ex4_macro ARGS --sweep --surfaces 4 --sweep-v0 3,5 --threads 2 EXPECT_CODE 3
  WHOLE_ROWS b_sweep.csv
  CHECKS "s['status'] == 'untrusted'" "len(s['results']['a']['by_v0']) == 2" "len(s['results']['b']['by_v0']) == 2"
         "s['results']['a']['by_v0'][1]['finished_runs'] == 4" "s['results']['b']['planned_runs'] == 8"
         "'c' not in s['results']")
springs_app_test(NAME ex4.sweep_part_c_refused APP ex4_macro ARGS --sweep --part c EXPECT_CODE 2
  STDERR_REGEX "option --sweep: part c asks whether the object tumbles" NO_OUTPUT)
springs_app_test(NAME ex4.part_a APP ex4_macro ARGS --scenario ${S}/ex4a_damped.toml
  CHECKS "s['results']['a']['settings']['kd'] == 5" "s['results']['a']['settings']['dt'] == 0.01"
         "s['results']['a']['stability']['substeps'] == 1" "0.05 < s['results']['a']['friction']['mu'] < 0.4"
         "s['results']['a']['energy']['final']['total'] < s['results']['a']['energy']['initial']['total']")
springs_app_test(NAME ex4.part_b APP ex4_macro ARGS --part b
  CHECKS "s['results']['b']['settings']['ks'] == 1000" "s['results']['b']['settings']['R'] == 0.75"
         "0.005 < s['results']['b']['stability']['leapfrog_dt_limit'] < 0.0055"
         "s['results']['b']['stability']['substeps'] == 2" "s['results']['b']['end'] == 'left_surface'")
springs_app_test(NAME ex4.part_b_unstable_refused APP ex4_macro ARGS --part b --dt 0.006 --substeps 1
  EXPECT_CODE 2 STDERR_REGEX "dt/substeps = 0.006 is not below the leapfrog stability limit 0.0052" NO_OUTPUT)
# Backward Euler at ten times the step is stable, but its numerical damping takes 19 % of E(0)
# in the first step, which the energy books see: the run goes on only with --allow-drift, and
# the summary names the integrator as the likely cause.
springs_app_test(NAME ex4.part_b_backward_euler_large_dt APP ex4_macro ARGS --part b --integrator backward-euler --dt 0.05 --substeps 1 --allow-drift
  CHECKS "s['results']['b']['stability']['integrator'] == 'backward-euler'" "s['results']['b']['stability']['substeps'] == 1"
         "s['results']['b']['stability']['dt_limit'] is None" "s['results']['b']['end'] == 'left_surface'"
         "s['status'] == 'energy drift allowed'" "not s['results']['b']['energy_ledger']['kept']"
         "'the integrator backward-euler does not keep energy' in s['notes'][0]")
springs_app_test(NAME ex4.part_b_backward_euler_drift APP ex4_macro ARGS --part b --integrator backward-euler --dt 0.05 --substeps 1
  EXPECT_CODE 3 STDERR_REGEX "energy drift \\(b\\): .* it crossed the tolerance at t = 0.05; likely cause: the integrator backward-euler"
  CHECKS "s['status'] == 'energy drift'" "s['results']['b']['end'] == 'energy_drift'")
springs_app_test(NAME ex4.part_b_verlet_auto APP ex4_macro ARGS --part b --integrator verlet --dt auto
  CHECKS "s['parameter_sources']['dt'] == 'auto'" "s['results']['b']['stability']['substeps'] == 1"
         "abs(s['results']['b']['settings']['dt'] - 0.5 * s['results']['b']['stability']['dt_limit']) < 1e-9"
         "s['results']['b']['end'] == 'left_surface'")
springs_app_test(NAME ex4.part_c_tumbles APP ex4_macro ARGS --scenario ${S}/ex4c_tumble.toml
  CHECKS "s['results']['c']['tumbled']" "s['results']['c']['first_contact_time'] > 0.3")

# ---- frames ---------------------------------------------------------------------------------------
springs_app_test(NAME frames.bad_size APP ex2_spring ARGS --part a --frames --size 1280x7 EXPECT_CODE 2
  STDERR_REGEX "option --size: value '1280x7' is not allowed" NO_OUTPUT)
if(SPRINGS_HAVE_RENDER)
  # 1 time unit at 30 frames per time unit: frames at t = 0, 1/30, ..., 1 (31 of them).
  springs_app_test(NAME frames.ex2_part_d APP ex2_spring ARGS --part d --t-end 1 --frames --size 320x180
    CHECKS "s['frames']['d']['frames'] == 31" "s['frames']['d']['worker_ms_per_frame'] > 0")
  springs_app_test(NAME frames.ex1 APP ex1_random ARGS --steps 30 --frames --size 160x90
    CHECKS "s['frames']['frames'] == 10")
  springs_app_test(NAME frames.ex3 APP ex3_micro ARGS --v0 7 --t-end 0.2 --seeds 1 --frames --size 320x180
    EXPECT_CODE 3 CHECKS "s['frames']['frames'] >= 24" "s['status'] == 'untrusted'")  # 0.2 is too short for mu
else()
  springs_app_test(NAME frames.unavailable APP ex2_spring ARGS --part a --frames EXPECT_CODE 2
    STDERR_REGEX "this build has no rendering" NO_OUTPUT)
endif()

# ---- bonus1 ---------------------------------------------------------------------------------------
springs_app_test(NAME bonus1.default APP bonus1_slide3d ARGS --scenario ${S}/bonus1_default.toml
  CHECKS "s['status'] == 'stopped'" "s['results']['end'] == 'left_surface'" "s['parameters']['floor'] == 'spheres'"
         "0.05 < s['results']['friction']['mu'] < 0.4" "s['results']['floors']['trusted']"
         "0.8 < s['results']['floors']['normal_force_ratio'] < 1.2"
         "len(s['results']['impulse']) == 3" "s['results']['energy']['dissipated'] > 0"
         "s['results']['stability']['substeps'] == 1")
springs_app_test(NAME bonus1.micro APP bonus1_slide3d ARGS --scenario ${S}/bonus1_micro.toml
  CHECKS "s['parameters']['kd'] == 0" "s['results']['end'] == 'left_surface'"
         "s['results']['energy']['max_total_drift_relative_to_initial_kinetic'] < 2e-3")
# One layer on cylinders is the 2D run of ex4a (tests/experiments/test_slide3d.cpp checks it to round-off).
springs_app_test(NAME bonus1.cylinders_one_layer APP bonus1_slide3d ARGS --floor cylinders --layers 1
  CHECKS "s['parameters']['floor'] == 'cylinders'" "s['results']['contacts'] == 27" "abs(s['results']['friction']['mu'] - 0.175243) < 1e-5")
springs_app_test(NAME bonus1.direction_45 APP bonus1_slide3d ARGS --direction 45 --circles 40 --floor-depth 40 --layout positions
  CHECKS "abs(s['results']['direction_of_travel'][0] - 0.5 ** 0.5) < 1e-12" "s['results']['floors']['trusted']"
         "s['parameters']['layout'] == 'positions'")
springs_app_test(NAME bonus1.sweep APP bonus1_slide3d ARGS --sweep --surfaces 3 --sweep-v0 4,6 EXPECT_CODE 3
  CHECKS "s['status'] == 'untrusted'" "s['results']['finished_runs'] == 6" "not s['results']['partial']" "'ci95' in s['results']['velocity_dependence']")
springs_app_test(NAME bonus1.bad_layers APP bonus1_slide3d ARGS --layers 0 EXPECT_CODE 2
  STDERR_REGEX "option --layers: value 0 is not allowed .allowed: .1, 1000..\n" NO_OUTPUT)
springs_app_test(NAME bonus1.bad_direction APP bonus1_slide3d ARGS --direction nan EXPECT_CODE 2
  STDERR_REGEX "option --direction: value nan is not allowed" NO_OUTPUT)
springs_app_test(NAME bonus1.object_does_not_fit APP bonus1_slide3d ARGS --circles 4 EXPECT_CODE 2
  STDERR_REGEX "does not fit over the floor" NO_OUTPUT)
springs_app_test(NAME bonus1.unstable_refused APP bonus1_slide3d ARGS --ks 1000 --kd 50 --dt 0.01 --substeps 1 EXPECT_CODE 2
  STDERR_REGEX "dt/substeps = 0.01 is not below the leapfrog stability limit" NO_OUTPUT)
if(SPRINGS_HAVE_RENDER)
  springs_app_test(NAME frames.bonus1 APP bonus1_slide3d ARGS --t-end 0.2 --seeds 1 --frames --size 160x90
    EXPECT_CODE 3 CHECKS "s['frames']['frames'] >= 12" "s['status'] == 'untrusted'")  # 0.2 is too short for mu
endif()

# ---- bonus3_gas -----------------------------------------------------------------------------------
# (a) The wall pressure over its block error must match the hard-sphere law with the walls' cut of
# the pair term (exact to ~1e-4 at eta = 0.0067, see tests/experiments/test_gas.cpp) within 4
# standard errors plus 1e-4; the ideal law NkT/V lies 2.4 % (> 100 errors) below it. Collisions
# are elastic: E_k changes by round-off only.
springs_app_test(NAME bonus3.part_a APP bonus3_gas ARGS --scenario ${S}/bonus3_a.toml
  CHECKS "s['status'] == 'completed'" "s['parameters']['seed'] == 1"
         "abs(s['results']['a']['pressure_wall_Pa'] - s['results']['a']['pressure_finite_box_Pa']) < 4 * s['results']['a']['pressure_wall_Pa_error'] + 1e-4 * s['results']['a']['pressure_ideal_Pa']"
         "s['results']['a']['ratio_wall_to_ideal'] > 1.02"
         "s['results']['a']['kinetic_energy_max_relative_change'] < 1e-12"
         "abs(s['results']['centre_side_m'] - 1.25912e-08) < 1e-12")
# A wall far slower than the molecules (1 m/s at 1e9 K) would compress for hours: refused up front.
springs_app_test(NAME bonus3.compression_too_slow APP bonus3_gas ARGS --part b --temperature 1e9 EXPECT_CODE 2
  STDERR_REGEX "options --wall-speed/--sweep-speeds/--temperature/--mass/--volume-factor: the compression at u = 1 m/s lasts [0-9.e+]+ box-crossing times .*allowed: at most 1e\\+05" NO_OUTPUT)
# (b) Slow walls (u = 10 m/s, 0.03 of the thermal speed) follow the hard-sphere adiabat to 2 %; the
# sweep's fastest walls heat more; the energy gained is the walls' work.
springs_app_test(NAME bonus3.part_b APP bonus3_gas ARGS --part b --wall-speed 10 --samples 20 --sweep-speeds 10,300
  CHECKS "abs(s['results']['b']['ratio'] / s['results']['b']['ratio_adiabat_hard_spheres'] - 1) < 0.02"
         "abs(s['results']['b']['ratio_adiabat_ideal'] - 16) < 1e-9"
         "s['results']['b']['energy_balance_error'] < 1e-12"
         "s['results']['b_sweep'][1]['ratio'] > 1.2 * s['results']['b_sweep'][0]['ratio']")
springs_app_test(NAME bonus3.scenario_b APP bonus3_gas ARGS --scenario ${S}/bonus3_b.toml --sweep-speeds 100 --wall-speed 30
  CHECKS "s['parameter_sources']['wall_speed'] == 'command line'" "s['parameter_sources']['volume_factor'] == 'scenario'"
         "s['results']['b']['ratio'] > 15")
# --seeds: the answers over 4 independent gases, each with its row in gases.csv; the spread's
# error of P V / (N k T) is of the order of one run's (~1e-4) and below the 0.002 the docs quote.
springs_app_test(NAME bonus3.seeds APP bonus3_gas ARGS --seeds 4 --threads 2 --samples 5 WHOLE_ROWS gases.csv
  CHECKS "s['status'] == 'completed'" "s['results']['gases']['gases'] == 4"
         "s['results']['gases']['ratio_wall_to_ideal']['runs'] == 4"
         "0 < s['results']['gases']['ratio_wall_to_ideal']['mean_error'] < 0.002"
         "s['results']['gases']['temperature_ratio']['runs'] == 4"
         "len(s['results']['gases']['temperature_ratio']['ci95']) == 2")
# No gas reaches an unreachable --target-error: the summary says which answers are missing and why.
springs_app_test(NAME bonus3.seeds_unconverged APP bonus3_gas ARGS --part a --seeds 3 --target-error 1e-5 --max-blocks 20
  EXPECT_CODE 3 STDERR_REGEX "0 of 3 gases reached --target-error"
  CHECKS "s['status'] == 'incomplete'" "s['results']['gases']['converged_runs'] == 0"
         "s['results']['gases']['ratio_wall_to_ideal_all']['runs'] == 3" "'target-error' in s['untrusted_reason']")
springs_app_test(NAME bonus3.text_velocities APP bonus3_gas ARGS --part a --velocities text --exact-temperature --max-blocks 20
  CHECKS "abs(s['results']['a']['temperature_K'] - 293) < 1e-9")
springs_app_test(NAME bonus3.bad_radius APP bonus3_gas ARGS --radius -1 EXPECT_CODE 2
  STDERR_REGEX "option --radius: value -1 is not allowed .allowed: .0, 0.001..\n" NO_OUTPUT)
springs_app_test(NAME bonus3.bad_particles APP bonus3_gas ARGS --particles 0 EXPECT_CODE 2
  STDERR_REGEX "option --particles: value 0 is not allowed" NO_OUTPUT)
springs_app_test(NAME bonus3.too_dense APP bonus3_gas ARGS --pressure 1e10 EXPECT_CODE 2
  STDERR_REGEX "too high to place the spheres: at most 0.409" NO_OUTPUT)
springs_app_test(NAME bonus3.bad_wall_speed APP bonus3_gas ARGS --wall-speed 0 EXPECT_CODE 2
  STDERR_REGEX "option --wall-speed: value 0 is not allowed" NO_OUTPUT)
springs_app_test(NAME bonus3.bad_sweep APP bonus3_gas ARGS --sweep-speeds 1,fast EXPECT_CODE 2
  STDERR_REGEX "option --sweep-speeds: value 'fast' is not a number" NO_OUTPUT)
if(SPRINGS_HAVE_RENDER)
  # u = 300 m/s closes the box in 3 L_c / (2u) = 0.063 ns; at 0.1 ns per second of video and 30 frames/s
  # the frames are 3.3 ps apart: t = 0, 3.3 ps, ..., 19 of them.
  springs_app_test(NAME bonus3.frames APP bonus3_gas ARGS --part b --wall-speed 300 --frames --size 160x120 --playback-speed 1e-10
    CHECKS "s['frames']['b']['frames'] == 19")
endif()

# ---- bonus2_marble --------------------------------------------------------------------------------
# The default drop cut to 3 s (the first bounces; 2.5 s of wall time at most on a shared machine):
# the momentum ledger closes to round-off (1e-9 of M g t, far above the ~1e-12 it reaches), the
# first apparent restitution is below 1 (the net takes energy) and the first impact is at
# t = sqrt(2 H / g) = 0.553 s for H = 1.5 m (plus the few ms until a particle is inside the marble).
springs_app_test(NAME bonus2.default_first_bounces APP bonus2_marble ARGS --t-end 3 --no-static --contact mirror
  CHECKS "s['status'] == 'completed'" "s['results']['bounce_count'] >= 2"
         "0.2 < s['results']['bounces'][0]['apparent_restitution'] < 1"
         "abs(s['results']['bounces'][0]['impact_time'] - 0.553) < 0.03"
         "0.3 < s['results']['largest_sag'] < 0.8"
         "s['results']['ledgers']['max_momentum_residual'] < 1e-9 * s['results']['ledgers']['momentum_scale']"
         "s['results']['ledgers']['exact_quadrature']" "s['results']['contact']['max_step_fraction'] < 0.05"
         "s['stability']['auto']" "s['stability']['dt'] <= s['stability']['no_tunnelling_dt_auto']")
# The same under the default split-step rule: the split steps evaluate the force at contact
# instants the ledger does not see, so the momentum books close only to second order in dt per
# split step (7.7e-5 of M g t over the 20 s default run; 1e-3 allows 13 times that), while the
# energy books (without the discrete contact's own energy) stay within 1 % of E(0).
springs_app_test(NAME bonus2.split_step_first_bounces APP bonus2_marble ARGS --t-end 3 --no-static
  CHECKS "s['status'] == 'completed'" "s['parameters']['contact'] == 'split-step'" "s['results']['contact']['rule'] == 'split-step'"
         "abs(s['results']['bounces'][0]['impact_time'] - 0.553) < 0.03" "0.3 < s['results']['largest_sag'] < 0.8"
         "not s['results']['ledgers']['exact_quadrature']"
         "s['results']['ledgers']['max_momentum_residual'] < 1e-3 * s['results']['ledgers']['momentum_scale']"
         "s['results']['energy_ledger']['kept']" "s['results']['energy_ledger']['max_drift'] < 0.01"
         "s['results']['energy_ledger']['balance'] == 'E(t) + dissipated(t) - E(0)'")
springs_app_test(NAME bonus2.bad_contact APP bonus2_marble ARGS --contact split EXPECT_CODE 2
  STDERR_REGEX "option --contact: value 'split' is not allowed \\(allowed: mirror, time-of-impact, split-step\\)" NO_OUTPUT)
# The undamped, elastic variant: nothing dissipated, the energy kept to 1 % over 2 s.
springs_app_test(NAME bonus2.elastic_scenario APP bonus2_marble ARGS --scenario ${S}/bonus2_elastic.toml --t-end 2 --no-static
  CHECKS "s['parameter_sources']['kd'] == 'scenario'" "s['results']['ledgers']['damping_loss'] == 0"
         "s['results']['ledgers']['contact_loss'] == 0"
         "s['results']['ledgers']['max_energy_residual_relative'] < 0.01"
         "s['results']['energy_ledger']['balance'] == 'E(t) - E(0)'" "s['results']['energy_ledger']['max_drift'] < 2e-3")
# A small net settles; the static solve agrees with the end of the run within the tolerance the
# dynamics reach (the marble's remaining swing plus the penalty's penetration).
springs_app_test(NAME bonus2.small_net_static APP bonus2_marble
  ARGS --n 11 --marble-mass 0.3 --marble-radius 0.2 --drop-height 0.5 --drag 0.1 --t-end 8
  CHECKS "s['results']['settled']" "s['results']['static']['converged']" "s['results']['static']['agree']"
         "abs(s['results']['static']['border_reaction_y'] / s['results']['weight_free'] - 1) < 1e-6")
# An adaptive integrator takes --tol; its momentum ledger closes only to its own accuracy (the
# stages are not seen by the observer), so only the run and the option are checked here.
springs_app_test(NAME bonus2.tsit5_tol APP bonus2_marble ARGS --integrator tsit5 --tol 1e-5 --t-end 0.7 --no-static
  CHECKS "s['status'] == 'completed'" "s['parameters']['tol'] == 1e-5" "s['stability']['integrator'] == 'tsit5'"
         "not s['results']['ledgers']['exact_quadrature']")
springs_app_test(NAME bonus2.restitution_out_of_range APP bonus2_marble ARGS --restitution 1.5 EXPECT_CODE 2
  STDERR_REGEX "--restitution: value 1.5 is not allowed" NO_OUTPUT)
springs_app_test(NAME bonus2.marble_larger_than_net APP bonus2_marble ARGS --marble-radius 2 EXPECT_CODE 2
  STDERR_REGEX "must be smaller than the net" NO_OUTPUT)
springs_app_test(NAME bonus2.marble_below_spacing APP bonus2_marble ARGS --marble-radius 0.05 EXPECT_CODE 2
  STDERR_REGEX "below the spacing" NO_OUTPUT)
springs_app_test(NAME bonus2.net_too_small APP bonus2_marble ARGS --n 2 EXPECT_CODE 2
  STDERR_REGEX "--n: value 2 is not allowed" NO_OUTPUT)
springs_app_test(NAME bonus2.zero_mass APP bonus2_marble ARGS --marble-mass 0 EXPECT_CODE 2
  STDERR_REGEX "--marble-mass: value 0 is not allowed" NO_OUTPUT)
springs_app_test(NAME bonus2.dt_tunnelling_refused APP bonus2_marble ARGS --drop-height 20 --dt 0.002 EXPECT_CODE 2
  STDERR_REGEX "more than 10 % of the marble radius per step" NO_OUTPUT)
if(SPRINGS_HAVE_RENDER)
  # 0.2 s shown at half speed and 30 frames/s: frames at t = 0, 1/60, ..., 0.2 (13 of them).
  springs_app_test(NAME bonus2.frames APP bonus2_marble ARGS --t-end 0.2 --no-static --frames --size 320x180
    CHECKS "s['frames']['frames'] == 13" "s['frames']['worker_ms_per_frame'] > 0")
endif()

# ---- reliability: bad inputs, write failures, stale outputs, signals, runaway energy -----------
include(bad_inputs.cmake)
# Write failures (RLIMIT_FSIZE; SIGXFSZ is ignored, so the write fails with EFBIG): exit 1, the
# message names the file and the system's reason, no summary, and the CSV holds whole rows.
# A CSV of 100000 rows (about 10 MB) against a 20 kB limit fails in the middle of the run:
springs_app_test(NAME write.csv_fails APP ex1_random ARGS --steps 100000 FSIZE 20000 EXPECT_CODE 1
  STDERR_REGEX "cannot write .*ex1_positions.csv: File too large" NO_SUMMARY WHOLE_ROWS ex1_positions.csv)
# 2 steps make a CSV of about 300 bytes, but the summary (about 2.6 kB) crosses a 1.5 kB limit:
springs_app_test(NAME write.summary_fails APP ex1_random ARGS --steps 2 FSIZE 1500 EXPECT_CODE 1
  STDERR_REGEX "cannot write .*(schema|summary).json.tmp-[0-9]+: File too large" NO_SUMMARY WHOLE_ROWS ex1_positions.csv)
if(SPRINGS_HAVE_RENDER)
  # A 1280x720 frame is about 20 kB, the 20-step CSV about 3 kB: a 6 kB limit stops the first frame
  # written (either of the two encoder threads may report its frame first).
  springs_app_test(NAME write.frame_fails APP ex1_random ARGS --steps 20 --frames FSIZE 6000 EXPECT_CODE 1
    STDERR_REGEX "cannot write .*frame_[0-9]+.png: File too large" NO_SUMMARY)
endif()
# Stale outputs: a rerun into a folder clears the earlier run's summary, CSVs and frames first.
springs_app_test(NAME stale.ex1 APP ex1_random ARGS --steps 10 STALE CHECKS "s['status'] == 'completed'")
springs_app_test(NAME stale.failed_rerun APP ex2_spring ARGS --part a --dt 0.5 --force STALE EXPECT_CODE 3
  STDERR_REGEX "runaway energy|non-finite state" CHECKS "s['status'] == 'failed'")
# Runaway energy in a damped scene without NaN (the issue's example): exit 3, never "completed".
# Under the mirror rule every step is a full leap-frog step above the limit, and the energy runs
# away by t = 0.35 (--allow-drift: its books cross 5 % a few steps before the runaway guard
# sees it); the split-step rule (the default) takes the steps with contacts in shorter
# sub-steps and the same run stays bounded, but its energy books cross 5 % at t = 5.2, and the
# run stops there naming the step above the stability limit.
springs_app_test(NAME runaway.ex4_part_b_forced APP ex4_macro
  ARGS --part b --dt 0.006 --substeps 1 --force --circles 200 --contact mirror --allow-drift EXPECT_CODE 3
  STDERR_REGEX "runaway energy at step [0-9]+ .*above the estimated stability limit"
  CHECKS "s['status'] == 'failed'" "s['failed_part'] == 'b'")
springs_app_test(NAME runaway.ex4_part_b_forced_drift APP ex4_macro
  ARGS --part b --dt 0.006 --substeps 1 --force --circles 200 EXPECT_CODE 3
  STDERR_REGEX "energy drift \\(b\\): .*likely cause: dt = 0.006 is above the estimated stability limit 0.0052"
  CHECKS "s['status'] == 'energy drift'" "s['results']['b']['end'] == 'energy_drift'")
# The likely cause names the step against the limit, and only what the scene has: above the limit
# in a scene with springs (ex2) and in one without (ex1, whose drag 10 puts leap-frog's limit at
# 2 m/c = 0.2), and an integrator with no stable step (euler on an undamped spring).
springs_app_test(NAME runaway.ex2_above_limit APP ex2_spring ARGS --part a --dt 0.5 --force EXPECT_CODE 3
  STDERR_REGEX "runaway energy at step [1-9][0-9]* \\(t = [0-9.e+]+\\): total energy [^;]*; likely cause: dt = 0.5 is above the estimated stability limit 0.447214; use a smaller --dt \\(or --dt auto\\)\n"
  CHECKS "s['status'] == 'failed'")
springs_app_test(NAME runaway.ex1_above_limit APP ex1_random ARGS --dt 10 --drag 10 --force EXPECT_CODE 3
  STDERR_REGEX "runaway energy at step [1-9][0-9]* \\(t = [0-9.e+]+\\): total energy [^;]* done by the driving force; likely cause: dt = 10 is above the estimated stability limit 0.2; use a smaller --dt \\(or --dt auto\\)\n"
  CHECKS "s['status'] == 'failed'")
springs_app_test(NAME runaway.ex2_euler_unstable APP ex2_spring ARGS --part a --integrator euler --dt 0.1 --t-end 50 --force
  EXPECT_CODE 3
  STDERR_REGEX "runaway energy at step [1-9][0-9]* \\(t = [0-9.e+]+\\): total energy [^;]*; likely cause: the integrator is unstable at every dt for this scene \\(estimated stability limit 0\\): choose another --integrator\n"
  CHECKS "s['status'] == 'failed'")
# Signals: SIGTERM and SIGHUP end a run like Ctrl-C, with exit 128 + signal and a summary saying
# so; a second signal, a process-group signal (timeout) and a large gas too.
add_test(NAME app.signals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_signals.sh $<TARGET_FILE:ex1_random>
         $<TARGET_FILE:bonus3_gas> ${CMAKE_CURRENT_BINARY_DIR}/signals ${Python3_EXECUTABLE})
set_tests_properties(app.signals PROPERTIES TIMEOUT 300)

# Memory: every size-setting option is checked against the memory available before anything is
# allocated (memory.hpp), and the estimates match the measured peaks. Not in a sanitizer build,
# whose shadow memory and red zones change every figure.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME app.memory_estimates COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/memory_estimates.py
           $<TARGET_FILE_DIR:ex3_micro> ${CMAKE_CURRENT_BINARY_DIR}/memory)
  set_tests_properties(app.memory_estimates PROPERTIES TIMEOUT 300)
endif()

# The valid-input fuzzer: random option sets inside every app's documented ranges, each run
# briefly; no crash, sanitizer report, unsupported "completed" or missing summary. 2000 cases
# (about 2 minutes of two cores); 100 under the sanitizers, whose runs are about 5x slower.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(SPRINGS_VALID_INPUT_CASES 100 CACHE STRING "cases of the valid-input fuzzer (app.valid_inputs)")
else()
  set(SPRINGS_VALID_INPUT_CASES 2000 CACHE STRING "cases of the valid-input fuzzer (app.valid_inputs)")
endif()
add_test(NAME app.valid_inputs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/valid_inputs.py
         $<TARGET_FILE_DIR:ex3_micro> ${CMAKE_CURRENT_BINARY_DIR}/valid_inputs --cases ${SPRINGS_VALID_INPUT_CASES}
         --jobs 2 --timeout 300)
set_tests_properties(app.valid_inputs PROPERTIES TIMEOUT 2400 PROCESSORS 2 LABELS fuzz)

# ---- integrators: the adaptive pairs in the apps ----
# tsit5 on ex3: the slide is resolved (contacts on the output grid of dt = 0.002), the friction
# estimate stays in the range of the leap-frog runs above, and summary.json reports the steps.
springs_app_test(NAME ex3.tsit5 APP ex3_micro ARGS --v0 7 --integrator tsit5 --tol 1e-5
  CHECKS "s['results']['stability']['integrator'] == 'tsit5'" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu'] < 0.4" "s['results']['adaptive']['tolerance'] == 1e-5"
         "s['results']['adaptive']['accepted_steps'] > 0" "s['results']['adaptive']['contact_steps'] > 0"
         "s['results']['adaptive']['largest_step'] >= s['results']['adaptive']['smallest_step'] > 0")
# ex1's random force is not smooth in time: the adaptive pairs are not offered (exit 2, no output).
springs_app_test(NAME ex1.adaptive_refused APP ex1_random ARGS --integrator dopri5 --steps 10
  EXPECT_CODE 2 STDERR_REGEX "integrator" NO_OUTPUT)
springs_app_test(NAME ex3.bad_tol APP ex3_micro ARGS --tol 0 EXPECT_CODE 2 STDERR_REGEX "tol" NO_OUTPUT)
