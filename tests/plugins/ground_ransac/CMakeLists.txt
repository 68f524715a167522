# Tests of the ground_ransac core (one file per unit).
set(ground_ransac_tests
    geometry_test
    voxel_grid_test
    keyframe_cloud_test
    keyframe_accumulator_test
    ground_segmenter_test
    obstacle_mask_test
    ground_ransac_test)
foreach(t ${ground_ransac_tests})
  add_executable(ground_ransac_${t} ${t}.cpp)
  target_link_libraries(ground_ransac_${t} PRIVATE trailscope_ground_ransac_core trailscope_test_common)
  gtest_discover_tests(ground_ransac_${t} DISCOVERY_TIMEOUT 60)
endforeach()
