# Benchmark programs. render_benchmark needs the optional rendering (SPRINGS_HAVE_RENDER).
if(SPRINGS_HAVE_RENDER)
  add_executable(render_benchmark render_benchmark.cpp)
  target_link_libraries(render_benchmark PRIVATE springs::render)
  target_compile_options(render_benchmark PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
  if(SPRINGS_BUILD_TESTS)
    add_test(NAME benchmark.render_smoke
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:render_benchmark>
        "-DARGS=${CMAKE_CURRENT_BINARY_DIR}/render_smoke_frames|1|4"
        -DCSV=${CMAKE_CURRENT_BINARY_DIR}/render_smoke.csv
        "-DHEADER=frames,width,height,supersample,draw_every_frame_ms_per_frame,draw_band_ms_per_frame"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmark_smoke.cmake)
  endif()
endif()

# SPRINGS_NATIVE compiles the throughput and work-precision benchmarks for this machine's
# instruction set (-march=native); the library itself never forces it on users.
option(SPRINGS_NATIVE "Compile the benchmarks with -march=native" OFF)

# With SPRINGS_NATIVE the spring kernel's tests are compiled for this machine as well, so that
# the pack it then selects (four lanes with AVX2 + FMA) is tested against the plain Eq. 5 loop
# and bit for bit against its portable twin, and the fused step against the separate passes
# (-ffp-contract=off: the compiler keeps the portable products and sums as separate roundings).
if(SPRINGS_NATIVE AND SPRINGS_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  include(Catch)
  add_executable(springs_native_kernel_tests ${PROJECT_SOURCE_DIR}/tests/forces/test_spring_kernel.cpp
                 ${PROJECT_SOURCE_DIR}/tests/integrators/test_fused_step.cpp)
  target_link_libraries(springs_native_kernel_tests PRIVATE springs::springs springs_test_main)  # tests/CMakeLists.txt
  target_compile_options(springs_native_kernel_tests PRIVATE -march=native -ffp-contract=off -Wall -Wextra)
  catch_discover_tests(springs_native_kernel_tests TEST_PREFIX "native.")
endif()

add_executable(throughput throughput.cpp)
target_link_libraries(throughput PRIVATE springs::springs)
target_compile_options(throughput PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
                       $<$<BOOL:${SPRINGS_NATIVE}>:-march=native>)

# Smoke tests (only when the tests are built): a tiny run, then the CSV header. Never timings.
if(SPRINGS_BUILD_TESTS)
  add_test(NAME benchmark.throughput_smoke
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:throughput> "-DARGS=--max-side|32|--seconds|0.02"
      -DCSV=${CMAKE_CURRENT_BINARY_DIR}/throughput_smoke.csv
      "-DHEADER=dim,lattice,particles,springs,threads,kernel,ns_per_call_best"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmark_smoke.cmake)
endif()

# The marble in a 101 x 101 net (bonus exercise 2): time per step and the share spent in contact.
add_executable(marble_net marble_net.cpp)
target_link_libraries(marble_net PRIVATE springs::springs)
target_compile_options(marble_net PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
                       $<$<BOOL:${SPRINGS_NATIVE}>:-march=native>)
if(SPRINGS_BUILD_TESTS)
  add_test(NAME benchmark.marble_net_smoke
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:marble_net> "-DARGS=--n|21|--t-end|0.02|--repeats|1"
      -DCSV=${CMAKE_CURRENT_BINARY_DIR}/marble_net_smoke.csv
      "-DHEADER=n,particles,springs,steps,dt,repeat,wall_s,cpu_s,us_per_step"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmark_smoke.cmake)
endif()

# The work-precision benchmark compares against Boost.Odeint (header-only, Debian libboost-dev).
find_package(Boost 1.65 QUIET)
if(Boost_FOUND)
  add_executable(work_precision work_precision.cpp)
  target_link_libraries(work_precision PRIVATE springs::springs Boost::boost)
  target_compile_options(work_precision PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
                         $<$<BOOL:${SPRINGS_NATIVE}>:-march=native>)
  if(SPRINGS_BUILD_TESTS)
    add_test(NAME benchmark.work_precision_smoke
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:work_precision> -DARGS=--quick
        -DCSV=${CMAKE_CURRENT_BINARY_DIR}/work_precision_smoke.csv
        "-DHEADER=study,problem,method,library,dt,tolerance,steps,force_evaluations,error,energy_error"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmark_smoke.cmake)
  endif()
else()
  message(STATUS "Boost (libboost-dev) not found: work_precision is not built")
endif()

# The event-driven hard-sphere gas (bonus exercise 3): events per second against N and density.
add_executable(gas_events gas_events.cpp)
target_link_libraries(gas_events PRIVATE springs::springs)
target_compile_options(gas_events PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
                       $<$<BOOL:${SPRINGS_NATIVE}>:-march=native>)
if(SPRINGS_BUILD_TESTS)
  add_test(NAME benchmark.gas_events_smoke
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:gas_events> "-DARGS=--max-particles|1000|--events|20000"
      -DCSV=${CMAKE_CURRENT_BINARY_DIR}/gas_events_smoke.csv
      "-DHEADER=particles,packing_fraction,events,collisions"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmark_smoke.cmake)
endif()

# The contact rules (colliders/contact_rule.hpp): one contact's energy against dt, the long
# exercise 3 slide, the friction sweep and the marble drop under each rule (docs/contacts.md).
add_executable(contact_study contact_study.cpp)
target_link_libraries(contact_study PRIVATE springs::springs)
target_compile_options(contact_study PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
                       $<$<BOOL:${SPRINGS_NATIVE}>:-march=native>)
if(SPRINGS_BUILD_TESTS)
  add_test(NAME benchmark.contact_study_smoke
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:contact_study>
      "-DARGS=--study|one-contact|--quick"
      -DCSV=${CMAKE_CURRENT_BINARY_DIR}/contact_one_contact.csv
      "-DHEADER=scene,rule,dt [time],phases,max |dE| [energy],mean dE [energy],max |dE~| [energy],order |dE|,order |dE~|,contacts"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmark_smoke.cmake)
endif()
