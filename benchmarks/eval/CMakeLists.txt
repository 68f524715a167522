# Google Benchmark binaries of trailscope_eval (built only with TRAILSCOPE_BUILD_BENCHMARKS).
foreach(unit trail_success absolute_trajectory_error)
  add_executable(${unit}_benchmark ${unit}_benchmark.cpp)
  target_link_libraries(${unit}_benchmark PRIVATE trailscope_eval benchmark::benchmark)
endforeach()
