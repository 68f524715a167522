foreach(unit map_ops conspicuity appearance agents neural_field motion_compensation
        trail_hypothesis obstacle_aid detector detector_photo edge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${unit}_test.cpp)
    add_executable(detector_swarm_${unit}_test ${unit}_test.cpp)
    target_link_libraries(detector_swarm_${unit}_test PRIVATE trailscope_detector_swarm_core
                          trailscope_test_common opencv_imgcodecs)
    gtest_discover_tests(detector_swarm_${unit}_test DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
trailscope_add_node_test(detector_swarm)
target_link_libraries(detector_swarm_edge_test PRIVATE trailscope_trail_wedge)
