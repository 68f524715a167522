# One gtest file per unit of trailscope_records (libs/records), in one executable.
add_executable(records_test
  number_format_test.cpp
  time_text_test.cpp
  tum_trajectory_test.cpp
  json_syntax_test.cpp
  json_writer_test.cpp
  frames_jsonl_test.cpp
  keyframes_jsonl_test.cpp
  summary_json_test.cpp
  flight_json_test.cpp
  sequence_layout_test.cpp)
target_link_libraries(records_test PRIVATE trailscope_records trailscope_test_common yaml-cpp)
# json_writer_test reads back through the library's internal JSON document helper.
target_include_directories(records_test PRIVATE ${PROJECT_SOURCE_DIR}/libs/records/src)
gtest_discover_tests(records_test DISCOVERY_TIMEOUT 60)
