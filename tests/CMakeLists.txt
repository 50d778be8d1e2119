find_package(Catch2 REQUIRED)
include(Catch)

# One test executable from every tests/<folder>/test_*.cpp; each TEST_CASE is its own ctest test.
# The folders mirror the library's: tests/<folder>/ tests include/springs/<folder>/, and
# tests/core/ the top-level headers (particle_system.hpp, spring_list.hpp, simulation.hpp,
# stability.hpp, diagnostics.hpp, random.hpp, version.hpp), which have no folder of their own;
# a folder rather than the top of tests/, so that the top holds only the harness (main.cpp,
# support/) and the other suites (apps/, render/, tools/, consumer/). A test file stays whole
# where its cases share a helper (the sphere floor's brute-force look-up, the small net): it then
# lives with the highest layer it uses.
set(springs_test_folders analysis colliders core event_driven experiments forces integrators io scenes)
set(springs_test_sources)
foreach(folder ${springs_test_folders})
  file(GLOB folder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  list(APPEND springs_test_sources ${folder_sources})
endforeach()
# A test file at the top of tests/ or in a folder not listed would never be built: refuse it.
file(GLOB springs_stray_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(springs_stray_tests)
  message(FATAL_ERROR "tests/: ${springs_stray_tests} is outside the test folders "
                      "(${springs_test_folders}); move it into the folder of what it tests")
endif()
# The Catch2 runner (main.cpp, Catch2's whole implementation), compiled once for every test
# executable of the suite.
add_library(springs_test_main OBJECT main.cpp)
target_link_libraries(springs_test_main PUBLIC Catch2::Catch2)
add_executable(springs_tests ${springs_test_sources})
# Compiled in batches of test files (a unity build): the files of a batch share one parse of Eigen
# and Catch2 and one instantiation of the experiments and integrators they have in common, which
# is most of a test file's compile time. A file's helpers live in its own named namespace where
# another file has one of the same name.
set_target_properties(springs_tests PROPERTIES UNITY_BUILD ${SPRINGS_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 6)
target_include_directories(springs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # "support/..."
target_link_libraries(springs_tests PRIVATE springs::springs springs_test_main)
target_compile_options(springs_tests PRIVATE -Wall -Wextra)
target_compile_definitions(springs_tests PRIVATE SPRINGS_PROJECT_VERSION="${PROJECT_VERSION}")
catch_discover_tests(springs_tests)

# Every public header compiles on its own.
if(SPRINGS_CHECK_HEADERS)
  file(GLOB_RECURSE springs_public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include
       CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/springs/*.hpp)
  set(springs_header_checks)
  foreach(header ${springs_public_headers})
    if(header MATCHES "^springs/render/" AND NOT SPRINGS_HAVE_RENDER)
      continue()
    endif()
    string(MAKE_C_IDENTIFIER ${header} id)
    set(source ${CMAKE_CURRENT_BINARY_DIR}/header_checks/${id}.cpp)
    file(CONFIGURE OUTPUT ${source} CONTENT "#include <${header}>\n")
    list(APPEND springs_header_checks ${source})
  endforeach()
  add_library(springs_header_checks OBJECT ${springs_header_checks})
  target_link_libraries(springs_header_checks PRIVATE springs::springs)
  if(SPRINGS_HAVE_RENDER)
    target_link_libraries(springs_header_checks PRIVATE springs::render)
  endif()
  add_dependencies(springs_tests springs_header_checks)
endif()

if(SPRINGS_HAVE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

# App-level tests: run each app on a short scenario and check its summary.json.
if(SPRINGS_BUILD_APPS)
  add_subdirectory(apps)
  add_subdirectory(tools)
endif()

# The installed package works from a separate project through find_package(springs).
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
# Label package: it builds a separate project with the compiler's own flags (ctest -LE package
# leaves it out where this build's flags are the point, as under the sanitizers).
set_tests_properties(package.find_package_consumer PROPERTIES LABELS package)

# The examples of the docs, built against this build as installed (cmake --install).
if(SPRINGS_INSTALL)
  add_subdirectory(examples)
endif()

# The documentation's links, code samples, quick-start commands and words.
add_subdirectory(docs)
