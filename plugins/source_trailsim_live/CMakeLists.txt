# source_trailsim_live: the closed-loop trailsim source (issue 21). Framework-free core (the drone
# model and the flight monitor, on trailsim); the node adapter is libtrailscope_source_trailsim_live.so.
add_library(trailscope_trailsim_live_core STATIC src/drone_model.cpp src/flight_monitor.cpp)
target_include_directories(trailscope_trailsim_live_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailscope_trailsim_live_core PUBLIC trailscope_sim)
set_target_properties(trailscope_trailsim_live_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/source_trailsim_live ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()

trailscope_add_plugin(source_trailsim_live SOURCES node.cpp LIBRARIES trailscope_trailsim_live_core)
