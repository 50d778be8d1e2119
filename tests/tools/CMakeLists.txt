find_package(Python3 REQUIRED COMPONENTS Interpreter)

# tools/plot.py end to end on short runs of the apps; exits 77 (skipped) when /usr/bin/python3
# has no matplotlib or numpy. Label tools: the plots are the same in every build.
get_filename_component(springs_plot_py ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/plot.py ABSOLUTE)
add_test(NAME tools.plot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.sh ${springs_plot_py}
                 $<TARGET_FILE:ex1_random> $<TARGET_FILE:ex2_spring> $<TARGET_FILE:ex3_micro>
                 $<TARGET_FILE:ex4_macro> ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
set_tests_properties(tools.plot PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 300)

# ---- bonus1_slide3d: a single run and a small sweep through plot.py ----
# (3 floors per speed leave mu untrusted: the sweep exits 3 with its files whole.)
add_test(NAME tools.plot_bonus1
         COMMAND sh -c "/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null || exit 77; set -e; \
rm -rf \"$2\"; \"$1\" --out \"$2/run\" >/dev/null; { \"$1\" --sweep --surfaces 3 --out \"$2/sweep\" >/dev/null || test $? -eq 3; }; \
/usr/bin/python3 \"$0\" \"$2/run\"; /usr/bin/python3 \"$0\" \"$2/sweep\"; \
test -s \"$2/run/plots/bonus1_vx_cm.png\"; test -s \"$2/sweep/plots/bonus1_mu_sweep.png\""
                 ${springs_plot_py} $<TARGET_FILE:bonus1_slide3d> ${CMAKE_CURRENT_BINARY_DIR}/plot_bonus1)
set_tests_properties(tools.plot_bonus1 PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 120)

# ---- bonus2_marble: a short drop on a small net through plot.py ----
add_test(NAME tools.plot_bonus2
         COMMAND sh -c "/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null || exit 77; set -e; \
rm -rf \"$2\"; \"$1\" --n 11 --marble-mass 0.3 --marble-radius 0.2 --drop-height 0.5 --t-end 1.5 --out \"$2\" >/dev/null; \
/usr/bin/python3 \"$0\" \"$2\"; for f in height energy momentum; do test -s \"$2/plots/bonus2_$f.png\"; done"
                 ${springs_plot_py} $<TARGET_FILE:bonus2_marble> ${CMAKE_CURRENT_BINARY_DIR}/plot_bonus2)
set_tests_properties(tools.plot_bonus2 PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 120)

# ---- bonus3_gas: both parts and a two-speed sweep through plot.py ----
add_test(NAME tools.plot_bonus3
         COMMAND sh -c "/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null || exit 77; set -e; \
rm -rf \"$2\"; \"$1\" --target-error 0.05 --sweep-speeds 10,100 --out \"$2\" >/dev/null; /usr/bin/python3 \"$0\" \"$2\"; \
for f in a_kinetic_energy a_pressure b_temperature b_sweep; do test -s \"$2/plots/bonus3_$f.png\"; done"
                 ${springs_plot_py} $<TARGET_FILE:bonus3_gas> ${CMAKE_CURRENT_BINARY_DIR}/plot_bonus3)
set_tests_properties(tools.plot_bonus3 PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 120)

# ---- tools/compare_runs.py: two runs of the same build give the same bytes ----
# Every app's default run (and the sweeps) twice, every CSV and every summary value compared:
# the runs are reproducible, and the tool that checks a change against the outputs before it works.
# Not in a sanitizer build: there the full default runs take longer than the timeout, and the same
# code runs reproducibly in the optimised build; the sanitizers see the apps in the app tests.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  get_filename_component(springs_compare_runs_py ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/compare_runs.py ABSOLUTE)
  add_test(NAME tools.compare_runs_reproducible
           COMMAND ${Python3_EXECUTABLE} ${springs_compare_runs_py} ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/compare_runs)
  set_tests_properties(tools.compare_runs_reproducible PROPERTIES TIMEOUT 300)
endif()

# ---- docs/apps.md: its tables of outputs are those the apps' schemas give today ----
get_filename_component(springs_output_docs_py ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/output_docs.py ABSOLUTE)
add_test(NAME docs.outputs_current COMMAND ${Python3_EXECUTABLE} ${springs_output_docs_py} ${CMAKE_BINARY_DIR} --check)
set_tests_properties(docs.outputs_current PROPERTIES TIMEOUT 300 LABELS docs)

# ---- docs/answers.md: every number is what its command gives today; an edited number fails ----
get_filename_component(springs_answers_py ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/answers.py ABSOLUTE)
add_test(NAME docs.answers_current COMMAND ${Python3_EXECUTABLE} ${springs_answers_py} ${CMAKE_BINARY_DIR} --check)
add_test(NAME docs.answers_edited_fails
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/answers_edited.py ${springs_answers_py}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/answers_edited.md)
set_tests_properties(docs.answers_current docs.answers_edited_fails PROPERTIES TIMEOUT 300 LABELS docs)
