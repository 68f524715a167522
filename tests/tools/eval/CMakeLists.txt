# One gtest file per unit of trailscope_eval, all in one executable to keep link time low.
add_executable(trailscope_eval_tests
  statistics_test.cpp
  principal_axis_test.cpp
  trail_success_test.cpp
  baseline_region_test.cpp
  trail_success_summary_test.cpp
)
target_link_libraries(trailscope_eval_tests PRIVATE trailscope_eval trailscope_test_common
  opencv_imgcodecs yaml-cpp)
gtest_discover_tests(trailscope_eval_tests DISCOVERY_TIMEOUT 60)
