# validator: the framework-free algorithm core, and below it the node adapter (node.cpp).
add_library(trailscope_validator_core STATIC src/validator.cpp src/appearance_check.cpp
            src/verdict.cpp)
target_include_directories(trailscope_validator_core PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(trailscope_validator_core PUBLIC trailscope_types opencv_core opencv_imgproc trailscope_trail_wedge)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/validator ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()

# The node adapter: libtrailscope_validator.so.
trailscope_add_plugin(validator SOURCES node.cpp LIBRARIES trailscope_validator_core)
