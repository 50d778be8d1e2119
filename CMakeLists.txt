cmake_minimum_required(VERSION 3.16)
project(springs VERSION 0.1.0 DESCRIPTION "Particle-spring systems: header-only library, apps, offscreen rendering"
        LANGUAGES CXX)

# Options are on by default only when springs is the top-level project (as nlohmann/json does).
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(SPRINGS_TOP_LEVEL ON)
else()
  set(SPRINGS_TOP_LEVEL OFF)
endif()
option(SPRINGS_BUILD_APPS "Build the exercise apps (needs CLI11 and toml++)" ${SPRINGS_TOP_LEVEL})
option(SPRINGS_BUILD_TESTS "Build the Catch2 tests and register them with ctest" ${SPRINGS_TOP_LEVEL})
option(SPRINGS_BUILD_BENCHMARKS "Build the benchmark programs" ${SPRINGS_TOP_LEVEL})
set(SPRINGS_RENDER "AUTO" CACHE STRING "Offscreen rendering through OSMesa + libpng: AUTO, ON or OFF")
set_property(CACHE SPRINGS_RENDER PROPERTY STRINGS AUTO ON OFF)
option(SPRINGS_INSTALL "Generate the install target" ${SPRINGS_TOP_LEVEL})
option(SPRINGS_CHECK_HEADERS "With the tests, compile every public header on its own" ON)
option(SPRINGS_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang; see .ci/run)" OFF)
option(SPRINGS_FUZZ_REPLAYS "With the tests, replay the committed fuzz corpus as ctest tests" ON)
option(SPRINGS_UNITY_TESTS "Compile the test files in batches (a unity build: much faster, same tests)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # std::thread, for the spring force's optional thread pool

# ---- the library: header-only, Eigen only ----------------------------------------------------
add_library(springs INTERFACE)
add_library(springs::springs ALIAS springs)
target_compile_features(springs INTERFACE cxx_std_17)
target_include_directories(springs INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(springs INTERFACE Eigen3::Eigen Threads::Threads)

# ---- optional rendering -----------------------------------------------------------------------
include(cmake/SpringsRender.cmake OPTIONAL)

# Apps land directly in the build folder, so a user runs ./ex2_spring from there.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(SPRINGS_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SPRINGS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPRINGS_BUILD_APPS AND (SPRINGS_BUILD_TESTS OR SPRINGS_BUILD_FUZZERS))
  add_subdirectory(fuzz)
endif()
if(SPRINGS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()

# ---- install / export so that find_package(springs CONFIG) works ------------------------------
if(SPRINGS_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS springs EXPORT springsTargets)
  install(DIRECTORY include/springs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT springsTargets NAMESPACE springs::
          DESTINATION ${CMAKE_INSTALL_DATADIR}/springs/cmake)
  configure_package_config_file(cmake/springsConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/springsConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/springs/cmake)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/springsConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/springsConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/springsConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/springs/cmake)
endif()
