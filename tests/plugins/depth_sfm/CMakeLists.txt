# Unit and sequence tests of the sparse SfM core. One executable per unit test file.
set(SFM_TESTS
    feature_tracker_test
    triangulation_test
    relative_pose_test
    absolute_pose_test
    bundle_adjustment_test
    sparse_sfm_test
    mapping_thread_test
    sparse_sfm_robustness_test
    edge_test
    sparse_sfm_datasets_test
    real_video_test)
foreach(name ${SFM_TESTS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    add_executable(sfm_${name} ${name}.cpp)
    target_link_libraries(sfm_${name} PRIVATE trailscope_sfm_core trailscope_eval
                          trailscope_test_common opencv_imgcodecs)
    gtest_discover_tests(sfm_${name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

target_link_libraries(sfm_real_video_test PRIVATE trailscope_sim trailscope_core)
target_include_directories(sfm_real_video_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
trailscope_add_node_test(depth_sfm trailscope_sfm_core)  # the corridor flight's camera type
