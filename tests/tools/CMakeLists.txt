# tools/plot.py end to end on short runs of the apps; exits 77 (skipped) when /usr/bin/python3
# has no matplotlib or numpy.
get_filename_component(springs_plot_py ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/plot.py ABSOLUTE)
add_test(NAME tools.plot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.sh ${springs_plot_py}
                 $<TARGET_FILE:ex1_random> $<TARGET_FILE:ex2_spring> $<TARGET_FILE:ex3_micro>
                 $<TARGET_FILE:ex4_macro> ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
set_tests_properties(tools.plot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
