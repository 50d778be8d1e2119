# The table of bad inputs, every app: each row runs the app, expects exit 2, a message on stderr
# that names the option (or the scenario file, line and key), the value and what is allowed,
# and that nothing at all was written (NO_OUTPUT). Included from CMakeLists.txt.

# springs_bad_input(<case> <app> <stderr regex> <args>...)
function(springs_bad_input name app regex)
  springs_app_test(NAME bad.${app}.${name} APP ${app} ARGS ${ARGN} EXPECT_CODE 2 STDERR_REGEX "${regex}" NO_OUTPUT)
endfunction()

# springs_bad_scenario(<case> <app> <stderr regex> <scenario text> [<more args>...])
# Writes the scenario file bad_<app>_<case>.toml into the build folder and runs the app on it.
function(springs_bad_scenario name app regex text)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/scenarios/bad_${app}_${name}.toml)
  file(WRITE ${file} "${text}")
  springs_bad_input(scenario_${name} ${app} "bad_${app}_${name}.toml line [0-9]+: ${regex}" --scenario ${file} ${ARGN})
endfunction()

set(ALL_APPS ex1_random ex2_spring ex3_micro ex4_macro)
set(POSITIVE "\\(allowed: \\(0, inf\\)\\)")
foreach(app ${ALL_APPS})
  # Numbers: the whole text, finite, in range; an empty string is not 0.
  springs_bad_input(empty_number ${app} "option --mass: value '' is not a number ${POSITIVE}" --mass <empty>)
  springs_bad_input(inf ${app} "option --mass: value inf is not allowed ${POSITIVE}" --mass inf)
  springs_bad_input(nan ${app} "option --mass: value nan is not allowed ${POSITIVE}" --mass nan)
  springs_bad_input(trailing_text ${app} "option --mass: value '1kg' is not a number" --mass 1kg)
  springs_bad_input(overflow ${app} "option --mass: value '1e999' is out of range" --mass 1e999)
  # Integers: refused, not wrapped or saturated.
  springs_bad_input(integer_fraction ${app} "option --sample-every: value '1.5' is not an integer" --sample-every 1.5)
  springs_bad_input(integer_overflow ${app} "option --sample-every: value '99999999999999999999' is out of range"
                    --sample-every 99999999999999999999)
  springs_bad_input(integer_range ${app} "option --sample-every: value 0 is not allowed \\(allowed: \\[1, 1e\\+09\\]\\)"
                    --sample-every 0)
  springs_bad_input(seed_negative ${app} "option --seed: value '-1' is not a non-negative integer .allowed: .0, 2.64.." --seed -1)
  springs_bad_input(seed_overflow ${app} "option --seed: value '18446744073709551616' is out of range" --seed 18446744073709551616)
  springs_bad_input(empty_dt ${app} "option --dt: value '' is not a number \\(allowed: .* or auto\\)" --dt <empty>)
  springs_bad_input(bad_frame_size ${app} "option --size: value '7x7' is not allowed \\(allowed: WxH" --size 7x7)
  springs_bad_input(empty_size ${app} "option --size: value '' is not allowed \\(allowed: a non-empty text\\)" --size <empty>)
  springs_bad_input(bad_choice ${app} "option --integrator: value 'magic' is not allowed \\(allowed: " --integrator magic)
  # Scenario files: the file, the line and the key in every message; the reason for unreadable files.
  springs_bad_input(scenario_directory ${app} "option --scenario: '.*' is a directory, not a file"
                    --scenario ${CMAKE_CURRENT_SOURCE_DIR})
  springs_bad_input(scenario_missing ${app} "option --scenario: cannot read '.*missing.toml': No such file or directory"
                    --scenario ${CMAKE_CURRENT_BINARY_DIR}/missing.toml)
  springs_bad_input(scenario_deep_header ${app} "regression_deep_dotted_header.toml line 1: a key with too many dotted parts"
                    --scenario ${PROJECT_SOURCE_DIR}/fuzz/corpus/scenario/regression_deep_dotted_header.toml)
  springs_bad_scenario(deep_array ${app} "arrays or tables nested too deep" "mass = [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n")
  springs_bad_scenario(wrong_type_overridden ${app} "key 'mass': value '.heavy.' \\(a string\\) is not a number ${POSITIVE}\n"
                       "mass = \"heavy\"\n" --mass 2)
  springs_bad_scenario(range ${app} "key 'mass': value -1 is not allowed ${POSITIVE}" "# a comment\nmass = -1\n")
  springs_bad_scenario(inf ${app} "key 'mass': value inf is not allowed" "mass = inf\n")
  springs_bad_scenario(unknown ${app} "key 'masss' is unknown \\(known keys: " "masss = 1\n")
  springs_bad_scenario(integer_type ${app} "key 'sample_every': value '2.5' is not an integer \\(allowed: \\[1, 1e\\+09\\]\\)\n"
                       "sample_every = 2.5\n")
  springs_bad_scenario(seed_negative ${app} "key 'seed': value '-3' is not a non-negative integer \\(allowed: .0, 2.64\\)\\)\n"
                       "seed = -3\n")
  springs_bad_scenario(size ${app} "key 'size': value '7x7' is not allowed" "size = \"7x7\"\n")
  springs_bad_scenario(empty_text ${app} "key 'size': value '' is not allowed" "size = \"\"\n")
  springs_bad_scenario(syntax ${app} "" "mass = = 1\n")
endforeach()

