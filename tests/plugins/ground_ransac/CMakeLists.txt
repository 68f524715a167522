# Tests of the ground_ransac core (one file per unit).
set(ground_ransac_tests
    geometry_test
    voxel_grid_test
    neighbour_grid_test
    keyframe_cloud_test
    keyframe_accumulator_test
    ground_segmenter_test
    local_ground_test
    obstacle_mask_test
    ground_ransac_test
    revision_schedule_test
    edge_test)
foreach(t ${ground_ransac_tests})
  add_executable(ground_ransac_${t} ${t}.cpp)
  target_link_libraries(ground_ransac_${t} PRIVATE trailscope_ground_ransac_core trailscope_test_common)
  gtest_discover_tests(ground_ransac_${t} DISCOVERY_TIMEOUT 60)
endforeach()

# Real clouds from ../shared (skipped when absent): reading PCD needs pcl_io, in this test only.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
add_executable(ground_ransac_real_clouds_test real_clouds_test.cpp)
target_include_directories(ground_ransac_real_clouds_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ground_ransac_real_clouds_test PRIVATE
    trailscope_ground_ransac_core trailscope_test_common pcl_io pcl_common)
gtest_discover_tests(ground_ransac_real_clouds_test DISCOVERY_TIMEOUT 60)
trailscope_add_node_test(ground_ransac)
