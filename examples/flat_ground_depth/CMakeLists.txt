# A minimal depth source, built out of tree against the installed SDK (README, "Writing a depth
# source"):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<trailscope prefix> && cmake --build build
#   trailscope inspect flat_ground_depth --plugin-path build
# then swap it into configs/paper.yaml by changing the depth node's plugin: and params: (README.md).
cmake_minimum_required(VERSION 3.20)
project(flat_ground_depth_plugin LANGUAGES C CXX)
find_package(trailscope 0.1 REQUIRED)
trailscope_add_plugin(flat_ground_depth SOURCES flat_ground_depth.cpp flat_ground_model.cpp INSTALL)

find_package(GTest QUIET)
if(GTest_FOUND)
  enable_testing()
  add_executable(flat_ground_depth_test flat_ground_depth_test.cpp)
  target_link_libraries(flat_ground_depth_test PRIVATE trailscope::testing GTest::gtest_main)
  target_compile_definitions(flat_ground_depth_test PRIVATE
      PLUGIN_FILE="$<TARGET_FILE:trailscope_plugin_flat_ground_depth>")
  add_test(NAME flat_ground_depth_test COMMAND flat_ground_depth_test)
endif()
