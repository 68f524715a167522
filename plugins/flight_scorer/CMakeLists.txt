# flight_scorer: flight.json of a closed-loop flight from its gt_flight ground truth (issue 21).
trailscope_add_plugin(flight_scorer SOURCES node.cpp)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins/flight_scorer ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
