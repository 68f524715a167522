add_executable(types_test vocabulary_test.cpp pinhole_camera_test.cpp sim3_test.cpp
               ground_plane_test.cpp)
target_link_libraries(types_test PRIVATE trailscope_types trailscope_test_common)
gtest_discover_tests(types_test DISCOVERY_TIMEOUT 60)
