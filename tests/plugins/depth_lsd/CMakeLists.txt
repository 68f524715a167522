# Tests of the depth_lsd core (one executable per unit).
foreach(unit lie image_pyramid direct_alignment depth_map pose_graph lsd_slam mapping_thread robustness edge shared_data trailsim image_size real_video)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${unit}_test.cpp)
    add_executable(depth_lsd_${unit}_test ${unit}_test.cpp)
    target_link_libraries(depth_lsd_${unit}_test PRIVATE trailscope_depth_lsd_core trailscope_eval
                          trailscope_test_common)
    target_include_directories(depth_lsd_${unit}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(depth_lsd_${unit}_test DISCOVERY_TIMEOUT 60)
    list(APPEND depth_lsd_tests depth_lsd_${unit}_test)
  endif()
endforeach()
target_link_libraries(depth_lsd_trailsim_test PRIVATE trailscope_sim)
target_link_libraries(depth_lsd_real_video_test PRIVATE trailscope_sim trailscope_core opencv_imgcodecs)
target_include_directories(depth_lsd_real_video_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_custom_target(depth_lsd_tests DEPENDS ${depth_lsd_tests})

trailscope_add_node_test(depth_lsd)
