# Tests of the ROS parts (added by ros/CMakeLists.txt when they are built). Bags are written by the
# tests with the rosbag API from a short trailsim sequence; the live node's test starts and stops its
# own rosmaster and roslaunch.
add_library(trailscope_ros_test_util STATIC ros_test_util.cpp)
target_link_libraries(trailscope_ros_test_util PUBLIC trailscope_ros_io trailscope_records
                      trailscope_test_common)
target_compile_definitions(trailscope_ros_test_util PUBLIC
                           TRAILSCOPE_EXE="$<TARGET_FILE:trailscope>"
                           TRAILSCOPE_SIM_EXE="$<TARGET_FILE:trailscope-sim>")

foreach(t bag_input_test bag_output_test live_node_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE trailscope_ros_test_util)
  add_dependencies(${t} trailscope trailscope-sim trailscope_plugins)
endforeach()
add_dependencies(live_node_test trailscope_ros)
gtest_discover_tests(bag_input_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros)
gtest_discover_tests(bag_output_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros)
gtest_discover_tests(live_node_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros TIMEOUT 180)

# The core never links ROS: no ROS library among libtrailscope_core.so's dependencies.
add_test(NAME core_links_no_ros
         COMMAND sh -c "readelf -d '$<TARGET_FILE:trailscope_core>' | grep NEEDED; ! readelf -d '$<TARGET_FILE:trailscope_core>' | grep -E 'ros|xmlrpc|console_bridge'")
set_tests_properties(core_links_no_ros PROPERTIES LABELS ros)
