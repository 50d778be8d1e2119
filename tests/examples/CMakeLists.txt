# The examples of the docs (examples/), built and run against this build as installed: one setup
# test installs it and builds them; each example is then its own test and fails when the physical
# law it checks does not hold.
set(springs_examples_work ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME examples.install_and_build
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${springs_examples_work}
    -DGENERATOR=${CMAKE_GENERATOR} -DVERSION=${PROJECT_VERSION} -DAPPS=${SPRINGS_BUILD_APPS}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build.cmake)
set_tests_properties(examples.install_and_build PROPERTIES FIXTURES_SETUP springs_examples TIMEOUT 1200 LABELS package)

file(GLOB springs_example_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.cpp)
foreach(source ${springs_example_sources})
  get_filename_component(example ${source} NAME_WE)
  # run from its build folder through cmake -E chdir: the file exists only once the setup test has run
  add_test(NAME examples.${example} COMMAND ${CMAKE_COMMAND} -E chdir ${springs_examples_work}/build ./${example})
  set_tests_properties(examples.${example} PROPERTIES FIXTURES_REQUIRED springs_examples TIMEOUT 300 LABELS package)
endforeach()
