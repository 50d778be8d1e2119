# Rendering tests; added by tests/CMakeLists.txt only when SPRINGS_HAVE_RENDER is ON.
find_package(Catch2 REQUIRED)
include(Catch)

add_executable(test_render main.cpp test_render.cpp)
target_link_libraries(test_render PRIVATE springs::render Catch2::Catch2)
target_compile_options(test_render PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
catch_discover_tests(test_render)

# tools/make_video.sh end to end; exits 77 (skipped) when ffmpeg or ffprobe is missing.
get_filename_component(springs_make_video ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/make_video.sh ABSOLUTE)
add_test(NAME render.make_video
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_video.sh ${springs_make_video}
                 ${CMAKE_CURRENT_BINARY_DIR}/video_test)
set_tests_properties(render.make_video PROPERTIES SKIP_RETURN_CODE 77)

# ---- --video (apps/common/frames.hpp) ----
# ex3_micro --video end to end; exits 77 (skipped) when ffmpeg or ffprobe is missing.
if(TARGET ex3_micro)
  add_test(NAME render.video_option
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_video_option.sh $<TARGET_FILE:ex3_micro>
                   ${CMAKE_CURRENT_BINARY_DIR}/video_option_test)
  set_tests_properties(render.video_option PROPERTIES SKIP_RETURN_CODE 77)
endif()
