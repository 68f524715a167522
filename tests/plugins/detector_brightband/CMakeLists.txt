add_executable(detector_brightband_test bright_band_test.cpp)
target_link_libraries(detector_brightband_test PRIVATE trailscope_detector_brightband_core
                      trailscope_test_common)
gtest_discover_tests(detector_brightband_test DISCOVERY_TIMEOUT 60)
trailscope_add_node_test(detector_brightband)
