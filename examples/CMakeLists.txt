# The examples of the documentation, built against an installed springs:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<the prefix springs is installed in>
#   cmake --build build-examples && build-examples/net_on_spheres
# Each checks a physical law and exits 1 when it fails; ctest builds and runs them all against a
# fresh install (tests/examples), so they keep compiling.
cmake_minimum_required(VERSION 3.16)
project(springs_examples LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(springs 0.1 CONFIG REQUIRED)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${sources})
  get_filename_component(example ${source} NAME_WE)
  add_executable(${example} ${source})
  target_link_libraries(${example} PRIVATE springs::springs)
  target_compile_options(${example} PRIVATE -Wall -Wextra)
endforeach()