# The number rule (docs/apps.md, "Numbers"), the same for every kind of number: decimal only, the
# whole text, no blanks; the message names the option, the value and the allowed form.
set(ROWS "\\(allowed: \\[1, 1000\\]\\)\n")
springs_bad_input(hex_real ex3_micro "option --ks: value '0x10' is not a number ${POSITIVE}\n" --ks 0x10)
springs_bad_input(hex_integer ex3_micro "option --rows: value '0x10' is not an integer ${ROWS}" --rows 0x10)
springs_bad_input(blank_integer ex3_micro "option --rows: value '  5' is not an integer ${ROWS}" --rows "  5")
springs_bad_input(exponent_integer ex3_micro "option --rows: value '1e1' is not an integer ${ROWS}" --rows 1e1)
springs_bad_input(blank_real ex3_micro "option --ks: value ' 10' is not a number ${POSITIVE}\n" --ks " 10")
springs_bad_input(blank_size ex3_micro
                  "option --size: value ' 64x64' is not a size \\(allowed: WxH, each even and in \\[16, 7680\\]\\)\n"
                  --size " 64x64")
springs_bad_input(blank_list ex3_micro "option --sweep-v0: value ' 5' is not a number \\(allowed: at least 2 different" --sweep
                  --sweep-v0 "3, 5")
springs_bad_input(hex_seed ex1_random "option --seed: value '0x10' is not a non-negative integer \\(allowed: .0, 2.64\\)\\)\n"
                  --seed 0x10)
# Scenario values: a number is read from the text written in the file by the same rule; a value of
# another TOML type is refused with its type, in the command line's words.
springs_bad_scenario(string_for_integer ex3_micro "key 'rows': value '.4.' \\(a string\\) is not an integer ${ROWS}"
                     "rows = \"4\"\n")
springs_bad_scenario(float_for_integer ex3_micro "key 'rows': value '4.5' is not an integer ${ROWS}" "rows = 4.5\n")
springs_bad_scenario(array_for_integer ex3_micro "key 'rows': value '\\[4\\]' \\(an array\\) is not an integer ${ROWS}"
                     "rows = [4]\n")
springs_bad_scenario(table_for_integer ex3_micro "key 'rows': value '{n = 4}' \\(a table\\) is not an integer ${ROWS}"
                     "rows = {n = 4}\n")
springs_bad_scenario(bool_for_integer ex3_micro "key 'rows': value 'true' \\(a boolean\\) is not an integer ${ROWS}"
                     "rows = true\n")
springs_bad_scenario(date_for_integer ex3_micro "key 'rows': value '2024-01-01' \\(a date\\) is not an integer ${ROWS}"
                     "rows = 2024-01-01\n")
springs_bad_scenario(hex_integer ex3_micro "key 'rows': value '0x10' is not an integer ${ROWS}" "rows = 0x10\n")
springs_bad_scenario(hex_real ex3_micro "key 'ks': value '0x10' is not a number ${POSITIVE}\n" "ks = 0x10\n")
springs_bad_scenario(string_for_real ex3_micro "key 'ks': value '.150.' \\(a string\\) is not a number ${POSITIVE}\n"
                     "ks = \"150\"\n")
springs_bad_scenario(blank_size ex3_micro "key 'size': value ' 64x64' is not a size" "size = \" 64x64\"\n")

# Too few steps to answer the question, or so many they overflow.
springs_bad_input(one_step ex1_random "option --steps: value 1 is not allowed \\(allowed: \\[2, 1e\\+09\\]\\)" --steps 1)
springs_bad_input(one_step ex2_spring "--t-end = 0.001 at dt = 0.001 is 1 steps \\(allowed: 2 to 1e\\+12 steps\\)" --part a --t-end 0.001)
springs_bad_input(too_many_steps ex2_spring "part c's duration with --decay-dts = .* is .* steps" --part c --decay-dts 1e-300)
springs_bad_input(one_step ex3_micro "--t-end = 0.002 at dt = 0.002 is 1 steps" --t-end 0.002)
springs_bad_input(one_step ex4_macro "--t-end = 0.01 at dt = 0.01 is 1 steps" --part a --t-end 0.01)
# Lists: no repeats, no empty items.
springs_bad_input(repeated_dt ex2_spring "option --decay-dts: value '0.01' is repeated in '0.001,0.01,0.01'" --decay-dts 0.001,0.01,0.01)
springs_bad_input(empty_item ex2_spring "option --decay-dts: value '' is not a number" --decay-dts 0.001,,0.01)
springs_bad_input(repeated_speed ex3_micro "option --sweep-v0: value '3' is repeated in '3,5,3'" --sweep --sweep-v0 3,5,3)
springs_bad_scenario(sweep_list ex3_micro "key 'sweep_v0': value '3' is repeated" "sweep_v0 = \"3,3\"\n" --sweep)
# Extreme but finite values: refused by the stability check, not run into an overflow.
springs_bad_input(extreme_ks ex2_spring "part a: the parameters are too extreme to simulate" --part a --ks 1e308)
springs_bad_input(extreme_mass ex2_spring "the stability estimate overflows" --part a --mass 1e-300 --dt auto)
springs_bad_input(extreme_speed ex1_random "the parameters are too extreme to simulate.*E_k = inf" --v-ini 1e200)
springs_bad_input(extreme_mass ex3_micro "the sliding object: the stability estimate underflows: the parameters .* are too extreme to simulate" --mass 1e-300)
springs_bad_input(extreme_kd ex4_macro "the scene.s stiffest mode is not finite .*too extreme to simulate" --part a --kd 1e308)
springs_bad_input(extreme_ks ex4_macro "the sliding object: the parameters are too extreme" --part a --ks 1e308 --force)
