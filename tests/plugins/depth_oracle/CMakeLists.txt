add_executable(depth_oracle_test depth_oracle_test.cpp)
target_link_libraries(depth_oracle_test PRIVATE trailscope_depth_oracle_core trailscope_sim
                      trailscope_test_common)
gtest_discover_tests(depth_oracle_test DISCOVERY_TIMEOUT 60)
trailscope_add_node_test(depth_oracle)
add_executable(depth_oracle_edge_test edge_test.cpp)
target_link_libraries(depth_oracle_edge_test PRIVATE trailscope_depth_oracle_core trailscope_sim
                      trailscope_test_common)
gtest_discover_tests(depth_oracle_edge_test DISCOVERY_TIMEOUT 60)
