# libtrailscope_core.so: packet types, node contract, plugin loader, graph, schedulers, built-in nodes.
set(TRAILSCOPE_PLUGIN_BUILD_DIR "${PROJECT_BINARY_DIR}/plugins" CACHE INTERNAL "")
file(MAKE_DIRECTORY "${TRAILSCOPE_PLUGIN_BUILD_DIR}")

add_library(trailscope_core SHARED
  src/camera.cpp
  src/crash_report.cpp
  src/flight_graph.cpp
  src/graph.cpp
  src/graph_edit.cpp
  src/log.cpp
  src/output_file.cpp
  src/packets.cpp
  src/params.cpp
  src/registry.cpp
  src/runner.cpp
  src/sequence_formats.cpp
  src/stop_signals.cpp
  src/packet_check.cpp
  src/sync_policy.cpp
  src/builtin/frame_sequence.cpp
  src/builtin/png_decoder.cpp
  src/builtin/sink_run.cpp
  src/builtin/source_video.cpp
  src/builtin/write_queue.cpp)
add_library(trailscope::core ALIAS trailscope_core)
# libdeflate: whole-buffer inflate for the PNG decoder of image-folder sequences (png_decoder.h).
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)
set_target_properties(trailscope_core PROPERTIES OUTPUT_NAME trailscope_core EXPORT_NAME core VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(trailscope_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(trailscope_core PUBLIC cxx_std_17)
target_link_libraries(trailscope_core
  PUBLIC trailscope_types Eigen3::Eigen opencv_core opencv_imgproc
  # The run outputs are written through the record formats (libs/records, static, framework-free).
  PRIVATE trailscope_records opencv_imgcodecs opencv_videoio opencv_calib3d yaml-cpp ${CMAKE_DL_LIBS}
          Threads::Threads ${LIBDEFLATE_LIBRARY})
target_include_directories(trailscope_core PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
# Keep the records' symbols private to the library (the command line links its own copy, through
# trailscope eval).
target_link_options(trailscope_core PRIVATE "LINKER:--exclude-libs,libtrailscope_records.a")
target_compile_definitions(trailscope_core PRIVATE
  TRAILSCOPE_BUILD_PLUGIN_DIR="${TRAILSCOPE_PLUGIN_BUILD_DIR}"
  TRAILSCOPE_BUILD_CORE_DIR="$<TARGET_FILE_DIR:trailscope_core>"
  TRAILSCOPE_INSTALL_PLUGIN_SUBDIR="${CMAKE_INSTALL_LIBDIR}/trailscope/plugins")

# libtrailscope_testing.so: the node harness (trailscope/testing/node_harness.h) for plugins' own
# tests, in tree and out of tree (target trailscope::testing). It runs nodes through the core's own
# parameter checks and sync policies.
add_library(trailscope_testing SHARED src/testing/node_harness.cpp)
add_library(trailscope::testing ALIAS trailscope_testing)
set_target_properties(trailscope_testing PROPERTIES OUTPUT_NAME trailscope_testing EXPORT_NAME testing
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(trailscope_testing PUBLIC trailscope_core)

if(TRAILSCOPE_BUILD_BENCHMARKS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/benchmarks/framework ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
endif()

add_custom_target(trailscope_plugins)
include(TrailscopePlugin)

# The installed SDK: headers, library and a CMake package for out-of-tree plugins (the command line
# is installed by cli/).
include(CMakePackageConfigHelpers)
# The vocabulary (libs/types) is part of the SDK: the packets embed it.
install(TARGETS trailscope_types EXPORT trailscopeTargets)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libs/types/include/trailscope DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS trailscope_core trailscope_testing EXPORT trailscopeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Only the SDK's headers: host/ is the host's own API (runner, registry, the global log level), not
# the plugins'.
install(DIRECTORY include/trailscope DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN host EXCLUDE)
# The docs the SDK headers cite (docs/architecture.md, docs/conventions.md) and the pages they link,
# in <prefix>/share/doc/trailscope.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT trailscopeTargets NAMESPACE trailscope:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trailscope)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/trailscopeConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/trailscopeConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trailscope)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/trailscopeConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/trailscopeConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/trailscopeConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/TrailscopePlugin.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trailscope)
