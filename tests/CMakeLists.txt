find_package(Catch2 REQUIRED)
include(Catch)

# One test executable from every tests/test_*.cpp; each TEST_CASE is its own ctest test.
file(GLOB springs_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(springs_tests main.cpp ${springs_test_sources})
target_link_libraries(springs_tests PRIVATE springs::springs Catch2::Catch2)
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

# The examples of the docs, built against this build as installed (cmake --install).
if(SPRINGS_INSTALL)
  add_subdirectory(examples)
endif()

# The documentation's links, code samples, quick-start commands and words.
add_subdirectory(docs)
