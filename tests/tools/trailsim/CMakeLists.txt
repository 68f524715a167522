foreach(unit scenario_params renderer ground_truth sequence_io photo_sequence image_effects
             frozen_scenarios render_at_pose edge)
  add_executable(trailsim_${unit}_test ${unit}_test.cpp)
  target_link_libraries(trailsim_${unit}_test PRIVATE trailscope_sim trailscope_records
                        trailscope_test_common)
  gtest_discover_tests(trailsim_${unit}_test DISCOVERY_TIMEOUT 60)
endforeach()

# Issue 14's benchmark scenarios against the measures they were frozen for (uses eval's rule).
add_executable(trailsim_benchmark_scenarios_test benchmark_scenarios_test.cpp)
target_link_libraries(trailsim_benchmark_scenarios_test PRIVATE trailscope_sim trailscope_eval
                      trailscope_detector_brightband_core
                      trailscope_test_common)
gtest_discover_tests(trailsim_benchmark_scenarios_test DISCOVERY_TIMEOUT 60)
