# Fuzz targets for the scenario loader and the option parser (apps/common/parameters.hpp).
#  - With the tests (and SPRINGS_FUZZ_REPLAYS, on): <target>_replay, the target linked with
#    replay_main.cpp, runs the committed corpus (fuzz/corpus/<name>/) as a ctest regression test.
#    .ci/run turns it off in the sanitizer build, whose corpus the libFuzzer run replays anyway.
#  - With SPRINGS_BUILD_FUZZERS=ON and clang: <target>, a libFuzzer binary
#    (-fsanitize=fuzzer,address,undefined) that .ci/run runs for a bounded time.
file(GLOB springs_fuzz_corpus_scenario CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario/*)
file(GLOB springs_fuzz_corpus_options CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/options/*)

foreach(target fuzz_scenario fuzz_options)
  string(REPLACE "fuzz_" "" corpus ${target})
  if(SPRINGS_BUILD_TESTS AND SPRINGS_FUZZ_REPLAYS)
    add_executable(${target}_replay ${target}.cpp replay_main.cpp)
    target_link_libraries(${target}_replay PRIVATE springs_app_support)
    target_compile_options(${target}_replay PRIVATE -Wall -Wextra)
    add_test(NAME fuzz.${corpus}_corpus COMMAND ${target}_replay ${springs_fuzz_corpus_${corpus}})
  endif()
  if(SPRINGS_BUILD_FUZZERS)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE springs_app_support)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()
