# Benchmark programs. render_benchmark needs the optional rendering (SPRINGS_HAVE_RENDER).
if(SPRINGS_HAVE_RENDER)
  add_executable(render_benchmark render_benchmark.cpp)
  target_link_libraries(render_benchmark PRIVATE springs::render)
  target_compile_options(render_benchmark PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
endif()
