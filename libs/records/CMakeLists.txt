# trailscope_records: the formats of the files a run writes and the tools read (issue 15 item 2):
# frames.jsonl, keyframes.jsonl, summary.json, TUM trajectories, the times they hold, the strict
# JSON underneath, and the trailsim sequence layout. Framework-free (types/, Eigen, yaml-cpp): the
# framework writes a run through it, tools/eval reads the run back through it, trailsim writes its
# sequences through it, and it depends on none of them.
add_library(trailscope_records STATIC
  src/read_error.cpp
  src/number_format.cpp
  src/time_text.cpp
  src/json_syntax.cpp
  src/json_writer.cpp
  src/json_document.cpp
  src/frames_jsonl.cpp
  src/keyframes_jsonl.cpp
  src/summary_json.cpp
  src/flight_json.cpp
  src/tum_trajectory.cpp
  src/sequence_layout.cpp)
add_library(trailscope::records ALIAS trailscope_records)
target_include_directories(trailscope_records PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(trailscope_records PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(trailscope_records PUBLIC trailscope_types Eigen3::Eigen PRIVATE yaml-cpp)

if(TRAILSCOPE_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/libs/records ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/records ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()
