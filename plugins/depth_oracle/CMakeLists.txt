# depth_oracle: ground-truth depth and poses as a depth source (issue 3). Core only; the node
# adapter (node.cpp) and the plugin target come with the framework SDK.
add_library(trailscope_depth_oracle_core STATIC src/depth_oracle.cpp)
target_include_directories(trailscope_depth_oracle_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailscope_depth_oracle_core PUBLIC trailscope_types Eigen3::Eigen opencv_core opencv_imgproc)
set_target_properties(trailscope_depth_oracle_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/depth_oracle ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()

# The node adapter: libtrailscope_depth_oracle.so (reads the ground truth with trailsim's reader).
trailscope_add_plugin(depth_oracle SOURCES node.cpp LIBRARIES trailscope_depth_oracle_core trailscope_sim)
