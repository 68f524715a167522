# trail_wedge: the contrast-wedge trail model (framework-free), shared by detector_swarm (its
# default model) and validator (its appearance check).
add_library(trailscope_trail_wedge STATIC
  src/feature_image.cpp
  src/wedge.cpp
  src/wedge_score.cpp
  src/wedge_tracker.cpp)
target_include_directories(trailscope_trail_wedge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(trailscope_trail_wedge PUBLIC opencv_core opencv_imgproc)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/libs/trail_wedge ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
