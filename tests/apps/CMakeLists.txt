find_package(Python3 REQUIRED COMPONENTS Interpreter)

# springs_app_test(NAME <test> APP <target> [ARGS <arg>...] [EXPECT_CODE <n>] [STDERR_REGEX <re>]
#                  [CHECKS <python expression>...] [NO_OUTPUT])
# Runs the app with --out <fresh folder>, checks its exit code (default 0), optionally that stderr
# matches a regex, that every CHECKS expression holds for s = summary.json, or (NO_OUTPUT) that
# the app wrote nothing at all.
function(springs_app_test)
  cmake_parse_arguments(T "NO_OUTPUT" "NAME;APP;EXPECT_CODE;STDERR_REGEX" "ARGS;CHECKS" ${ARGN})
  if(NOT DEFINED T_EXPECT_CODE)
    set(T_EXPECT_CODE 0)
  endif()
  string(REPLACE ";" "|" args "${T_ARGS}")
  string(REPLACE ";" "|" checks "${T_CHECKS}")
  add_test(NAME app.${T_NAME}
    COMMAND ${CMAKE_COMMAND}
      "-DAPP=$<TARGET_FILE:${T_APP}>" "-DARGS=${args}" "-DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}"
      "-DEXPECT_CODE=${T_EXPECT_CODE}" "-DSTDERR_REGEX=${T_STDERR_REGEX}" "-DCHECKS=${checks}"
      "-DNO_OUTPUT=${T_NO_OUTPUT}" "-DPYTHON=${Python3_EXECUTABLE}"
      "-DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_app_test.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

set(S ${PROJECT_SOURCE_DIR}/scenarios)

# ---- ex1 ------------------------------------------------------------------------------------------
# The measured velocity variance against the stationary Ornstein-Uhlenbeck value: the second half
# of the run spans 7.5 velocity correlation times m/c = 10 for 3 particles x 2 components, about 45
# independent samples, so the estimate scatters by sqrt(2/45) = 21 %; allow 50 % (2.4 sigma).
# The normal reading drifts at mean force / drag = 0.25/0.1 = 2.5; over the second half of 3000
# steps (15 correlation times, 45 samples) its mean scatters by sqrt(0.126/45) = 0.053, with
# Var(v) = 0.126 from the same formula for sigma = 0.5: allow 0.25 (5 sigma).
springs_app_test(NAME ex1.default APP ex1_random
  CHECKS "s['status'] == 'completed'" "s['steps_taken'] == 1500" "s['parameters']['seed'] == '1'"
         "abs(s['results']['velocity_variance_second_half'] / s['results']['velocity_variance_stationary'] - 1) < 0.5")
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
springs_app_test(NAME ex2.part_a APP ex2_spring ARGS --part a --t-end 3
  CHECKS "abs(s['results']['a']['period_numeric'] / s['results']['a']['period_analytic'] - 1) < 1e-4"
         "abs(s['results']['a']['length_min'] - 0.2) < 1e-4")
springs_app_test(NAME ex2.part_b APP ex2_spring ARGS --part b --t-end 3 --sweep-periods 5
  CHECKS "s['results']['b']['energy_variation_per_oscillation'] < 1e-4"
         "0.035 < s['results']['b']['largest_dt_under_tolerance']['leapfrog']['largest_dt'] < 0.055"
         "1e-4 < s['results']['b']['largest_dt_under_tolerance']['euler']['largest_dt'] < 2e-3")
springs_app_test(NAME ex2.part_c APP ex2_spring ARGS --scenario ${S}/ex2c_damped.toml --decay-dts 0.001,0.01
  CHECKS "abs(s['results']['c']['by_dt'][0]['relative_error']) < 2e-3"
         "abs(s['results']['c']['by_dt'][1]['relative_error']) < 2e-2"
         "abs(s['results']['c']['decay_time_analytic'] - 4.605170186) < 1e-8")
springs_app_test(NAME ex2.part_d APP ex2_spring ARGS --scenario ${S}/ex2d_rotating.toml
  CHECKS "abs(s['results']['d']['angular_momentum_initial'] - 9) < 1e-9"
         "abs(s['results']['d']['equilibrium_length_numeric'] - s['results']['d']['equilibrium_length_analytic']) < 1e-3"
         "abs(s['results']['d']['turning_points_numeric'][1] - s['results']['d']['turning_points_analytic'][1]) < 1e-3")
springs_app_test(NAME ex2.bad_part APP ex2_spring ARGS --part e EXPECT_CODE 2
  STDERR_REGEX "option --part: value 'e' is not allowed" NO_OUTPUT)
springs_app_test(NAME ex2.bad_scenario_key APP ex2_spring ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_key.toml
  EXPECT_CODE 2 STDERR_REGEX "bad_key.toml line 3: key 'spring_constant' is unknown" NO_OUTPUT)
springs_app_test(NAME ex2.bad_scenario_type APP ex2_spring ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_type.toml
  EXPECT_CODE 2 STDERR_REGEX "bad_type.toml line 2: key 'dt' must be a number" NO_OUTPUT)
springs_app_test(NAME ex2.bad_scenario_range APP ex2_spring ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_range.toml
  EXPECT_CODE 2 STDERR_REGEX "bad_range.toml line 2: key 'ks': value -3 is not allowed .allowed: .0, inf..\n" NO_OUTPUT)
springs_app_test(NAME ex2.unstable_dt_refused APP ex2_spring ARGS --part a --dt 0.5 EXPECT_CODE 2
  STDERR_REGEX "--dt 0.5 is not below the stability limit 0.447214 of leapfrog.*--force to run anyway" NO_OUTPUT)
springs_app_test(NAME ex2.euler_refused APP ex2_spring ARGS --part a --integrator euler EXPECT_CODE 2
  STDERR_REGEX "--dt 0.001 is not below the stability limit 0 of euler" NO_OUTPUT)
springs_app_test(NAME ex2.dt_auto_rk4 APP ex2_spring ARGS --part a --t-end 3 --dt auto --integrator rk4
  CHECKS "s['parameter_sources']['dt'] == 'auto'" "abs(s['parameters']['dt'] - 0.5 * 2 * 2 ** 0.5 / 20 ** 0.5) < 1e-6"
         "abs(s['stability']['dt_limit'] - 2 * 2 ** 0.5 / 20 ** 0.5) < 1e-6" "s['status'] == 'completed'")
springs_app_test(NAME ex2.blow_up_reported APP ex2_spring ARGS --part a --dt 0.5 --force EXPECT_CODE 3
  STDERR_REGEX "runaway energy at step [1-9][0-9]* .t = [0-9.e+-]+.: total energy .*above the estimated stability limit 0.447"
  CHECKS "s['status'] == 'failed'" "s['failed_at_step'] > 0")

# ---- ex3 ------------------------------------------------------------------------------------------
springs_app_test(NAME ex3.default_v7 APP ex3_micro ARGS --v0 7
  CHECKS "s['status'] == 'stopped'" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu'] < 0.4" "s['results']['friction']['mu_error'] > 0"
         "abs(s['results']['mu_from_impulse'] - s['results']['friction']['mu']) < 0.05"
         "s['results']['energy']['max_total_drift_relative_to_initial_kinetic'] < 2e-3"
         "s['results']['wall_seconds'] < 1.0" "s['parameters']['v0'] == 7")
springs_app_test(NAME ex3.scenario_v3 APP ex3_micro ARGS --scenario ${S}/ex3_v3.toml
  CHECKS "s['parameter_sources']['v0'] == 'scenario'" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu'] < 0.4")
springs_app_test(NAME ex3.long_surface_trusted APP ex3_micro ARGS --v0 3 --circles 200
  CHECKS "s['results']['end'] == 'stopped'" "s['results']['friction']['trusted']"
         "s['results']['friction']['r_squared'] > 0.95")
springs_app_test(NAME ex3.short_run_flagged APP ex3_micro ARGS --t-end 0.2
  CHECKS "s['results']['end'] == 't_end'" "not s['results']['friction']['trusted']")
springs_app_test(NAME ex3.sweep APP ex3_micro ARGS --sweep --surfaces 5
  CHECKS "len(s['results']['by_v0']) == 3" "s['results']['by_v0'][2]['runs'] == 5"
         "s['results']['failed_runs'] == 0"
         "s['results']['velocity_dependence']['ci95'][0] < s['results']['velocity_dependence']['slope_dmu_dv0'] < s['results']['velocity_dependence']['ci95'][1]")
springs_app_test(NAME ex3.rk4 APP ex3_micro ARGS --v0 7 --integrator rk4
  CHECKS "s['results']['stability']['integrator'] == 'rk4'" "s['results']['end'] == 'left_surface'"
         "0.05 < s['results']['friction']['mu'] < 0.4")
springs_app_test(NAME ex3.bad_sweep_list APP ex3_micro ARGS --sweep --sweep-v0 3,x EXPECT_CODE 2
  STDERR_REGEX "option --sweep-v0: value 'x' is not allowed" NO_OUTPUT)

# ---- ex4 ------------------------------------------------------------------------------------------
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
springs_app_test(NAME ex4.part_b_backward_euler_large_dt APP ex4_macro ARGS --part b --integrator backward-euler --dt 0.05 --substeps 1
  CHECKS "s['results']['b']['stability']['integrator'] == 'backward-euler'" "s['results']['b']['stability']['substeps'] == 1"
         "s['results']['b']['stability']['dt_limit'] is None" "s['results']['b']['end'] == 'left_surface'")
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
    CHECKS "s['results']['d']['frames']['frames'] == 31" "s['results']['d']['frames']['encode_ms_per_frame'] > 0")
  springs_app_test(NAME frames.ex1 APP ex1_random ARGS --steps 30 --frames --size 160x90
    CHECKS "s['frames']['frames'] == 10")
  springs_app_test(NAME frames.ex3 APP ex3_micro ARGS --v0 7 --t-end 0.2 --frames --size 320x180
    CHECKS "s['results']['frames']['frames'] >= 24")
else()
  springs_app_test(NAME frames.unavailable APP ex2_spring ARGS --part a --frames EXPECT_CODE 2
    STDERR_REGEX "this build has no rendering" NO_OUTPUT)
endif()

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
