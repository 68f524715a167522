# Whole-graph integration tests (the shipped configs on trailsim, scored with tools/eval). The
# helpers of integration_util.h are shared with the long measurements in tools/diagnostics/.
add_library(trailscope_integration_util STATIC integration_util.cpp)
target_include_directories(trailscope_integration_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trailscope_integration_util PUBLIC trailscope_core trailscope_eval trailscope_sim
                      trailscope_test_common opencv_imgcodecs)

set(integration_plugins trailscope_plugin_detector_swarm trailscope_plugin_depth_oracle
    trailscope_plugin_ground_ransac trailscope_plugin_validator trailscope_plugin_depth_lsd
    trailscope_plugin_depth_sfm trailscope_plugin_detector_brightband)

add_executable(trailscope_integration_tests whole_graph_test.cpp unix_time_test.cpp
               depth_swap_test.cpp)
target_link_libraries(trailscope_integration_tests PRIVATE trailscope_integration_util
                      trailscope_detector_brightband_core yaml-cpp)
add_dependencies(trailscope_integration_tests ${integration_plugins})
gtest_discover_tests(trailscope_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)

# Closed-loop flights with `trailscope fly` on 20 m worlds (issue 21): mechanics, not distance.
add_executable(trailscope_closed_loop_test closed_loop_test.cpp)
target_link_libraries(trailscope_closed_loop_test PRIVATE trailscope_test_common)
target_compile_definitions(trailscope_closed_loop_test PRIVATE TRAILSCOPE_EXE="$<TARGET_FILE:trailscope>")
add_dependencies(trailscope_closed_loop_test trailscope ${integration_plugins} trailscope_plugin_controller_trail
                 trailscope_plugin_source_trailsim_live trailscope_plugin_flight_scorer)
gtest_discover_tests(trailscope_closed_loop_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
