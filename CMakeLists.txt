cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian's PCL config pulls VTK, whose CMake needs it (MPI::MPI_C).
project(trailscope VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRAILSCOPE_BUILD_TESTS "Build the tests" ON)
option(TRAILSCOPE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
set(TRAILSCOPE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder with design docs and third-party data (tests skip when absent)")

# Every target of the tree compiles with -Wall -Wextra (the house rule, issue 15 item 4);
# TRAILSCOPE_WARNINGS_AS_ERRORS makes a warning fail the build.
option(TRAILSCOPE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
add_compile_options(-Wall -Wextra)
if(TRAILSCOPE_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(Sanitizers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video features2d calib3d)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

if(TRAILSCOPE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_library(trailscope_test_common INTERFACE)
  target_include_directories(trailscope_test_common INTERFACE "${PROJECT_SOURCE_DIR}/tests/common")
  target_compile_definitions(trailscope_test_common INTERFACE
      TRAILSCOPE_SHARED_DIR="${TRAILSCOPE_SHARED_DIR}"
      TRAILSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TRAILSCOPE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(trailscope_test_common INTERFACE GTest::gtest GTest::gtest_main)
  # A node.cpp's own test (tests/plugins/<plugin>/node_test.cpp): the plugin's .so through the node
  # harness, as an author tests a plugin (README, "Testing a plugin"). PLUGIN_FILE names the .so.
  function(trailscope_add_node_test plugin)
    add_executable(${plugin}_node_test ${CMAKE_CURRENT_SOURCE_DIR}/node_test.cpp)
    target_link_libraries(${plugin}_node_test PRIVATE trailscope::testing trailscope_test_common
                          ${ARGN})
    target_compile_definitions(${plugin}_node_test PRIVATE
        PLUGIN_FILE="$<TARGET_FILE:trailscope_plugin_${plugin}>")
    add_dependencies(${plugin}_node_test trailscope_plugin_${plugin})
    gtest_discover_tests(${plugin}_node_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS node)
  endfunction()
endif()
if(TRAILSCOPE_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    message(STATUS "Google Benchmark not found: benchmarks are not built")
    set(TRAILSCOPE_BUILD_BENCHMARKS OFF)
  endif()
endif()

# Each component is a folder with its own CMakeLists.txt; a folder that is not there yet is skipped.
# The order is the layers': the vocabulary and the record formats, the framework, the tools, ROS,
# and last the command line, which links the framework, `trailscope eval` and the bag reader.
foreach(component libs/types libs/records libs/trail_wedge framework tools/trailsim tools/eval ros
                  cli)
  if(EXISTS "${PROJECT_SOURCE_DIR}/${component}/CMakeLists.txt")
    add_subdirectory(${component})
  endif()
endforeach()
file(GLOB plugin_dirs LIST_DIRECTORIES true "${PROJECT_SOURCE_DIR}/plugins/*")
list(SORT plugin_dirs)
foreach(dir ${plugin_dirs})
  if(EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
if(TRAILSCOPE_BUILD_TESTS AND EXISTS "${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt")
  add_subdirectory(tests)
  # Developer diagnostics (not tests): built with the tests, whose helpers several of them share.
  add_subdirectory(tools/diagnostics)
  # In a sanitizer tree: the `sanitize` / `tsan` tests and their build targets.
  include(SanitizerTests)
endif()

# Command-line tools live beside `trailscope` in <build>/bin.
if(TARGET trailscope-sim)
  set_target_properties(trailscope-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()
