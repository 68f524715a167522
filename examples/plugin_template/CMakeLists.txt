# A third-party trailscope plugin, built out of tree against the installed SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<trailscope prefix> && cmake --build build
#   trailscope inspect brightest_column --plugin-path build
#   cmake --install build   (into the plugin folder of that trailscope: no --plugin-path needed then)
cmake_minimum_required(VERSION 3.20)
project(brightest_column_plugin LANGUAGES C CXX)
find_package(trailscope 0.1 REQUIRED)
trailscope_add_plugin(brightest_column SOURCES brightest_column.cpp INSTALL)

# Its test, with the SDK's node harness (trailscope::testing), when GoogleTest is there.
find_package(GTest QUIET)
if(GTest_FOUND)
  enable_testing()
  add_executable(brightest_column_test brightest_column_test.cpp)
  target_link_libraries(brightest_column_test PRIVATE trailscope::testing GTest::gtest_main)
  target_compile_definitions(brightest_column_test PRIVATE
      PLUGIN_FILE="$<TARGET_FILE:trailscope_plugin_brightest_column>")
  add_test(NAME brightest_column_test COMMAND brightest_column_test)
endif()
