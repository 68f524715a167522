# detector_swarm: the saliency swarm trail detector core (framework-free, src/ and include/) and its
# node adapter (node.cpp, the plugin .so).
add_library(trailscope_detector_swarm_core STATIC
  src/map_ops.cpp
  src/conspicuity.cpp
  src/appearance.cpp
  src/agents.cpp
  src/obstacle_aid.cpp
  src/neural_field.cpp
  src/motion_compensation.cpp
  src/trail_hypothesis.cpp
  src/swarm_detector.cpp)
target_include_directories(trailscope_detector_swarm_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(trailscope_detector_swarm_core PUBLIC
  opencv_core opencv_imgproc opencv_video opencv_calib3d)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/detector_swarm
                   ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/detector_swarm
                   ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()

# The node adapter: libtrailscope_detector_swarm.so.
trailscope_add_plugin(detector_swarm SOURCES node.cpp LIBRARIES trailscope_detector_swarm_core
                      trailscope_trail_wedge)
