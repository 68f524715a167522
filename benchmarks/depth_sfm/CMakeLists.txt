# Google Benchmark binaries of the sparse SfM core (run with `taskset -c 0` for one-core numbers).
foreach(name feature_benchmark sparse_sfm_benchmark)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    add_executable(sfm_${name} ${name}.cpp)
    target_include_directories(sfm_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
    target_include_directories(sfm_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins/depth_sfm)
    target_link_libraries(sfm_${name} PRIVATE trailscope_sfm_core benchmark::benchmark
                          opencv_features2d opencv_imgcodecs)
  endif()
endforeach()
