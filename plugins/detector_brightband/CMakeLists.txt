# detector_brightband: the brightest-band baseline of issue 14 (framework-free core + node adapter).
add_library(trailscope_detector_brightband_core STATIC src/bright_band.cpp)
target_include_directories(trailscope_detector_brightband_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(trailscope_detector_brightband_core PUBLIC opencv_core)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/detector_brightband
                   ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()

# The node adapter: libtrailscope_detector_brightband.so.
trailscope_add_plugin(detector_brightband SOURCES node.cpp
                      LIBRARIES trailscope_detector_brightband_core opencv_imgproc)
