# controller_trail: the drone's commands from the trail estimate (issue 21). Framework-free core;
# the node adapter (node.cpp) is libtrailscope_controller_trail.so.
add_library(trailscope_controller_trail_core STATIC src/trail_controller.cpp)
target_include_directories(trailscope_controller_trail_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailscope_controller_trail_core PUBLIC trailscope_types Eigen3::Eigen)
set_target_properties(trailscope_controller_trail_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/controller_trail ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()

trailscope_add_plugin(controller_trail SOURCES node.cpp LIBRARIES trailscope_controller_trail_core)
