# Google Benchmark binaries of the depth_lsd core (run with `taskset -c 0` for one-core numbers).
foreach(unit tracking depth_update keyframe pipeline)
  add_executable(depth_lsd_${unit}_benchmark ${unit}_benchmark.cpp)
  target_link_libraries(depth_lsd_${unit}_benchmark PRIVATE trailscope_depth_lsd_core benchmark::benchmark)
  target_include_directories(depth_lsd_${unit}_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
      ${PROJECT_SOURCE_DIR}/tests/common ${PROJECT_SOURCE_DIR}/tests/plugins/depth_lsd)
  list(APPEND depth_lsd_benchmarks depth_lsd_${unit}_benchmark)
endforeach()
add_custom_target(depth_lsd_benchmarks DEPENDS ${depth_lsd_benchmarks})
